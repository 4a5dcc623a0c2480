// The real-time haptic thread around HapticCore (trocar/haptics/haptic_loop.h).
#include "trocar/haptics/haptic_loop.h"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "trocar/diagnostics.h"

namespace trocar::haptics {
namespace {

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

timespec to_timespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(ns % 1000000000LL);
  return ts;
}

void emit(const LoopOptions& o, const char* message) {
  if (o.log) {
    o.log(o.log_user, message);
  } else {
    log_message(LogLevel::kInfo, message);  // default: the line on stderr
  }
}

}  // namespace

HapticLoop::~HapticLoop() { stop(); }

double HapticLoop::now() const { return static_cast<double>(monotonic_ns() - start_ns_) * 1e-9; }

Result<void> HapticLoop::start(Device& device, const HapticSettings& settings,
                               const LoopOptions& options) {
  if (thread_.joinable()) {
    if (running()) return make_error("haptic loop", "already running");
    thread_.join();  // a previous session ended by itself
  }
  if (auto ok = validate_settings(settings); !ok) return ok;
  device_ = &device;
  settings_ = settings;
  options_ = options;
  report_ = LoopReport{};
  model_.write(LocalForceModel{});  // sequence 0: nothing published for this session yet
  stop_requested_.store(false, std::memory_order_relaxed);
  start_ns_ = monotonic_ns();
  running_.store(true, std::memory_order_release);
  thread_ = std::thread([this] { run(); });
  return {};
}

void HapticLoop::stop() {
  stop_requested_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

void HapticLoop::run() {
  char msg[256];
  if (options_.realtime) {
    sched_param sp{};
    sp.sched_priority = options_.priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    report_.realtime = rc == 0;
    if (rc != 0) {
      std::snprintf(msg, sizeof(msg),
                    "haptic loop: SCHED_FIFO priority %d not permitted (%s); running at normal "
                    "priority, expect more jitter",
                    options_.priority, std::strerror(rc));
      emit(options_, msg);
    }
  }

  HapticCore core(settings_);
  LocalForceModel model;
  DeviceInput reading;
  const std::int64_t period_ns = static_cast<std::int64_t>(settings_.period * 1e9 + 0.5);
  std::int64_t deadline = start_ns_;
  std::int64_t prev_wake = 0;
  bool device_failed = false;
  std::uint64_t index = 0;

  while (!stop_requested_.load(std::memory_order_acquire)) {
    const timespec ts = to_timespec(deadline);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    const std::int64_t wake = monotonic_ns();
    const double now = static_cast<double>(wake - start_ns_) * 1e-9;

    const DeviceStatus rs = device_->read(now, &reading);
    model_.try_read(&model);  // on an overlapping write keep the previous model: never wait
    TickResult r = core.tick(now, rs, reading, model);
    // the core counts a non-finite reading as no fresh reading; if it ends the session on one, the
    // device is answering with garbage, not silent (a different fault for the user to fix)
    const bool ended_on_bad_input = r.end_session && (r.flags & kTickBadInput) != 0u;
    if (device_->write(r.output) == DeviceStatus::kFailed) {
      r.flags |= kTickDeviceLost;
      r.end_session = true;
    }
    input_.write(r.input);

    const std::int64_t done = monotonic_ns();
    TickRecord rec;
    rec.index = index++;
    rec.now = now;
    rec.period = prev_wake ? static_cast<double>(wake - prev_wake) * 1e-9 : 0.0;
    rec.lateness = static_cast<double>(wake - deadline) * 1e-9;
    rec.missed = done > deadline + period_ns;
    rec.result = &r;
    rec.model = &model;
    prev_wake = wake;
    ++report_.ticks;
    if (rec.missed) ++report_.missed;
    if (rec.period > report_.max_period) report_.max_period = rec.period;
    if (options_.observer) options_.observer(options_.observer_user, rec);

    if (r.end_session) {
      device_failed = true;
      report_.end_reason = ended_on_bad_input ? LoopEnd::kDeviceInvalid : LoopEnd::kDeviceLost;
      report_.ended_at = now;
      break;
    }
    deadline += period_ns;
    // Far behind (e.g. the process was descheduled): skip the lost deadlines instead of bursting.
    if (done > deadline + period_ns) deadline = done - (done - deadline) % period_ns + period_ns;
  }

  if (!device_failed) {
    device_->write(DeviceOutput{});  // let go of the user's hand
    report_.end_reason = LoopEnd::kStopped;
    report_.ended_at = now();
  }
  report_.counters = core.counters();
  std::snprintf(msg, sizeof(msg), "haptic loop: %s after %llu ticks (%llu missed deadlines)%s",
                device_failed ? loop_end_text(report_.end_reason) : "stopped",
                static_cast<unsigned long long>(report_.ticks),
                static_cast<unsigned long long>(report_.missed),
                report_.realtime ? "" : " at normal priority");
  report_.message = msg;  // the one allocation, after the loop
  if (device_failed) emit(options_, msg);
  running_.store(false, std::memory_order_release);
}

const char* loop_end_text(LoopEnd end) {
  switch (end) {
    case LoopEnd::kRunning: return "running";
    case LoopEnd::kStopped: return "stopped";
    case LoopEnd::kDeviceLost: return "device stopped answering; session ended";
    case LoopEnd::kDeviceInvalid:
      return "device sent only non-finite readings (inf or NaN pose or jaw angle); session ended";
  }
  return "unknown";
}

}  // namespace trocar::haptics
