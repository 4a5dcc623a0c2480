// SessionHaptics: the haptic side of run_session() (see trocar/session/haptic_stats.h for the modes).
//
// Threaded (realtime): start() runs the real haptics::HapticLoop at 1 kHz on the device; physics
// reads latest_input() before a step and publish()es the step's force model after it, both through
// the loop's seqlocks (lock-free, the loop never waits for physics). A tick observer records each
// period into a buffer sized at construction, so the haptic thread never allocates.
// Synchronous (default): tick_sync() runs one HapticCore tick per physics step on the session
// thread with the simulated clock, so the force written to the device goes through the same
// clamp / rate limit / fade as in the threaded mode.
//
// The device side goes through the engine's haptic bridge (trocar/world_haptics.h, DeviceBridge):
// the loop runs on the bridge's handle-space device (a tip-reporting device is behind the port
// adapter) and the model published is the bridge's handle-space model, fulcrum lever included.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "trocar/haptics/haptic_core.h"
#include "trocar/haptics/haptic_loop.h"
#include "trocar/session/haptic_stats.h"
#include "trocar/result.h"
#include "trocar/world.h"
#include "trocar/world_haptics.h"

#include "trocar/metrics/store.h"

namespace trocar::session {

class SessionHaptics {
 public:
  /// `expected_seconds` sizes the period buffer (ticks beyond it still count toward max/missed).
  SessionHaptics(const haptics::DeviceLimits& limits, double physics_dt, double expected_seconds);
  ~SessionHaptics();
  SessionHaptics(const SessionHaptics&) = delete;
  SessionHaptics& operator=(const SessionHaptics&) = delete;

  // ---- threaded mode ----
  /// Starts the 1 kHz loop on `device` and waits (up to 1 s) for its first tick. `log` gets the
  /// loop's few messages (possibly from the haptic thread).
  Result<void> start(haptics::Device& device, std::function<void(const std::string&)> log);
  bool threaded() const { return threaded_; }
  /// False once the loop ended by itself (device lost).
  bool running() const { return loop_.running(); }
  std::string end_message() const { return loop_.report().message; }
  /// true when the haptic thread ended because the device sent only non-finite readings
  bool ended_on_invalid_readings() const {
    return loop_.report().end_reason == haptics::LoopEnd::kDeviceInvalid;
  }
  haptics::DeviceInput latest_input() const { return loop_.latest_input(); }
  /// The device state at simulated time `t` (s): the latest reading moved along its own velocity
  /// from the reading's loop time to `t` (first-order hold). Physics steps wake up with sleep
  /// jitter, so without this a step would sometimes see the same 1 ms reading twice and the next
  /// one skip a reading: a 2 ms jump of the tool in one step. Call mark_sim_start() at t = 0.
  haptics::DeviceInput input_at(double t) const;
  void mark_sim_start() { sim_offset_ = loop_.now(); }
  /// Publishes the bridge's handle-space model after a step (physics thread).
  void publish(const DeviceBridge& bridge, const World& world, std::uint32_t step_flags);

  // ---- synchronous mode ----
  /// One tick at simulated time `now` (s) with the bridge's model of the step just taken; `in` is
  /// the handle-space reading of the bridge's device.
  haptics::TickResult tick_sync(double now, haptics::DeviceStatus status, const haptics::DeviceInput& in,
                                const DeviceBridge& bridge, const World& world, std::uint32_t step_flags);

  /// Stops the loop (threaded) and returns the statistics. Call once, at the end.
  HapticStats finish();

 private:
  static void observe(void* self, const haptics::TickRecord& r);
  static void log_message(void* self, const char* message);
  void record(double period, bool missed, const haptics::TickResult& r);

  haptics::DeviceLimits limits_;
  double dt_;
  bool threaded_ = false;
  bool finished_ = false;
  haptics::HapticLoop loop_;
  haptics::HapticCore core_;
  std::function<void(const std::string&)> log_;
  // written by the ticking thread only; read after it joined
  std::vector<float> periods_;  // s
  std::size_t period_count_ = 0;
  std::uint64_t missed_ = 0;
  double max_period_ = 0.0, max_force_ = 0.0, last_now_ = -1.0;
  double sim_offset_ = 0.0;  // s, loop clock at simulated time 0
  std::atomic<std::uint64_t> ticks_{0};
};

/// Percentile by nearest rank (q in [0,1]) of `v`, which is sorted in place; 0 when empty.
double percentile_sorted(std::vector<double>& v, double q);

struct SessionResult;

/// Stores the result's haptic statistics, physics step times and procedure (Lua) times per step as
/// perf_counters of the session at session time `t` (names in docs/performance.md, "Drill (flap
/// retraction)").
Result<void> store_session_counters(metrics::Store& store, std::int64_t session, double t,
                                    const SessionResult& r);

}  // namespace trocar::session
