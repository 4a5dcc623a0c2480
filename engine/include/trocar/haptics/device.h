// Haptic devices: what the 1 kHz loop reads from an instrument and writes back to it.
//
// A Device is polled by the haptic thread only (one read and one write per 1 ms tick), so
// implementations need no locking. read() and write() must not allocate or block for long; a
// device that cannot answer returns kNoData (transient) or kFailed (fatal), and the loop ends the
// session cleanly when a device stays silent longer than HapticSettings::device_timeout.
// Units: m, m/s, rad, rad/s, N, N*m, s. Frames: world frame of the scene, z up.
#pragma once

#include <cstdint>

#include "trocar/haptics/quat.h"
#include "trocar/instrument_buttons.h"
#include "trocar/vec3.h"

namespace trocar::haptics {

/// Instrument buttons, as bits of DeviceInput::buttons: the engine's one button enum
/// (trocar/instrument_buttons.h; bit 0 jaw close, bit 1 staple fire, bit 2 cautery, as the plugin ABI).
using Button = trocar::InstrumentButton;
using trocar::kButtonCautery;
using trocar::kButtonJawClose;
using trocar::kButtonNone;
using trocar::kButtonStapleFire;

/// Which point of the instrument DeviceInput::position (and linear_velocity) is. The engine's
/// haptic bridge (trocar/world_haptics.h) works in HANDLE space; a kTip device is put behind its
/// port adapter (TipToHandleDevice), which converts the reading to the handle through the port.
/// See docs/haptics.md, "Device convention".
enum class DeviceFrame : std::uint8_t {
  kHandle = 0,  ///< position = handle offset from the port (world axes, m of device motion, before
                ///< InstrumentDef::motion_scale): InstrumentInput::handle_offset
  kTip = 1,     ///< position = instrument tip in the world frame (scripted keyframes, replays,
                ///< plugins of ABI v1, the viewer's mouse)
};

/// One reading of the instrument, taken at `time`.
struct DeviceInput {
  double time = 0.0;           // s, loop clock (seconds since the loop started)
  Vec3 position;               // m, the handle offset or the tip (Device::frame()), world axes
  Quat orientation;            // rotation of the instrument frame into the world frame; its twist
                               // about the shaft axis is the instrument's roll (identity = roll 0)
  Vec3 linear_velocity;        // m/s of `position`
  Vec3 angular_velocity;       // rad/s, world frame
  double jaw_angle = 0.0;      // rad, 0 = closed
  std::uint32_t buttons = 0;   // InstrumentButton bits
};

/// What the loop commands. `torque` is ignored by 3-DOF devices.
struct DeviceOutput {
  Vec3 force;    // N, applied to the user's hand at the handle (handle space: the port's lever is
                 // included), world frame
  Vec3 torque;   // N*m
};

/// Hardware limits, as data the loop enforces. Zero means "no limit" only for max_torque; the
/// others must be positive (validate_limits()).
struct DeviceLimits {
  double max_force = 3.3;         // N, peak force (Touch: 3.3 N, Touch X: 7.9 N)
  double max_stiffness = 1000.0;  // N/m, largest stiffness the device renders cleanly
  double max_force_rate = 500.0;  // N/s, largest change of force per second
  double max_torque = 0.0;        // N*m; 0 = the device has no torque output
  double damping = 0.5;           // N*s/m, the device's own mechanical damping b (passivity)
};

enum class DeviceStatus : std::uint8_t {
  kOk = 0,      ///< a fresh reading (read) or the command was accepted (write)
  kNoData = 1,  ///< nothing new this tick; the loop keeps the previous reading
  kFailed = 2,  ///< the device is gone; the loop ends the session
};

class Device {
 public:
  virtual ~Device();
  /// Short name for logs and reports, e.g. "scripted:path.csv".
  virtual const char* name() const = 0;
  /// What DeviceInput::position is. Devices that report the tip (the default) are adapted to the
  /// handle by the engine's bridge; a device that reports the handle overrides this.
  virtual DeviceFrame frame() const { return DeviceFrame::kTip; }
  virtual DeviceLimits limits() const = 0;
  /// Reads the instrument at loop time `now` (s). Called once per tick from the haptic thread.
  virtual DeviceStatus read(double now, DeviceInput* out) = 0;
  /// Sends a force command (already clamped, rate limited and finite).
  virtual DeviceStatus write(const DeviceOutput& out) = 0;
};

/// The device that does nothing: the pose stays at the origin, forces are dropped.
class NullDevice final : public Device {
 public:
  explicit NullDevice(DeviceLimits limits = {}) : limits_(limits) {}
  const char* name() const override { return "null"; }
  DeviceLimits limits() const override { return limits_; }
  DeviceStatus read(double now, DeviceInput* out) override;
  DeviceStatus write(const DeviceOutput& out) override;

 private:
  DeviceLimits limits_;
};

}  // namespace trocar::haptics
