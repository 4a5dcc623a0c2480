// SessionHaptics: see session_haptics.h.
#include "session_haptics.h"

#include "trocar/session/session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

namespace trocar::session {

namespace {

haptics::HapticSettings settings_for(const haptics::DeviceLimits& limits, double period) {
  haptics::HapticSettings s;
  s.period = period;
  s.limits = limits;
  return s;
}

}  // namespace

SessionHaptics::SessionHaptics(const haptics::DeviceLimits& limits, double physics_dt, double expected_seconds)
    : limits_(limits), dt_(physics_dt), core_(settings_for(limits, physics_dt)) {
  // one period per ms (threaded) or per step (synchronous), plus slack; capped at one hour
  const double seconds = std::clamp(expected_seconds, 1.0, 3600.0) + 5.0;
  const double per_second = std::max(1000.0, 1.0 / std::max(physics_dt, 1e-6));
  periods_.resize(static_cast<std::size_t>(seconds * per_second));
}

SessionHaptics::~SessionHaptics() { loop_.stop(); }

void SessionHaptics::log_message(void* self, const char* message) {
  auto* s = static_cast<SessionHaptics*>(self);
  if (s->log_) s->log_(message);
}

void SessionHaptics::observe(void* self, const haptics::TickRecord& r) {
  auto* s = static_cast<SessionHaptics*>(self);
  if (r.result) s->record(r.index == 0 ? -1.0 : r.period, r.missed, *r.result);
}

void SessionHaptics::record(double period, bool missed, const haptics::TickResult& r) {
  if (period >= 0.0) {
    if (period_count_ < periods_.size()) periods_[period_count_++] = static_cast<float>(period);
    max_period_ = std::max(max_period_, period);
  }
  if (missed) ++missed_;
  max_force_ = std::max(max_force_, norm(r.output.force));
  ticks_.fetch_add(1, std::memory_order_release);
}

Result<void> SessionHaptics::start(haptics::Device& device, std::function<void(const std::string&)> log) {
  log_ = std::move(log);
  haptics::LoopOptions lo;
  lo.realtime = true;
  lo.observer = &SessionHaptics::observe;
  lo.observer_user = this;
  lo.log = &SessionHaptics::log_message;
  lo.log_user = this;
  if (auto r = loop_.start(device, settings_for(limits_, 1e-3), lo); !r.ok()) return r.error();
  threaded_ = true;
  // the first tick fills latest_input(): physics must not start from the default reading
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (ticks_.load(std::memory_order_acquire) == 0 && loop_.running()) {
    if (std::chrono::steady_clock::now() > deadline)
      return make_error(device.name(), "the haptic loop did not tick within 1 s");
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  if (!loop_.running()) return make_error(device.name(), "the haptic loop ended at once: " + loop_.report().message);
  return {};
}

haptics::DeviceInput SessionHaptics::input_at(double t) const {
  haptics::DeviceInput in = loop_.latest_input();
  // at most 5 ms either way: a stale reading is held, not extrapolated far
  const double lead = std::clamp(sim_offset_ + t - in.time, -0.005, 0.005);
  in.position = in.position + in.linear_velocity * lead;
  in.time += lead;
  return in;
}

void SessionHaptics::publish(const DeviceBridge& bridge, const World& world, std::uint32_t step_flags) {
  loop_.publish(bridge.force_model(world, loop_.now(), step_flags));
}

haptics::TickResult SessionHaptics::tick_sync(double now, haptics::DeviceStatus status,
                                              const haptics::DeviceInput& in, const DeviceBridge& bridge,
                                              const World& world, std::uint32_t step_flags) {
  const haptics::TickResult r = core_.tick(now, status, in, bridge.force_model(world, now, step_flags));
  record(last_now_ < 0.0 ? -1.0 : now - last_now_, false, r);
  last_now_ = now;
  return r;
}

double percentile_sorted(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(q * static_cast<double>(v.size()));
  const std::size_t i = rank < 1.0 ? 0 : std::min(v.size() - 1, static_cast<std::size_t>(rank) - 1);
  return v[i];
}

HapticStats SessionHaptics::finish() {
  HapticStats h;
  if (finished_) return h;
  finished_ = true;
  haptics::HapticCounters counters = core_.counters();
  if (threaded_) {
    loop_.stop();
    const haptics::LoopReport& rep = loop_.report();
    counters = rep.counters;
    h.realtime_priority = rep.realtime;
    h.loop_time = rep.ended_at;
    h.message = rep.message;
  } else {
    h.loop_time = last_now_ < 0.0 ? 0.0 : last_now_;
  }
  h.threaded = threaded_;
  h.ticks = ticks_.load(std::memory_order_acquire);
  h.missed = missed_;
  h.missed_fraction = h.ticks ? static_cast<double>(missed_) / static_cast<double>(h.ticks) : 0.0;
  std::vector<double> p(periods_.begin(), periods_.begin() + static_cast<std::ptrdiff_t>(period_count_));
  h.period_p50 = percentile_sorted(p, 0.50);
  h.period_p99 = percentile_sorted(p, 0.99);
  h.period_p999 = percentile_sorted(p, 0.999);
  h.period_max = max_period_;
  h.max_force_sent = max_force_;
  h.device_max_force = limits_.max_force;
  h.clamped = counters.clamped;
  h.models_seen = counters.models_seen;
  return h;
}

Result<void> store_session_counters(metrics::Store& store, std::int64_t session, double t,
                                    const SessionResult& res) {
  const HapticStats& h = res.haptics;
  const std::pair<const char*, double> values[] = {
      {"haptic_threaded", h.threaded ? 1.0 : 0.0},
      {"haptic_realtime_priority", h.realtime_priority ? 1.0 : 0.0},
      {"haptic_ticks", static_cast<double>(h.ticks)},
      {"haptic_period_p50_s", h.period_p50},
      {"haptic_period_p99_s", h.period_p99},
      {"haptic_period_p999_s", h.period_p999},
      {"haptic_period_max_s", h.period_max},
      {"haptic_missed_fraction", h.missed_fraction},
      {"haptic_max_force_sent_n", h.max_force_sent},
      {"haptic_device_max_force_n", h.device_max_force},
      {"haptic_clamped_ticks", static_cast<double>(h.clamped)},
      {"physics_step_median_s", res.step_time_median},
      {"physics_step_p99_s", res.step_time_p99},
      {"physics_steps", static_cast<double>(res.physics_steps)},
      {"lua_step_median_s", res.lua_time_median},
      {"lua_step_p99_s", res.lua_time_p99},
  };
  if (auto r = store.begin_transaction(); !r.ok()) return r;
  for (const auto& [name, value] : values)
    if (auto r = store.put_counter(session, t, name, value); !r.ok()) {
      (void)store.rollback();
      return r;
    }
  return store.commit();
}

}  // namespace trocar::session
