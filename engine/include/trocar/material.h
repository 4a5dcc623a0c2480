// Material: the continuum constants a tissue or mesh is parameterized from.
#pragma once

#include <string>

#include "trocar/result.h"

namespace trocar {

struct Material {
  std::string name;
  double young_modulus = 0.0;   // E, Pa
  double poisson_ratio = 0.0;   // nu, dimensionless, -1 < nu < 0.5
  double density = 0.0;         // rho, kg/m^3
  double thickness = 0.0;       // h, m; plates and membranes only (0 for solids)
  double damping_ratio = 0.0;   // node damping per unit mass, 1/s (gamma_i = ratio * m_i)
  double tear_strain = 0.0;     // engineering strain at which a spring counts as torn; 0 = never
};

/// Rejects impossible materials with a message naming the material and field: every number must
/// lie within its bound in trocar/def_limits.h (limits::material: E in (0, 1e12] Pa, nu in
/// (-1, 0.5), ...), which the scenario loader checks too.
Result<void> validate_material(const Material& material);

/// Shear modulus G = E / (2 (1 + nu)), Pa.
inline double shear_modulus(const Material& m) { return m.young_modulus / (2.0 * (1.0 + m.poisson_ratio)); }

}  // namespace trocar
