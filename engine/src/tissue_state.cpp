#include "trocar/tissue_state.h"

#include <cmath>

namespace trocar {

TissueState make_rest_state(const TissueModel& model) {
  TissueState s;
  const std::size_t n = model.node_rest_pos.size();
  s.pos = model.node_rest_pos;
  s.vel.assign(n, Vec3{});
  s.force.assign(n, Vec3{});
  s.external_force.assign(n, Vec3{});
  return s;
}

bool state_is_finite(const TissueState& state) {
  for (const Vec3& p : state.pos)
    if (!is_finite(p)) return false;
  for (const Vec3& v : state.vel)
    if (!is_finite(v)) return false;
  return true;
}

}  // namespace trocar
