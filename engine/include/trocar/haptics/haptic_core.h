// HapticCore: one tick of the 1 kHz haptic loop as a deterministic function of
// (loop time, device reading, latest published model) plus the core's own small state (previous
// output, fade ramp, counters). The real-time thread (haptic_loop.h) is a thin wrapper around it;
// tests drive it with a simulated clock.
//
// Per tick:
//   1. device reading: a failed or non-finite reading keeps the previous one; a device silent for
//      longer than device_timeout ends the session (TickResult::end_session).
//   2. force: the local linear model (default) or a zero-order hold of the model's force. In the
//      linear mode K is scaled down if ||K||_inf exceeds the device's max_stiffness (the coupling
//      stiffness kc is physics' choice and is not touched; keep it within the limit too).
//   3. stall / bad state: if the model is older than stall_timeout, flagged kModelBad, or gives a
//      non-finite force, the force fades linearly from the last output to zero over fade_time
//      (<= 50 ms), and stays zero until a fresh good model arrives.
//   4. clamp |F| to the device's max force (direction kept), then limit |F - F_prev| to
//      max_force_rate * period (the fade itself is not rate limited: moving to zero is safe).
//   5. the command written is always finite.
// No allocation, no system calls, no virtual calls.
#pragma once

#include <cstdint>

#include "trocar/haptics/device.h"
#include "trocar/haptics/local_model.h"
#include "trocar/result.h"

namespace trocar::haptics {

enum class ForceMode : std::uint8_t {
  kLocalLinear = 0,  ///< F0 + K dx + D dv + coupling, evaluated every tick
  kZeroOrderHold = 1 ///< the model's force at its own instant, held until the next step
};

struct HapticSettings {
  double period = 1e-3;            // s; the loop always runs at 1 kHz, tests may change it
  ForceMode mode = ForceMode::kLocalLinear;
  double stall_timeout = 0.05;     // s without a new physics model before the force fades
  double fade_time = 0.04;         // s from full force to zero; must be in (0, 0.05]
  double device_timeout = 0.1;     // s of kNoData/kFailed readings before the session ends
  DeviceLimits limits;             // usually Device::limits()
};

/// The largest virtual-wall stiffness (N/m) a sampled loop renders passively (Colgate & Brown):
/// a wall sampled every `period` s and held (zero-order) behaves like a spring plus a negative
/// damper of K*T/2, so with the device's own damping b it stays passive while K <= 2 b / T.
/// Virtual damping B computed from differenced positions tightens this to K <= 2 (b - |B|) / T.
inline double passive_stiffness_limit(double device_damping, double period) {
  return 2.0 * device_damping / period;
}

/// Checks ranges (positive period and timeouts, fade_time <= 50 ms, positive limits) and names
/// the bad field.
Result<void> validate_settings(const HapticSettings& settings);

/// Why the force this tick is what it is.
enum TickFlags : std::uint32_t {
  kTickOk = 0,
  kTickNoModel = 1u << 0,       ///< nothing published yet: zero force
  kTickStalled = 1u << 1,       ///< model older than stall_timeout: fading
  kTickBadModel = 1u << 2,      ///< model flagged bad or non-finite force: fading
  kTickClamped = 1u << 3,       ///< |F| was reduced to max_force
  kTickRateLimited = 1u << 4,   ///< the change of F was limited
  kTickDeviceStale = 1u << 5,   ///< the device gave no fresh reading; the previous one was used
  kTickBadInput = 1u << 6,      ///< the device reading was not finite and was ignored
  kTickDeviceLost = 1u << 7,    ///< the device stayed silent past device_timeout: end the session
  kTickStiffnessLimited = 1u << 8,  ///< K was scaled down to the device's max_stiffness
};

struct TickResult {
  DeviceOutput output;           // what to write to the device (finite)
  DeviceInput input;             // the reading the force was computed from
  Vec3 raw_force;                // N, model force before fading, clamping and rate limiting
  double fade = 1.0;             // 1 = full force, 0 = faded out
  std::uint32_t flags = kTickOk;
  bool end_session = false;
};

/// Counters over the core's life, for reports.
struct HapticCounters {
  std::uint64_t ticks = 0;
  std::uint64_t clamped = 0;
  std::uint64_t rate_limited = 0;
  std::uint64_t stalled = 0;
  std::uint64_t bad_model = 0;
  std::uint64_t bad_input = 0;
  std::uint64_t device_stale = 0;
  std::uint64_t stiffness_limited = 0;
  std::uint64_t models_seen = 0;  // distinct model sequence numbers used
};

class HapticCore {
 public:
  explicit HapticCore(const HapticSettings& settings);

  /// One tick at loop time `now` (s). `read_status` is what Device::read returned and `reading`
  /// what it filled in; `model` is the latest published model (sequence 0 = none yet).
  TickResult tick(double now, DeviceStatus read_status, const DeviceInput& reading,
                  const LocalForceModel& model);

  const HapticSettings& settings() const { return settings_; }
  const HapticCounters& counters() const { return counters_; }
  /// The last command produced.
  const DeviceOutput& last_output() const { return last_output_; }

 private:
  HapticSettings settings_;
  HapticCounters counters_;
  DeviceInput last_input_;
  bool have_input_ = false;
  double last_fresh_input_time_ = 0.0;
  bool started_ = false;
  DeviceOutput last_output_;
  std::uint64_t last_sequence_ = 0;
  double last_sequence_change_ = 0.0;  // loop time at which the current sequence was first seen
  // fade state
  bool fading_ = false;
  double fade_start_ = 0.0;
  DeviceOutput fade_from_;
};

}  // namespace trocar::haptics
