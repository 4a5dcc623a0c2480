// HapticLoop: the 1 kHz device thread around HapticCore.
//
// The thread sleeps to absolute deadlines (clock_nanosleep on CLOCK_MONOTONIC with TIMER_ABSTIME),
// asks for SCHED_FIFO when the system permits (and logs once when it does not), and per tick:
// reads the device, takes the latest physics model from a Seqlock without waiting, runs
// HapticCore::tick, writes the force, and publishes the device reading for physics through a
// second Seqlock. It never locks, never waits for physics and never allocates after start().
//
// Physics side (any one thread): read latest_input() at the start of a step, simulate, then
// publish() a LocalForceModel stamped with now(). If the device stops answering, the thread ends
// by itself: running() turns false and report().end_reason says why; call stop() to join.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "trocar/haptics/device.h"
#include "trocar/haptics/haptic_core.h"
#include "trocar/haptics/local_model.h"
#include "trocar/haptics/seqlock.h"
#include "trocar/result.h"

namespace trocar::haptics {

/// What one tick did, handed to the optional observer on the haptic thread.
struct TickRecord {
  std::uint64_t index = 0;       // tick number from 0
  double now = 0.0;              // s, loop clock at wake-up
  double period = 0.0;           // s, wake-up minus the previous wake-up (0 on the first tick)
  double lateness = 0.0;         // s, wake-up minus the deadline
  bool missed = false;           // the tick finished after the next deadline
  const TickResult* result = nullptr;
  const LocalForceModel* model = nullptr;  // the model the tick used
};
/// Called on the haptic thread after every tick; must not block or allocate.
using TickObserver = void (*)(void* user, const TickRecord& record);
/// Log sink for the loop's few messages (start, priority, end); nullptr sends them to the log
/// handler (trocar/diagnostics.h, LogLevel::kInfo; by default stderr).
using LogFn = void (*)(void* user, const char* message);

struct LoopOptions {
  bool realtime = true;   // ask for SCHED_FIFO
  int priority = 80;      // SCHED_FIFO priority, 1..99
  TickObserver observer = nullptr;
  void* observer_user = nullptr;
  LogFn log = nullptr;
  void* log_user = nullptr;
};

enum class LoopEnd : std::uint8_t {
  kRunning = 0,
  kStopped = 1,      ///< stop() was called
  kDeviceLost = 2,   ///< the device failed or stayed silent past device_timeout
  /// the device kept answering, but only with non-finite (inf/NaN) readings past device_timeout:
  /// it did not stop answering, its readings are wrong (a different fault for the user to fix)
  kDeviceInvalid = 3,
};

/// A one-line description of an end reason ("device stopped answering", ...).
const char* loop_end_text(LoopEnd end);

struct LoopReport {
  LoopEnd end_reason = LoopEnd::kRunning;
  std::uint64_t ticks = 0;
  std::uint64_t missed = 0;      // ticks that finished after the next deadline
  double max_period = 0.0;       // s
  bool realtime = false;         // SCHED_FIFO was granted
  double ended_at = 0.0;         // s, loop clock
  HapticCounters counters;
  std::string message;           // human-readable summary of how the loop ended
};

class HapticLoop {
 public:
  HapticLoop() = default;
  ~HapticLoop();
  HapticLoop(const HapticLoop&) = delete;
  HapticLoop& operator=(const HapticLoop&) = delete;

  /// Starts the thread. `device` must outlive the loop and is used only by the haptic thread
  /// until stop() returns. Fails on invalid settings or if already running.
  Result<void> start(Device& device, const HapticSettings& settings, const LoopOptions& options = {});
  /// Asks the thread to finish its tick, commands zero force and joins. Idempotent.
  void stop();
  bool running() const { return running_.load(std::memory_order_acquire); }

  /// Loop clock, s since start() (CLOCK_MONOTONIC). Physics stamps published models with it.
  double now() const;
  /// Physics side: publish the model of the latest step (single publisher thread).
  void publish(const LocalForceModel& model) { model_.write(model); }
  /// Physics side: the latest device reading the loop used.
  DeviceInput latest_input() const { return input_.read(); }
  /// Valid once running() is false (after stop() or a device loss).
  const LoopReport& report() const { return report_; }

 private:
  void run();

  Device* device_ = nullptr;
  HapticSettings settings_;
  LoopOptions options_;
  std::thread thread_;
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> running_{false};
  std::int64_t start_ns_ = 0;
  Seqlock<LocalForceModel> model_;
  Seqlock<DeviceInput> input_;
  LoopReport report_;
};

}  // namespace trocar::haptics
