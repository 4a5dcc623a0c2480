#include "trocar/material.h"

#include <cmath>
#include <string>

namespace trocar {

Result<void> validate_material(const Material& m) {
  const std::string where = "material '" + (m.name.empty() ? std::string("unnamed") : m.name) + "'";
  if (!std::isfinite(m.young_modulus) || m.young_modulus <= 0.0)
    return make_error(where, "young_modulus must be > 0 Pa, got " + std::to_string(m.young_modulus));
  if (!std::isfinite(m.poisson_ratio) || m.poisson_ratio <= -1.0 || m.poisson_ratio >= 0.5)
    return make_error(where, "poisson_ratio must lie in (-1, 0.5), got " +
                                 std::to_string(m.poisson_ratio));
  if (!std::isfinite(m.density) || m.density <= 0.0)
    return make_error(where, "density must be > 0 kg/m^3, got " + std::to_string(m.density));
  if (!std::isfinite(m.thickness) || m.thickness < 0.0)
    return make_error(where, "thickness must be >= 0 m, got " + std::to_string(m.thickness));
  if (!std::isfinite(m.damping_ratio) || m.damping_ratio < 0.0)
    return make_error(where, "damping_ratio must be >= 0 1/s, got " + std::to_string(m.damping_ratio));
  if (!std::isfinite(m.tear_strain) || m.tear_strain < 0.0)
    return make_error(where, "tear_strain must be >= 0, got " + std::to_string(m.tear_strain));
  return {};
}

}  // namespace trocar
