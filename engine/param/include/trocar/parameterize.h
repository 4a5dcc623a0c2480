// Parameterization: spring constants, preloads, rest lengths and lumped masses from a material and
// a mesh, after Wang (2005) Ch. 4-7, plus the baselines a user would otherwise pick.
//
// Input: a TissueModel as a mesh builder returns it (geometry, topology, spring roles; k, P, mass
// zero). Output: the same model with node_mass, spring_stiffness, spring_preload,
// spring_rest_length (and damping from the material) filled in, and a report of how well each
// node's conditions are met. Errata in the printed formulas: the corrected form is the default,
// the printed one is reachable as its own scheme name (e.g. "wang-ch7-printed").
#pragma once

#include <string>
#include <vector>

#include "trocar/material.h"
#include "trocar/result.h"
#include "trocar/tissue_model.h"

namespace trocar {

enum class Scheme {
  kNaive,            ///< "naive": uniform k from E and spacing, no preload
  kVanGelder,        ///< "vangelder": Van Gelder's area-weighted k for triangle meshes, no preload
  kWangCh4,          ///< "wang-ch4": ideal characteristic linearised with preload (1D, equilateral 2D)
  kWangCh5,          ///< "wang-ch5": optimal linear characteristics (1D, rectangular and triangle 2D)
  kWangCh5Printed,   ///< "wang-ch5-printed": (5.151) with the denominator as printed
  kWangCh6,          ///< "wang-ch6": unstructured 1D/2D, constrained least squares
  kWangCh7,          ///< "wang-ch7": 3D cubic closed forms (corrected (7.70)) or tets (least squares)
  kWangCh7Printed,   ///< "wang-ch7-printed": (7.70) as printed (twice too stiff)
  kBccUniform,       ///< "bcc-uniform": the BCC lattice's uniform assignment
};

/// Stable names as listed above; used by `trocar validate`, scenarios and reports.
const char* scheme_name(Scheme scheme);
bool parse_scheme(const std::string& name, Scheme* out);

/// Geometry the material needs that the mesh alone does not give.
struct ParameterizationOptions {
  /// 1D beams: cross-section area (m^2) and second moment of area I (m^4). If zero, a solid
  /// rectangular section of `section_width` x material.thickness is assumed.
  double beam_area = 0.0;
  double beam_inertia = 0.0;
  double section_width = 0.0;  // m
  /// Weight of soft conditions relative to each other in least-squares schemes (documented per
  /// scheme in docs/thesis-validation.md).
  double stretch_weight = 1.0;
  double bend_weight = 1.0;
  /// 2D wang-ch6 preload rows, relative to the bending magnitude (6.66) row (weight
  /// sqrt(bend_weight)): the zero-prestress rows (6.55)-(6.57) and the isotropy rows (6.60)-(6.63).
  /// The defaults come from a sweep over the Sec. 6.4.1 plates (`trocar validate --case
  /// plate-weight-sweep`, docs/thesis-validation.md); the plate response is very sensitive to them.
  double prestress_weight = 1.0;
  double isotropy_weight = 0.06;
};

struct ParameterizationReport {
  std::string scheme;                    // scheme_name()
  std::vector<double> node_residual;     // (nnode) per-node condition residual, scheme-defined units
  double max_residual = 0.0;
  double rest_imbalance = 0.0;           // N, max |net preload| over free nodes
  /// Flat 2D meshes with preload: negative eigenvalues of the out-of-plane stiffness of the free
  /// sheet (transverse_negative_modes; > 0 also adds a warning). -1: not checked (1D, 3D).
  int transverse_negative_modes = -1;
  double solve_seconds = 0.0;            // wall time of the solve
  int iterations = 0;                    // least-squares active-set iterations (0 for closed forms)
  std::vector<std::string> warnings;     // e.g. "spring networks are locked to nu = 1/4 ..."
};

/// Fills `model` (see above) and reports. Errors: impossible material, a scheme that does not
/// apply to this mesh (e.g. "wang-ch7" on a chain), infeasible constraints.
Result<ParameterizationReport> parameterize(TissueModel& model, const Material& material,
                                            Scheme scheme,
                                            const ParameterizationOptions& options = {});

}  // namespace trocar
