// 1D beam and 2D plate parameterization after Wang (2005) Ch. 4-6 (parameterize() dispatches
// chains and flat meshes here), plus the closed forms and condition checks the validation uses.
//
// Spring law everywhere: T = P + k (l - U) with U the rest (lattice) distance stored as
// spring_rest_length; the zero-force length of a spring is U - P/k.
//
// 1D (chain along x from build_chain: structural i..i+1, flexion i..i+2):
//  - "naive": one k for every spring, no preload, k = E A L / sum_s U_s^2 (aggregate axial
//    stiffness right: sum over nodes of sum_i k U_i^2 = 2 E A L, the 1D form of (6.32)).
//  - "wang-ch4": P1 = 4EI/U^2, P2 = -2EI/U^2, k1 = 4EI/U^3, k2 = EI/(2U^3), i.e. the operation-
//    point linearisation (4.25)-(4.30) of the ideal characteristic (4.15)-(4.16), zero-force
//    lengths L1 = 0, L2 = 6U. Uniform chains only.
//  - "wang-ch5": same preloads (5.19)-(5.20), stretch-matched k1 = EA/U, k2 = 0 (5.26), (5.29).
//  - "wang-ch6": preloads by least squares on (6.15), (6.20) with (6.23) hard; then k by least
//    squares on (6.32), (6.34) with k >= 0. Any spacing.
// 2D (flat mesh in z = 0):
//  - "naive": one k for every spring, no preload, k = 3 E h A / sum_s U_s^2 (aggregate (6.81)).
//  - "vangelder": structural springs k_e = E h (sum of the areas of the triangles on edge e) / |e|^2
//    (Van Gelder 1998, exact in-plane stiffness on an equilateral lattice), flexion springs k = 0,
//    no preload.
//  - "wang-ch4": equilateral lattice with collinear flexion springs (build_equilateral with
//    flexion): Sec. 2.4 final set, P1 = 4sqrt3(1+nu)D/(3U), P2 = -P1/2, k1 = 4sqrt3(1+nu)D/(3U^2),
//    k2 = sqrt3(1+nu)D/(6U^2).
//  - "wang-ch5": equilateral lattice: same preloads, (5.152) k1 = sqrt3 E h/(3(1-nu)), k2 = 0;
//    rectangular grid with shear and flexion springs (build_grid): (5.69)-(5.71) preloads, (5.101)
//    k3, corrected (5.151) k1 = E h (2U^2 + h^2)/(4(1-nu)U^2), k2 = 0.
//  - "wang-ch5-printed": as wang-ch5 with (5.151)'s printed denominator 8(1-nu)U^2 on grids.
//  - "wang-ch6": any triangle mesh; flexion springs striding every interior edge are added if the
//    model has none (add_flexion_springs_2d). Preloads: the ten conditions per node, (6.67)-(6.68)
//    hard, (6.55)-(6.57), (6.60)-(6.63), (6.66) soft, one sparse KKT solve for the whole mesh.
//    Hooke constants: (6.75)-(6.78), (6.81) soft with k >= 0, one small constrained least-squares
//    problem per node (solve_constrained_lsq), the two end values of each spring averaged.
// Masses: density * A * (half the adjacent segments) in 1D, density * h * A_m (A_m = 1/3 of the
// incident triangle areas, or the cell quarter areas on grids) in 2D. Node damping =
// damping_ratio * mass. 2D networks are locked to nu = 1/3: a different material nu is reported
// as a warning.
#pragma once

#include <array>
#include <vector>

#include "trocar/material.h"
#include "trocar/parameterize.h"
#include "trocar/result.h"
#include "trocar/tissue_model.h"

namespace trocar {

Result<ParameterizationReport> parameterize_1d(TissueModel& model, const Material& material,
                                               Scheme scheme,
                                               const ParameterizationOptions& options);
Result<ParameterizationReport> parameterize_2d(TissueModel& model, const Material& material,
                                               Scheme scheme,
                                               const ParameterizationOptions& options);

/// Beam section: A (m^2) and I (m^4) from the options (see ParameterizationOptions).
struct BeamSection {
  double area = 0.0;
  double inertia = 0.0;
};
Result<BeamSection> beam_section(const Material& material, const ParameterizationOptions& options);

/// Ch. 4 ideal spring characteristics of the 1D beam in parametric form (curvature rho, 1/m):
/// elongations from the lattice state, du = (2/rho) sin(U rho/2) - U, dv = (2/rho) sin(U rho) - 2U,
/// and forces (4.16) F1 = 2 EI rho^2 cos(U rho/2) / (1 - cos U rho), (4.15) F2 = EI rho^2 /
/// (cos U rho - 1). As rho -> 0: F1 -> 4EI/U^2, F2 -> -2EI/U^2 (the preloads), slopes 4EI/U^3 and
/// EI/(2U^3) (the Ch. 4 Hooke constants).
struct IdealCharacteristic {
  double du = 0.0, f1 = 0.0, dv = 0.0, f2 = 0.0;
};
IdealCharacteristic ideal_characteristic_1d(double ei, double spacing, double rho);

/// Flexion springs for Ch. 6 on a triangle mesh: one per interior edge joining the two vertices
/// opposite it, skipped where that pair already has a spring (valence 3 and 4 rules). Returns the
/// number of springs added.
int add_flexion_springs_2d(TissueModel& model);

/// Number of negative eigenvalues of the small-deflection out-of-plane stiffness of a flat,
/// preloaded network at rest, every node free: K = sum_s (P_s/U_s)(e_a - e_b)(e_a - e_b)^T (only
/// the preloads enter). 0: the flat sheet is stable (its rigid modes excepted); > 0: that many
/// local buckling modes, where compressed springs outweigh the tensioned ones. Pinned nodes are
/// not taken into account (the free sheet is the stricter test). About 0.1 s at 10k nodes.
int transverse_negative_modes(const TissueModel& model);

/// Influence areas A_m (m^2): 1/3 of the incident triangle areas.
std::vector<double> node_areas_2d(const TissueModel& model);

/// The ten Ch. 6 preload conditions at one node for the model's preloads, in the order
/// (6.55) sum PU, (6.56) sum PU sin2b, (6.57) sum PU cos2b, (6.60) sum PU^3 sin2b,
/// (6.61) sum PU^3 cos2b, (6.62) sum PU^3 sin4b, (6.63) sum PU^3 cos4b,
/// (6.66) sum PU^3 + 64 D A_m, (6.67) sum P sin b, (6.68) sum P cos b.
/// Each divided by its scale: 64 D A_m for the U^3 rows, 64 D A_m / Ubar^2 for the U rows and
/// 64 D A_m / Ubar^3 for the force rows (Ubar^2 = mean U^2 of the node's springs).
std::array<double, 10> preload_conditions_2d(const TissueModel& model, std::int32_t node,
                                             double bending_stiffness, double area);

/// Closed-form Ch. 6 preloads on the equilateral lattice with Ch. 6 topology (structural side a,
/// flexion springs of length sqrt3 a): P_s = 8 sqrt3 D/(3a), P_f = -8D/(3a).
struct EquilateralCh6Preloads {
  double structural = 0.0;
  double flexion = 0.0;
};
EquilateralCh6Preloads equilateral_ch6_preloads(double bending_stiffness, double side);

/// Closed-form Ch. 5 rectangular-mesh constants (N, N/m) for spacing U; `printed` uses (5.151)'s
/// printed denominator 8(1-nu)U^2 instead of the corrected 4(1-nu)U^2.
struct RectangularCh5Constants {
  double p1 = 0.0, p2 = 0.0, p3 = 0.0;  // structural, flexion, shear preloads
  double k1 = 0.0, k2 = 0.0, k3 = 0.0;
};
RectangularCh5Constants rectangular_ch5_constants(const Material& material, double spacing,
                                                  bool printed);

}  // namespace trocar
