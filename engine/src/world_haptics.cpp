// device_force_model(): tip-space contact model -> device-space model through the fulcrum Jacobian.
#include "trocar/world_haptics.h"

#include <cmath>

namespace trocar {

haptics::Mat3 fulcrum_jacobian(const InstrumentDef& def, const Vec3& handle_offset) {
  haptics::Mat3 j;
  // step relative to the offset length: the map is smooth away from the port
  const double h = 1e-6 * std::max(norm(handle_offset), 1e-3);
  for (int c = 0; c < 3; ++c) {
    Vec3 plus = handle_offset, minus = handle_offset;
    plus[c] += h;
    minus[c] -= h;
    const Vec3 d = (fulcrum_tip(def, plus) - fulcrum_tip(def, minus)) / (2.0 * h);
    for (int r = 0; r < 3; ++r) j.m[3 * r + c] = d[r];
  }
  return j;
}

haptics::LocalForceModel device_force_model(const World& world, InstrumentId id, double loop_time,
                                            std::uint32_t step_flags) {
  haptics::LocalForceModel out;
  if (!world.is_valid(id)) {
    out.flags = haptics::kModelBad;
    return out;
  }
  const InstrumentDef* def = nullptr;
  for (const InstrumentDef& d : world.def().instruments)
    if (d.name == world.name(id)) def = &d;
  if (def == nullptr) {
    out.flags = haptics::kModelBad;
    return out;
  }
  const InstrumentInput& in = world.instrument_input(id);
  const LocalForceModel tip = world.force_model(id);
  const haptics::Mat3 j = fulcrum_jacobian(*def, in.handle_offset);
  out.sequence = world.step_count();
  out.t0 = loop_time;
  out.x0 = in.handle_offset;
  out.v0 = in.handle_velocity;
  // F_device = J^T f0
  for (int c = 0; c < 3; ++c) {
    double s = 0.0;
    for (int r = 0; r < 3; ++r) s += j.m[3 * r + c] * tip.f0[r];
    out.f0[c] = s;
  }
  // K_device = J^T K J
  double kj[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k) s += tip.stiffness[static_cast<std::size_t>(3 * r + k)] * j.m[3 * k + c];
      kj[3 * r + c] = s;
    }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k) s += j.m[3 * k + r] * kj[3 * k + c];
      out.stiffness.m[3 * r + c] = s;
    }
  const bool idle = world.contact_count(id) == 0 && world.grasped_count(id) == 0;
  out.flags = (step_flags != kStepOk ? haptics::kModelBad : 0u) | (idle ? haptics::kModelNoForce : 0u);
  return out;
}

}  // namespace trocar
