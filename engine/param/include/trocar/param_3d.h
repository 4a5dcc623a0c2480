// 3D parameterization after Wang (2005) Ch. 7: spring constants for solids without preload.
//
// Meshes and schemes handled here (parameterize() dispatches 3D models to parameterize_3d()):
//  - structured cubic lattice (build_cubic_lattice): closed forms (7.69)-(7.73) with the stiffness
//    condition (7.59); Scheme::kWangCh7 uses the corrected k1 + 4k2 + 4k3 = 2Eh, and
//    Scheme::kWangCh7Printed the printed (7.70) k1 + 4k2 + 4k3 = 4Eh (twice too stiff);
//  - BCC tetrahedral lattice (build_bcc_lattice): the uniform assignment k_axis = 2Eh/5,
//    k_diag = 3Eh/5 (Scheme::kBccUniform, and Scheme::kWangCh7 on a BCC mesh);
//  - unstructured tetrahedral meshes (build_tet_mesh): Scheme::kWangCh7 solves the isotropy
//    conditions (the 14 independent components of the node's 4th-order bond tensor) as soft rows,
//    the stiffness condition sum k U^2 = 12 E V_m exactly and k >= 0, one constrained least-squares
//    problem per node, then reconciles the two end values of each spring (see param_3d_tet.cpp);
//  - Scheme::kNaive: one uniform k for every spring, no preload, matched to the stiffness
//    condition in aggregate: k = 6 E V / sum_s U_s^2 (V the body's volume).
// Every scheme: zero preload, rest length = rest distance, lumped mass = density * V_m
// (V_m = 1/4 of the incident tet volumes, or 1/8 of the incident cube cells), node damping =
// damping_ratio * mass. Spring networks are locked to nu = 1/4; a different material nu gives a
// warning in the report.
#pragma once

#include <vector>

#include "trocar/material.h"
#include "trocar/parameterize.h"
#include "trocar/result.h"
#include "trocar/tissue_model.h"

namespace trocar {

/// Fills `model` for a 3D scheme (see above) and reports per-node residuals. Errors: invalid
/// material, a mesh that is not 3D or does not fit the scheme, an infeasible least-squares problem.
Result<ParameterizationReport> parameterize_3d(TissueModel& model, const Material& material,
                                               Scheme scheme,
                                               const ParameterizationOptions& options);

/// Scheme::kWangCh7's unstructured least-squares solve forced on any tet mesh, including the BCC
/// lattice (which parameterize_3d() would give its closed form): used to compare the solver with
/// the exact assignment. Same outputs as parameterize_3d().
Result<ParameterizationReport> parameterize_3d_lsq(TissueModel& model, const Material& material);

/// Interior Hooke constants of the cubic lattice of spacing h (N/m), before the boundary rule.
struct CubicLatticeConstants {
  double k1 = 0.0;  // cube edges
  double k2 = 0.0;  // face diagonals
  double k3 = 0.0;  // body diagonals
};

/// Closed forms of Sec. 7.3 for a lattice with the given spring types (edges always present):
///  - no body diagonals (7.71): k1 = k2 = 2Eh/5 (printed: 4Eh/5), k3 = 0;
///  - no face diagonals (7.72)-(7.73): k1 = 4Eh/5, k3 = 3Eh/10 (printed: 8Eh/5, 3Eh/5), k2 = 0;
///  - both: the midpoint of the two, k1 = 3Eh/5, k2 = Eh/5, k3 = 3Eh/20 (printed: doubled), which
///    also satisfies (7.69) 3k1 - 3k2 - 8k3 = 0 and (7.59);
///  - neither: edges only cannot satisfy (7.69); k1 = Eh (uniaxial stiffness right, nu = 0).
/// `printed` selects the printed (7.70) constant 4Eh instead of 2Eh.
CubicLatticeConstants cubic_lattice_constants(double young_modulus, double h, bool face_diagonals,
                                              bool body_diagonals, bool printed);

/// Interior constants of the BCC lattice (cube spacing h): axis springs (length h) 2Eh/5 and
/// centre-corner springs (length sqrt(3) h / 2) 3Eh/5. Derived in docs/thesis-validation.md.
struct BccLatticeConstants {
  double k_axis = 0.0;
  double k_diag = 0.0;
};
BccLatticeConstants bcc_lattice_constants(double young_modulus, double h, bool printed);

/// Per-node check of the Ch. 7 conditions for the model's current spring constants.
struct Isotropy3dResidual {
  /// (nnode) Frobenius norm of sum_i w_i e_i^(x4) - (sum_i w_i / 15) * sym(delta delta), divided by
  /// the node's target 12 E V_m; w_i = k_i U_i^2. Zero for an isotropic node star.
  std::vector<double> isotropy;
  /// (nnode) (sum_i k_i U_i^2 - 12 E V_m) / (12 E V_m): the stiffness condition (7.59).
  std::vector<double> stiffness;
  /// (nnode) node influence volume V_m, m^3.
  std::vector<double> volume;
  /// (nnode) true if the node lies on the mesh boundary (a surface triangle vertex, or a lattice
  /// node with fewer than the full set of cells).
  std::vector<bool> boundary;
};

/// Evaluates the conditions above. `volume` is the node influence volume (node_volumes_3d()).
Isotropy3dResidual isotropy_residual_3d(const TissueModel& model, double young_modulus,
                                        const std::vector<double>& volume);

/// Node influence volumes V_m (m^3): 1/4 of the incident tetrahedra for a tet mesh, 1/8 of the
/// incident cube cells for a cubic lattice (no tetrahedra). Error if the model is neither.
Result<std::vector<double>> node_volumes_3d(const TissueModel& model);

/// Homogenized (bond-sum) elasticity of one node star: C = 1/(2 V_m) sum_i w_i e_i^(x4) as a 6x6
/// Voigt matrix, inverted; Young's moduli along x, y, z (Pa) and the Poisson ratios of the two
/// lateral directions under stretch along x. All zero if C is singular (e.g. a boundary node).
struct NodeElasticity {
  double young_x = 0.0, young_y = 0.0, young_z = 0.0;
  double nu_yx = 0.0, nu_zx = 0.0;
};
NodeElasticity node_elasticity_3d(const TissueModel& model, std::int32_t node, double volume);

}  // namespace trocar
