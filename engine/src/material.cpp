#include "trocar/material.h"

#include <string>

#include "trocar/def_limits.h"

namespace trocar {

Result<void> validate_material(const Material& m) {
  const std::string where = "material '" + (m.name.empty() ? std::string("unnamed") : m.name) + "'";
  // the bounds scenarios are checked against (trocar/def_limits.h), reported with the member names
  const limits::MaterialLimits& L = limits::material;
  const struct { const Bound& bound; const char* field; double value; } fields[] = {
      {L.E, "young_modulus", m.young_modulus}, {L.nu, "poisson_ratio", m.poisson_ratio},
      {L.density, "density", m.density},       {L.thickness, "thickness", m.thickness},
      {L.damping, "damping_ratio", m.damping_ratio}, {L.tear_strain, "tear_strain", m.tear_strain}};
  for (const auto& f : fields)
    if (!f.bound.admits(f.value)) return make_error(where, out_of_range(f.bound, f.field, f.value));
  return {};
}

}  // namespace trocar
