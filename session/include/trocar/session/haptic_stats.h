// HapticStats: how the haptic side of a session ran, for the end-of-run report and the session's
// perf_counters (names in docs/performance.md, "Drill (flap retraction)").
//
// Two modes (SessionOptions::realtime):
//  - threaded: the real HapticLoop thread ran at 1 kHz against the device while physics stepped on
//    the session thread; periods are wall-clock wake-up to wake-up on CLOCK_MONOTONIC.
//  - synchronous: no thread; one HapticCore tick per physics step on the session thread with a
//    simulated clock, so every period is exactly the physics dt and nothing can be missed. The
//    numbers then describe the simulated schedule, not the machine.
#pragma once

#include <cstdint>
#include <string>

namespace trocar::session {

struct HapticStats {
  bool threaded = false;            // true: the HapticLoop thread ran (--realtime)
  bool realtime_priority = false;   // SCHED_FIFO was granted (threaded only)
  std::uint64_t ticks = 0;          // haptic ticks (threaded) or synchronous ticks (one per step)
  std::uint64_t missed = 0;         // ticks that finished after the next deadline
  double period_p50 = 0.0;          // s
  double period_p99 = 0.0;          // s
  double period_p999 = 0.0;         // s
  double period_max = 0.0;          // s
  double missed_fraction = 0.0;     // missed / ticks
  double max_force_sent = 0.0;      // N, largest |force| written to the device (handle force, lever included)
  double device_max_force = 0.0;    // N, the device's limit
  std::uint64_t clamped = 0;        // ticks whose force was clamped to the limit
  std::uint64_t models_seen = 0;    // distinct physics models the ticks used
  double loop_time = 0.0;           // s the loop ran (threaded: loop clock; synchronous: simulated)
  std::string message;              // the loop's end message (threaded)
};

}  // namespace trocar::session
