// The engine's haptic bridge: device reading -> instrument input, world force model -> device
// force model. It is the one path between a haptics::Device and a World; sessions (session/) and
// the tests use it the same way. docs/haptics.md, "Device convention", has the full convention.
//
// Device convention (HANDLE space):
//   - DeviceInput::position is the handle offset from the port: world axes, m of device motion
//     (the world's handle is port + motion_scale * position) = InstrumentInput::handle_offset;
//     linear_velocity is its rate.
//   - DeviceInput::orientation rotates the instrument frame into the world frame. The port fixes
//     the shaft direction, so only its twist about the shaft axis (handle -> tip, right-handed)
//     is used: that angle is InstrumentInput::roll (identity = roll 0 = the engine's reference jaw
//     plane for that shaft direction). The swing part (tilt) is ignored.
//   - Jaw: closed when kButtonJawClose is set or jaw_angle < kDeviceJawClosedBelow; buttons pass
//     as InstrumentButton bits.
//   - The force sent back (DeviceOutput::force) is the force on the hand at the handle, world axes:
//     the port's lever is included.
// Devices that report the TIP instead (DeviceFrame::kTip: scripted keyframes, replays, ABI-v1
// plugins, the viewer's mouse) are wrapped in TipToHandleDevice, which converts the reading to the
// handle through the port (inverse fulcrum kinematics) and passes the handle force through.
//
// Force model: World::force_model() gives F(tip) = f0 + K (tip - x0) at the instrument tip, in
// world axes. The handle moves the tip through the fulcrum: tip = fulcrum_tip(def, handle_offset).
// With J = d tip / d handle_offset (3x3, evaluated at the current input), virtual work gives the
// force the device must render and its stiffness:
//   F_handle = J^T f0,   K_handle = J^T K J.
// The lever of the port is inside J: with the handle h = motion_scale * |handle_offset| above the
// port and the tip d = shaft_length + jaw_length - h below it, a lateral tip force F is felt at the
// handle as -(d / h) * motion_scale * F (reversed and scaled by the inside/outside ratio, as with a
// real instrument) and an axial one as motion_scale * F.
#pragma once

#include <cstdint>
#include <memory>

#include "trocar/haptics/device.h"
#include "trocar/haptics/local_model.h"
#include "trocar/world.h"

namespace trocar {

/// Step flags that make the device model untrustworthy (kModelBad: the haptic loop fades the force
/// out): a non-finite state, a step the guard rejected, a frozen tissue. Solver non-convergence and
/// ignored bad inputs are reported by the world but do not fade the force.
inline constexpr std::uint32_t kStepFlagsBadForHaptics = kStepNonFinite | kStepGuardRejected | kStepFrozen;

/// rad: a device jaw angle below this counts as closed.
inline constexpr double kDeviceJawClosedBelow = 0.05;

// ---- port kinematics ---------------------------------------------------------------------------

/// Unit shaft axis, handle -> tip, for a handle offset (as InstrumentPose::axis; -z for an offset
/// at the port).
Vec3 shaft_axis(const InstrumentDef& def, const Vec3& handle_offset);

/// Inverse fulcrum kinematics: the handle offset whose tip (fulcrum_tip()) is `tip` (m, world).
/// `fallback_axis` (unit, handle -> tip) is used when the tip is at the port. World::input_for_tip()
/// is this function with the instrument's current axis as fallback.
Vec3 handle_offset_for_tip(const InstrumentDef& def, const Vec3& tip, const Vec3& fallback_axis);

/// J = d tip / d handle_offset (row-major 3x3) at `handle_offset`, by central differences of
/// fulcrum_tip().
Mat3 fulcrum_jacobian(const InstrumentDef& def, const Vec3& handle_offset);

/// Lateral lever ratio d / h of the port at `handle_offset`: tip depth below the port over the
/// handle's distance above it (h = motion_scale * |handle_offset|, d = shaft + jaw length - h).
double lever_ratio(const InstrumentDef& def, const Vec3& handle_offset);

/// Twist angle (rad, in (-pi, pi]) of the rotation `q` about the unit `axis` (swing-twist
/// decomposition: q = swing * twist, twist a rotation about `axis`). 0 for the identity.
double twist_about(const haptics::Quat& q, const Vec3& axis);

// ---- force model -------------------------------------------------------------------------------

/// Handle-space model for one instrument: x0 = the instrument's current handle_offset input, v0 its
/// handle_velocity, f0 = J^T f0_tip, K = J^T K_tip J, t0 = `loop_time` (s, the haptic loop clock
/// the host stamps), sequence = the world step count. Coupling terms are zero (the world's
/// instruments are kinematic). flags has kModelBad for an invalid id or when `step_flags` has a
/// kStepFlagsBadForHaptics bit, and kModelNoForce when there is no contact or grasp.
haptics::LocalForceModel device_force_model(const World& world, InstrumentId id, double loop_time,
                                            std::uint32_t step_flags = kStepOk);

// ---- devices -----------------------------------------------------------------------------------

/// The port adapter for a device that reports the instrument TIP (DeviceFrame::kTip): read()
/// converts the tip to the handle offset through the port (handle_offset_for_tip(); the tip
/// velocity through the inverse kinematics' derivative) and passes time, orientation, angular
/// velocity, jaw and buttons unchanged; write() passes the handle-space force to the device
/// unchanged. Called from one thread (the haptic thread or the session's), like any Device.
class TipToHandleDevice final : public haptics::Device {
 public:
  /// `tip_device` must outlive the adapter.
  TipToHandleDevice(haptics::Device& tip_device, const InstrumentDef& def);
  const char* name() const override { return inner_->name(); }
  haptics::DeviceFrame frame() const override { return haptics::DeviceFrame::kHandle; }
  haptics::DeviceLimits limits() const override { return inner_->limits(); }
  /// On anything but kOk, `out` is left as it was (the caller keeps its previous reading).
  haptics::DeviceStatus read(double now, haptics::DeviceInput* out) override;
  haptics::DeviceStatus write(const haptics::DeviceOutput& out) override;

 private:
  haptics::Device* inner_;
  InstrumentDef def_;
  Vec3 axis_;  // shaft axis of the last reading: the fallback for a tip at the port
};

/// The bridge between one device and one instrument of a world. Sessions hold one per driven
/// instrument: the haptic loop runs on device(), each physics step sets
/// instrument_input(reading) and publishes force_model().
class DeviceBridge {
 public:
  /// `device` must outlive the bridge; a kTip device is put behind a TipToHandleDevice. An invalid
  /// id gives a bridge whose force models are flagged kModelBad.
  DeviceBridge(const World& world, InstrumentId id, haptics::Device& device);

  /// The handle-space device (the adapter, or the device itself if it reports the handle).
  haptics::Device& device() { return adapter_ ? *adapter_ : *device_; }
  /// True if the device reports the tip and is adapted.
  bool adapted() const { return adapter_ != nullptr; }

  /// A handle-space reading -> the instrument input: handle_offset = position, handle_velocity =
  /// linear_velocity, roll = twist of the orientation about the shaft axis (unwrapped against the
  /// previous call so it stays continuous past +-pi), jaw_closed = kButtonJawClose set or
  /// jaw_angle < kDeviceJawClosedBelow, buttons = the reading's.
  InstrumentInput instrument_input(const haptics::DeviceInput& reading);

  /// device_force_model() for this instrument.
  haptics::LocalForceModel force_model(const World& world, double loop_time, std::uint32_t step_flags) const {
    return device_force_model(world, id_, loop_time, step_flags);
  }

  InstrumentId instrument() const { return id_; }

 private:
  InstrumentId id_;
  InstrumentDef def_;
  haptics::Device* device_;
  std::unique_ptr<TipToHandleDevice> adapter_;
  double roll_ = 0.0;  // rad, last roll handed out (unwrapping)
};

}  // namespace trocar
