// The local force model's evaluation (trocar/haptics/local_model.h).
#include "trocar/haptics/local_model.h"

#include <cmath>

namespace trocar::haptics {

Vec3 evaluate_linear(const LocalForceModel& model, double t, const Vec3& x, const Vec3& v) {
  Vec3 f = model.f0 + model.stiffness * (x - model.x0) + model.damping * (v - model.v0);
  if (model.coupling_stiffness != 0.0 || model.coupling_damping != 0.0) {
    const Vec3 proxy = model.proxy_position + model.proxy_velocity * (t - model.t0);
    f += model.coupling_stiffness * (proxy - x) + model.coupling_damping * (model.proxy_velocity - v);
  }
  return f;
}

Vec3 evaluate_hold(const LocalForceModel& model) {
  return evaluate_linear(model, model.t0, model.x0, model.v0);
}

bool model_is_finite(const LocalForceModel& model) {
  if (!std::isfinite(model.t0) || !is_finite(model.x0) || !is_finite(model.v0) ||
      !is_finite(model.f0) || !is_finite(model.proxy_position) ||
      !is_finite(model.proxy_velocity) || !is_finite(model.torque) ||
      !std::isfinite(model.coupling_stiffness) || !std::isfinite(model.coupling_damping)) {
    return false;
  }
  for (int i = 0; i < 9; ++i) {
    if (!std::isfinite(model.stiffness.m[i]) || !std::isfinite(model.damping.m[i])) return false;
  }
  return true;
}

}  // namespace trocar::haptics
