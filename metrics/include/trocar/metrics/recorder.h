// Recorder: records one session without ever making a real-time thread wait for the database
// (a SQLite file or a PostgreSQL server: store.h).
//
// The haptic thread (push_sample) and the physics/scenario threads (push_event) copy fixed-size
// records into lock-free ring queues (ring_queue.h); nothing on that path allocates, locks or does
// I/O. A writer thread drains the queues every `flush_interval_s` (default 50 ms) and commits them
// as one transaction (samples as one packed block per instrument), plus a heartbeat.
// A process killed with SIGKILL therefore loses at most one flush interval plus one commit of
// samples (the test asserts < 250 ms), and the next Store::open marks the session aborted.
//
// Thread rules: push_sample for a given instrument from one thread at a time (the decimation state
// is per instrument); push_event from any thread; everything else from the owning (non-real-time)
// thread.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "trocar/metrics/records.h"
#include "trocar/metrics/ring_queue.h"
#include "trocar/metrics/store.h"
#include "trocar/result.h"

namespace trocar::metrics {

struct RecorderSettings {
  std::size_t sample_capacity = 1u << 15;  // records; 16 s of two instruments at 1 kHz
  std::size_t event_capacity = 1u << 12;
  double flush_interval_s = 0.05;          // s between commits (<= 0.1 keeps the 250 ms promise)
  std::int64_t max_page_count = 0;         // > 0 caps the database size in pages (tests disk full)
};

/// Counters, readable from any thread.
struct RecorderStats {
  std::uint64_t samples_pushed = 0;     // accepted into the queue
  std::uint64_t samples_decimated = 0;  // skipped to keep the session's sample rate
  std::uint64_t samples_dropped = 0;    // queue full: the writer fell behind
  std::uint64_t samples_written = 0;    // committed to the database
  std::uint64_t samples_lost = 0;       // drained but the commit failed (e.g. disk full)
  std::uint64_t events_pushed = 0, events_dropped = 0, events_written = 0;
  std::uint64_t commits = 0, failed_commits = 0;
};

class Recorder {
 public:
  /// Opens (or creates) the database (a path or a PostgreSQL connection string), starts the
  /// session and the writer thread.
  static Result<std::unique_ptr<Recorder>> start(const std::string& db_path, const SessionDef& def,
                                                 const RecorderSettings& settings = {});
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;
  /// Without finish(), the session is ended as "aborted" ("recorder destroyed before finish").
  ~Recorder();

  std::int64_t session_id() const { return session_; }

  // ---- real-time safe: lock-free, no allocation, never blocks ----
  /// Queues a sample (ToolSample::instrument picks the tool). Returns false if it was skipped by
  /// the rate limit or dropped because the queue is full (see stats()).
  bool push_sample(const ToolSample& s);
  /// Queues an event. Returns false when the event queue is full.
  bool push_event(const EventRecord& e);

  // ---- owner thread ----
  /// A step's result (stored at finish).
  void add_step_result(const StepResult& step);
  /// A metric the scenario computes itself (e.g. "mesh_overlap_margin", 0.03, "m").
  void add_scenario_metric(const std::string& name, double value, const std::string& unit, int instrument = -1);
  /// Flushes the queues, stops the writer, stores step results and scenario metrics and ends the
  /// session with `outcome` ("completed", "failed" or "aborted"). `duration_s` < 0 means "time of
  /// the last sample or event".
  Result<void> finish(const std::string& outcome, double duration_s = -1.0, const std::string& abort_reason = "");

  RecorderStats stats() const;
  /// The first write error of the writer thread (e.g. disk full), if any.
  std::optional<Error> error() const;

 private:
  Recorder(Store store, std::int64_t session, double rate_hz, const RecorderSettings& settings);
  void writer_loop();
  void flush_once();

  Store store_;
  std::int64_t session_ = 0;
  double rate_hz_ = 1000.0;
  RecorderSettings settings_;
  RingQueue<ToolSample> samples_;
  RingQueue<EventRecord> events_;
  std::int64_t last_bin_[kMaxInstruments];  // rate limit: index of the last kept 1/rate bin

  std::atomic<std::uint64_t> pushed_{0}, decimated_{0}, dropped_{0}, written_{0}, lost_{0};
  std::atomic<std::uint64_t> ev_pushed_{0}, ev_dropped_{0}, ev_written_{0}, commits_{0}, failed_commits_{0};
  double last_t_ = 0.0;  // writer thread only: latest session time seen

  std::vector<std::vector<ToolSample>> batch_;  // writer thread: per-instrument batch
  std::vector<StoredEvent> event_batch_;

  std::vector<StepResult> steps_;
  std::vector<MetricValue> scenario_metrics_;

  mutable std::mutex mutex_;  // guards error_, stop_ (never taken by push_*)
  std::condition_variable wake_;
  bool stop_ = false;
  bool finished_ = false;
  std::optional<Error> error_;
  std::thread writer_;
};

}  // namespace trocar::metrics
