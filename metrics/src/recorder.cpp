// Recorder: lock-free queues in front of a batching database writer thread (see recorder.h).
#include "trocar/metrics/recorder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

namespace trocar::metrics {

EventRecord make_event(double t, const char* type, const char* payload_json) {
  EventRecord e;
  e.t = t;
  const std::size_t nt = std::strlen(type ? type : "");
  const std::size_t np = std::strlen(payload_json ? payload_json : "");
  std::memcpy(e.type, type, std::min(nt, sizeof e.type - 1));
  std::memcpy(e.payload, payload_json, std::min(np, sizeof e.payload - 1));
  e.truncated = (nt >= sizeof e.type || np >= sizeof e.payload) ? 1 : 0;
  return e;
}

Result<std::unique_ptr<Recorder>> Recorder::start(const std::string& db_path, const SessionDef& def,
                                                  const RecorderSettings& settings) {
  if (!(def.sample_rate_hz > 0)) return make_error(db_path, "sample rate must be > 0 Hz");
  auto store = Store::open(db_path, Store::Mode::ReadWrite);
  if (!store) return store.error();
  if (settings.max_page_count > 0)
    if (auto r = store->set_max_page_count(settings.max_page_count); !r) return r.error();
  auto id = store->begin_session(def);
  if (!id) return id.error();
  std::unique_ptr<Recorder> r(new Recorder(std::move(*store), *id, def.sample_rate_hz, settings));
  r->batch_.resize(kMaxInstruments);
  for (auto& b : r->batch_) b.reserve(256);
  r->writer_ = std::thread([p = r.get()] { p->writer_loop(); });
  return r;
}

Recorder::Recorder(Store store, std::int64_t session, double rate_hz, const RecorderSettings& settings)
    : store_(std::move(store)),
      session_(session),
      rate_hz_(rate_hz),
      settings_(settings),
      samples_(settings.sample_capacity),
      events_(settings.event_capacity) {
  for (auto& b : last_bin_) b = INT64_MIN;
}

Recorder::~Recorder() {
  if (!finished_) (void)finish("aborted", -1.0, "recorder destroyed before finish()");
}

bool Recorder::push_sample(const ToolSample& s) {
  if (s.instrument >= kMaxInstruments) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  // keep at most one sample per 1/rate bin of session time
  // (the small offset keeps samples that sit exactly on a bin edge, e.g. t = 0.003 at 1 kHz)
  const auto bin = static_cast<std::int64_t>(std::floor(s.t * rate_hz_ + 1e-6));
  if (bin <= last_bin_[s.instrument]) {
    decimated_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  if (!samples_.try_push(s)) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  last_bin_[s.instrument] = bin;
  pushed_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

bool Recorder::push_event(const EventRecord& e) {
  if (!events_.try_push(e)) {
    ev_dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  ev_pushed_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

void Recorder::add_step_result(const StepResult& step) { steps_.push_back(step); }

void Recorder::add_scenario_metric(const std::string& name, double value, const std::string& unit, int instrument) {
  MetricValue m;
  m.name = name;
  m.value = value;
  m.unit = unit;
  m.instrument = instrument;
  m.source = "scenario";
  scenario_metrics_.push_back(std::move(m));
}

void Recorder::flush_once() {
  // drain everything queued so far
  ToolSample s;
  std::size_t n = 0;
  while (samples_.try_pop(s)) {
    batch_[s.instrument].push_back(s);
    last_t_ = std::max(last_t_, s.t);
    ++n;
  }
  EventRecord e;
  while (events_.try_pop(e)) {
    StoredEvent se;
    se.t = e.t;
    se.type = e.type;
    se.payload_json = e.payload[0] ? e.payload : "{}";
    last_t_ = std::max(last_t_, e.t);
    event_batch_.push_back(std::move(se));
  }

  // one transaction per flush: a block per instrument, the events, the heartbeat
  auto write = [&]() -> Result<void> {
    if (auto r = store_.begin_transaction(); !r) return r;
    for (auto& b : batch_) {
      // the queue is FIFO per producer; sort in case one instrument came from several threads
      std::stable_sort(b.begin(), b.end(), [](const ToolSample& a, const ToolSample& c) { return a.t < c.t; });
      if (auto r = store_.append_sample_block(session_, b.data(), b.size()); !r) return r;
    }
    for (const auto& ev : event_batch_)
      if (auto r = store_.append_event(session_, ev); !r) return r;
    if (auto r = store_.heartbeat(session_, last_t_); !r) return r;
    return store_.commit();
  };
  auto r = write();
  if (r) {
    commits_.fetch_add(1, std::memory_order_relaxed);
    written_.fetch_add(n, std::memory_order_relaxed);
    ev_written_.fetch_add(event_batch_.size(), std::memory_order_relaxed);
  } else {
    (void)store_.rollback();
    failed_commits_.fetch_add(1, std::memory_order_relaxed);
    lost_.fetch_add(n, std::memory_order_relaxed);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = r.error();
  }
  for (auto& b : batch_) b.clear();
  event_batch_.clear();
}

void Recorder::writer_loop() {
  const auto interval = std::chrono::duration<double>(settings_.flush_interval_s);
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait_for(lock, interval, [&] { return stop_; });
    const bool stopping = stop_;
    lock.unlock();
    flush_once();
    lock.lock();
    if (stopping) break;
  }
}

Result<void> Recorder::finish(const std::string& outcome, double duration_s, const std::string& abort_reason) {
  if (finished_) return make_error(store_.path(), "session " + std::to_string(session_) + " already finished");
  finished_ = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (writer_.joinable()) writer_.join();
  const double duration = duration_s >= 0 ? duration_s : last_t_;
  if (auto r = store_.begin_transaction(); !r) return r;
  auto body = [&]() -> Result<void> {
    if (auto r = store_.put_step_results(session_, steps_); !r) return r;
    if (auto r = store_.put_metrics(session_, scenario_metrics_); !r) return r;
    if (auto r = store_.end_session(session_, outcome, duration, abort_reason); !r) return r;
    return store_.commit();
  };
  if (auto r = body(); !r) {
    (void)store_.rollback();
    return r;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_) return *error_;  // the session is closed, but some samples were not stored
  return {};
}

RecorderStats Recorder::stats() const {
  RecorderStats s;
  s.samples_pushed = pushed_.load();
  s.samples_decimated = decimated_.load();
  s.samples_dropped = dropped_.load();
  s.samples_written = written_.load();
  s.samples_lost = lost_.load();
  s.events_pushed = ev_pushed_.load();
  s.events_dropped = ev_dropped_.load();
  s.events_written = ev_written_.load();
  s.commits = commits_.load();
  s.failed_commits = failed_commits_.load();
  return s;
}

std::optional<Error> Recorder::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

}  // namespace trocar::metrics
