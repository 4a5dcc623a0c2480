// Store: the one interface over the two backends (store_backend.h). Checks that do not depend on
// the backend live here, so SQLite and PostgreSQL refuse the same bad input the same way.
#include "trocar/metrics/store.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <random>

#include "sample_codec.h"
#include "store_backend.h"

namespace trocar::metrics {

namespace detail {

double unix_now() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

std::string new_uuid() {
  // 122 random bits from the OS (random_device reads /dev/urandom on Linux): two stations never
  // pick the same uuid, so (station, uuid) stays unique even if two stations share a name
  std::random_device rd;
  unsigned char b[16];
  for (int i = 0; i < 16; i += 4) {
    const unsigned v = rd();
    for (int k = 0; k < 4; ++k) b[i + k] = static_cast<unsigned char>(v >> (8 * k));
  }
  b[6] = static_cast<unsigned char>((b[6] & 0x0f) | 0x40);  // version 4
  b[8] = static_cast<unsigned char>((b[8] & 0x3f) | 0x80);  // RFC 4122 variant
  static const char* hex = "0123456789abcdef";
  std::string s;
  for (int i = 0; i < 16; ++i) {
    if (i == 4 || i == 6 || i == 8 || i == 10) s += '-';
    s += hex[b[i] >> 4];
    s += hex[b[i] & 15];
  }
  return s;
}

}  // namespace detail

using detail::unix_now;

std::string Store::default_path() {
  if (const char* p = std::getenv("TROCAR_DB"); p && *p) return p;
  return local_default_path();
}

std::string Store::local_default_path() {
  if (const char* p = std::getenv("TROCAR_LOCAL_DB"); p && *p) return p;
  if (const char* x = std::getenv("XDG_DATA_HOME"); x && *x)
    return std::string(x) + "/trocar/sessions.db";
  if (const char* h = std::getenv("HOME"); h && *h)
    return std::string(h) + "/.local/share/trocar/sessions.db";
  return "trocar-sessions.db";
}

std::string default_station() {
  if (const char* s = std::getenv("TROCAR_STATION"); s && *s) return std::string(s).substr(0, 200);
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) == 0 && host[0]) return host;
  return "station";
}

Store::Store(Store&& o) noexcept = default;
Store& Store::operator=(Store&& o) noexcept = default;
Store::~Store() = default;

Result<Store> Store::open(const std::string& target, Mode mode) {
  if (target.empty()) return make_error("database", "empty path");
  Store s;
  s.mode_ = mode;
  s.path_ = redact_target(target);
  auto b = is_server_target(target) ? detail::open_postgres(target, s.path_, mode)
                                    : detail::open_sqlite(target, mode);
  if (!b) return b.error();
  s.impl_ = std::move(*b);
  return s;
}

const char* Store::backend() const {
  return impl_->name();
}
int Store::schema_version() const {
  return impl_->schema_version();
}
int Store::recovered_sessions() const {
  return impl_->recovered_sessions();
}
sqlite3* Store::handle() const {
  return impl_->sqlite_handle();
}

// ---- writing ----

Result<void> Store::begin_transaction() {
  return impl_->begin_transaction();
}
Result<void> Store::commit() {
  return impl_->commit();
}
Result<void> Store::rollback() {
  return impl_->rollback();
}
Result<void> Store::set_max_page_count(std::int64_t pages) {
  return impl_->set_max_page_count(pages);
}

Result<std::int64_t> Store::begin_session(const SessionDef& def) {
  if (mode_ == Mode::ReadOnly) return make_error(path_, "opened read-only");
  if (def.instruments.size() > static_cast<std::size_t>(kMaxInstruments))
    return make_error(path_,
                      "at most " + std::to_string(kMaxInstruments) + " instruments per session");
  return impl_->begin_session(def, def.station.empty() ? default_station() : def.station,
                              detail::new_uuid());
}

Result<void> Store::end_session(std::int64_t session, const std::string& outcome, double duration_s,
                                const std::string& abort_reason) {
  if (outcome != "completed" && outcome != "failed" && outcome != "aborted")
    return make_error(
        path_, "session outcome must be completed, failed or aborted, not '" + outcome + "'");
  return impl_->end_session(session, outcome, duration_s, abort_reason);
}

Result<void> Store::append_sample_block(std::int64_t session, const ToolSample* samples,
                                        std::size_t n) {
  if (n == 0) return {};
  static thread_local RawSampleBlock block;  // the writer thread reuses its buffer every flush
  detail::pack_samples(samples, n, block.data);
  block.instrument = samples[0].instrument;
  block.t0 = samples[0].t;
  block.t1 = samples[n - 1].t;
  block.count = static_cast<std::int64_t>(n);
  block.format = detail::kSampleFormat;
  return impl_->append_block(session, block);
}

Result<void> Store::append_event(std::int64_t session, const StoredEvent& e) {
  if (e.payload_json.empty()) {
    StoredEvent copy = e;
    copy.payload_json = "{}";
    return impl_->append_event(session, copy);
  }
  return impl_->append_event(session, e);
}

Result<void> Store::heartbeat(std::int64_t session, double last_t) {
  return impl_->heartbeat(session, last_t);
}

Result<void> Store::put_step_results(std::int64_t session, const std::vector<StepResult>& steps) {
  return impl_->put_step_results(session, steps);
}

Result<void> Store::put_metrics(std::int64_t session, const std::vector<MetricValue>& values) {
  return impl_->put_metrics(session, values);
}

Result<void> Store::put_score(std::int64_t session, const ScoreResult& r) {
  StoredScore s;
  s.score = r.score;
  s.passed = r.passed;
  s.critical_failure = r.critical_failure;
  s.critical_reason = r.critical_reason;
  s.fls_raw = r.fls_raw;
  s.fls_normalized = r.fls_normalized;
  s.details_json = to_json(r).dump();
  return impl_->put_score(session, s);
}

Result<void> Store::put_counter(std::int64_t session, double t, const std::string& name,
                                double value) {
  return impl_->put_counter(session, StoredCounter{t, name, value});
}

Result<std::optional<std::int64_t>> Store::import_session(const SessionRecord& rec) {
  using Id = std::optional<std::int64_t>;
  if (mode_ == Mode::ReadOnly) return make_error(path_, "opened read-only");
  const SessionInfo& in = rec.info;
  if (in.uuid.empty())
    return make_error(path_, "cannot import session " + std::to_string(in.id) + ": it has no uuid");
  if (in.outcome == "running")
    return make_error(path_,
                      "cannot import session " + std::to_string(in.id) + ": it is still running");
  if (in.instruments.size() > static_cast<std::size_t>(kMaxInstruments))
    return make_error(path_,
                      "at most " + std::to_string(kMaxInstruments) + " instruments per session");
  if (auto r = impl_->begin_transaction(); !r) return r.error();
  auto body = [&]() -> Result<Id> {
    auto id = impl_->insert_imported(in);
    if (!id || !*id) return id;
    const std::int64_t sid = **id;
    for (const auto& b : rec.blocks)
      if (auto r = impl_->append_block(sid, b); !r) return r.error();
    for (const auto& e : rec.events)
      if (auto r = impl_->append_event(sid, e); !r) return r.error();
    if (auto r = impl_->put_step_results(sid, rec.steps); !r) return r.error();
    if (auto r = impl_->put_metrics(sid, rec.metrics); !r) return r.error();
    if (rec.score)
      if (auto r = impl_->put_score(sid, *rec.score); !r) return r.error();
    for (const auto& c : rec.counters)
      if (auto r = impl_->put_counter(sid, c); !r) return r.error();
    if (auto r = impl_->commit(); !r) return r.error();
    return id;
  };
  auto r = body();
  if (!r || !*r) (void)impl_->rollback();  // nothing half-copied stays behind
  return r;
}

// ---- reading ----

template <typename T, typename F>
Result<T> Store::in_snapshot(F&& read) {
  if (auto r = impl_->begin_snapshot(); !r) return r.error();
  Result<T> out = read();
  impl_->end_snapshot();
  return out;
}

Result<std::vector<SessionInfo>> Store::sessions(const SessionFilter& f) {
  return impl_->sessions(f);
}
Result<SessionInfo> Store::session(std::int64_t id) {
  return impl_->session(id);
}
Result<std::optional<std::int64_t>> Store::find_session(const std::string& station,
                                                        const std::string& uuid) {
  return impl_->find_session(station, uuid);
}

Result<std::vector<ToolSample>> Store::samples(std::int64_t session) {
  auto blocks = impl_->blocks(session);
  if (!blocks) return blocks.error();
  std::vector<ToolSample> out;
  for (const auto& b : *blocks) {
    if (b.format != 1 && b.format != detail::kSampleFormat)
      return make_error(path_, "session " + std::to_string(session) +
                                   ": unknown sample block format " + std::to_string(b.format));
    if (!detail::unpack_samples(b.format, b.data.data(), b.data.size(), b.count, b.t0, b.instrument,
                                out))
      return make_error(
          path_, "session " + std::to_string(session) + ": a sample block has the wrong size");
  }
  // blocks of different instruments overlap in time: order the samples globally
  std::stable_sort(out.begin(), out.end(), [](const ToolSample& a, const ToolSample& b) {
    return a.t < b.t || (a.t == b.t && a.instrument < b.instrument);
  });
  return out;
}

Result<std::vector<StoredEvent>> Store::events(std::int64_t session) {
  return impl_->events(session);
}
Result<std::vector<StepResult>> Store::step_results(std::int64_t session) {
  return impl_->step_results(session);
}
Result<std::vector<MetricValue>> Store::metrics(std::int64_t session) {
  return impl_->metrics(session);
}
Result<std::optional<StoredScore>> Store::score(std::int64_t session) {
  return impl_->score(session);
}
Result<std::vector<StoredCounter>> Store::counters(std::int64_t session) {
  return impl_->counters(session);
}
Result<std::string> Store::integrity_check() {
  return impl_->integrity_check();
}

Result<SessionData> Store::session_data(std::int64_t session) {
  return in_snapshot<SessionData>([&]() -> Result<SessionData> {
    auto info = this->session(session);
    if (!info) return info.error();
    SessionData d;
    d.duration_s = info->duration_s;
    d.instrument_count = static_cast<int>(info->instruments.size());
    auto s = samples(session);
    if (!s) return s.error();
    d.samples = std::move(*s);
    for (const auto& x : d.samples)
      d.instrument_count = std::max(d.instrument_count, x.instrument + 1);
    auto e = events(session);
    if (!e) return e.error();
    d.events = std::move(*e);
    auto st = step_results(session);
    if (!st) return st.error();
    d.steps = std::move(*st);
    return d;
  });
}

Result<SessionRecord> Store::export_session(std::int64_t session) {
  return in_snapshot<SessionRecord>([&]() -> Result<SessionRecord> {
    SessionRecord rec;
    auto info = this->session(session);
    if (!info) return info.error();
    rec.info = std::move(*info);
    auto b = impl_->blocks(session);
    if (!b) return b.error();
    rec.blocks = std::move(*b);
    auto e = events(session);
    if (!e) return e.error();
    rec.events = std::move(*e);
    auto st = step_results(session);
    if (!st) return st.error();
    rec.steps = std::move(*st);
    auto m = metrics(session);
    if (!m) return m.error();
    rec.metrics = std::move(*m);
    auto sc = score(session);
    if (!sc) return sc.error();
    rec.score = std::move(*sc);
    auto c = counters(session);
    if (!c) return c.error();
    rec.counters = std::move(*c);
    return rec;
  });
}

}  // namespace trocar::metrics
