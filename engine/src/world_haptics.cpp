// The engine's haptic bridge (trocar/world_haptics.h): port kinematics, the handle-space force
// model through the fulcrum Jacobian, the tip-to-handle adapter and DeviceBridge.
#include "trocar/world_haptics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace trocar {

namespace {

// as World's own helper (world.cpp): a zero vector stays zero
Vec3 unit_or_zero(const Vec3& v) {
  const double n = norm(v);
  return n > 0.0 ? v / n : v;
}

// angle wrapped into (-pi, pi]
double wrap_angle(double a) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  a = std::remainder(a, kTwoPi);  // [-pi, pi]
  return a <= -std::numbers::pi ? a + kTwoPi : a;
}

const InstrumentDef* find_def(const World& world, InstrumentId id) {
  if (!world.is_valid(id)) return nullptr;
  for (const InstrumentDef& d : world.def().instruments)
    if (d.name == world.name(id)) return &d;
  return nullptr;
}

}  // namespace

// ---- port kinematics ---------------------------------------------------------------------------

Vec3 shaft_axis(const InstrumentDef& def, const Vec3& handle_offset) {
  const Vec3 handle = def.port + def.motion_scale * handle_offset;
  const Vec3 d = def.port - handle;
  const double n = norm(d);
  return n > 1e-9 ? d / n : Vec3{0.0, 0.0, -1.0};
}

Vec3 handle_offset_for_tip(const InstrumentDef& def, const Vec3& tip, const Vec3& fallback_axis) {
  Vec3 dir = tip - def.port;
  if (norm(dir) < 1e-9) dir = fallback_axis;
  const Vec3 axis = unit_or_zero(dir);
  const Vec3 handle = tip - (def.shaft_length + def.jaw_length) * axis;
  return (handle - def.port) / def.motion_scale;
}

Mat3 fulcrum_jacobian(const InstrumentDef& def, const Vec3& handle_offset) {
  Mat3 j;
  // step relative to the offset length: the map is smooth away from the port
  const double h = 1e-6 * std::max(norm(handle_offset), 1e-3);
  for (int c = 0; c < 3; ++c) {
    Vec3 plus = handle_offset, minus = handle_offset;
    plus[c] += h;
    minus[c] -= h;
    const Vec3 d = (fulcrum_tip(def, plus) - fulcrum_tip(def, minus)) / (2.0 * h);
    for (int r = 0; r < 3; ++r) j(r, c) = d[r];
  }
  return j;
}

double lever_ratio(const InstrumentDef& def, const Vec3& handle_offset) {
  const double outside = def.motion_scale * norm(handle_offset);
  const double inside = def.shaft_length + def.jaw_length - outside;
  return outside > 0.0 ? inside / outside : 0.0;
}

double twist_about(const haptics::Quat& q_in, const Vec3& axis) {
  const haptics::Quat q = haptics::normalized(q_in);
  const double p = q.x * axis.x + q.y * axis.y + q.z * axis.z;  // sin(twist / 2), scaled
  if (p == 0.0) return 0.0;  // no twist (and no -0.0)
  return wrap_angle(2.0 * std::atan2(p, q.w));
}

// ---- force model -------------------------------------------------------------------------------

haptics::LocalForceModel device_force_model(const World& world, InstrumentId id, double loop_time,
                                            std::uint32_t step_flags) {
  haptics::LocalForceModel out;
  const InstrumentDef* def = find_def(world, id);
  if (def == nullptr) {
    out.flags = haptics::kModelBad;
    return out;
  }
  const InstrumentInput& in = world.instrument_input(id);
  const LocalForceModel tip = world.force_model(id);
  const Mat3 j = fulcrum_jacobian(*def, in.handle_offset);
  const Mat3 jt = transpose(j);
  out.sequence = world.step_count();
  out.t0 = loop_time;
  out.x0 = in.handle_offset;
  out.v0 = in.handle_velocity;
  // the tip model is taken at the tip of this very input (the instrument is kinematic), so no
  // re-centring is needed: F_handle = J^T f0, K_handle = J^T K J
  out.f0 = jt * tip.f0;
  out.stiffness = jt * (tip.stiffness * j);
  const bool idle = world.contact_count(id) == 0 && world.grasped_count(id) == 0;
  out.flags = ((step_flags & kStepFlagsBadForHaptics) != 0 ? haptics::kModelBad : 0u) |
              (idle ? haptics::kModelNoForce : 0u);
  return out;
}

// ---- devices -----------------------------------------------------------------------------------

TipToHandleDevice::TipToHandleDevice(haptics::Device& tip_device, const InstrumentDef& def)
    : inner_(&tip_device), def_(def) {
  const Vec3 d = def.initial_tip - def.port;
  axis_ = norm(d) > 0.0 ? d / norm(d) : Vec3{0.0, 0.0, -1.0};
}

haptics::DeviceStatus TipToHandleDevice::read(double now, haptics::DeviceInput* out) {
  haptics::DeviceInput tip = *out;
  const haptics::DeviceStatus st = inner_->read(now, &tip);
  if (st != haptics::DeviceStatus::kOk) return st;
  const Vec3 offset = handle_offset_for_tip(def_, tip.position, axis_);
  // handle velocity: the inverse kinematics' directional derivative along the tip velocity
  Vec3 velocity;
  const double speed = norm(tip.linear_velocity);
  if (speed > 0.0 && std::isfinite(speed)) {
    const Vec3 u = tip.linear_velocity / speed;
    const double h = 1e-6 * std::max(norm(tip.position - def_.port), 1e-3);
    velocity = (handle_offset_for_tip(def_, tip.position + h * u, axis_) -
                handle_offset_for_tip(def_, tip.position - h * u, axis_)) *
               (speed / (2.0 * h));
  } else {
    velocity = tip.linear_velocity;  // zero (or non-finite: the haptic core rejects the reading)
  }
  axis_ = shaft_axis(def_, offset);
  *out = tip;
  out->position = offset;
  out->linear_velocity = velocity;
  return st;
}

haptics::DeviceStatus TipToHandleDevice::write(const haptics::DeviceOutput& out) { return inner_->write(out); }

DeviceBridge::DeviceBridge(const World& world, InstrumentId id, haptics::Device& device)
    : id_(id), device_(&device) {
  if (const InstrumentDef* d = find_def(world, id)) def_ = *d;
  if (device.frame() == haptics::DeviceFrame::kTip) adapter_ = std::make_unique<TipToHandleDevice>(device, def_);
}

InstrumentInput DeviceBridge::instrument_input(const haptics::DeviceInput& reading) {
  InstrumentInput in;
  in.handle_offset = reading.position;
  in.handle_velocity = reading.linear_velocity;
  const double twist = twist_about(reading.orientation, shaft_axis(def_, reading.position));
  if (std::isfinite(twist)) roll_ = roll_ + wrap_angle(twist - roll_);  // the turn nearest the last roll
  in.roll = roll_;
  in.jaw_closed = (reading.buttons & kButtonJawClose) != 0 || reading.jaw_angle < kDeviceJawClosedBelow;
  in.buttons = reading.buttons & kButtonKnownMask;
  return in;
}

}  // namespace trocar
