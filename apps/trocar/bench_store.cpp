// `trocar bench store`: what the session store sustains, per backend, with 1 and 16 concurrent
// writers (each its own connection, as stations are): sessions per second (begin, one recorder
// batch, end) and samples per second (recorder batches: one transaction of a 50-sample block per
// instrument and a heartbeat, the writer thread's unit at 1 kHz and 50 ms). A 1 kHz two-instrument
// station needs 2000 samples/s. It lives in the command because it needs the metrics layer.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "json_text.h"
#include "trocar/bench/benchmark.h"
#include "trocar/metrics/store.h"

namespace trocar::app {
namespace {

using namespace trocar::metrics;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kBlock = 50;  // samples per instrument per batch: 50 ms at 1 kHz

struct Row {
  std::string backend;
  int writers = 0;
  double sessions_per_s = 0.0, samples_per_s = 0.0;
  std::string error;
};

SessionDef bench_def(int writer) {
  SessionDef d;
  d.trainee = "bench-" + std::to_string(writer);
  d.scenario = "bench-store";
  d.device = "synthetic";
  d.instruments = {"left", "right"};
  d.station = "bench";
  return d;
}

// one batch as the recorder writes it
Result<void> write_batch(Store& s, std::int64_t id, double t0, std::vector<ToolSample>& buf) {
  if (auto r = s.begin_transaction(); !r) return r;
  for (int k = 0; k < 2; ++k) {
    for (std::size_t i = 0; i < kBlock; ++i) {
      buf[i].t = t0 + 0.001 * static_cast<double>(i);
      buf[i].instrument = static_cast<std::uint8_t>(k);
      buf[i].pos[0] = static_cast<float>(buf[i].t);
    }
    if (auto r = s.append_sample_block(id, buf.data(), kBlock); !r) return r;
  }
  if (auto r = s.heartbeat(id, t0 + 0.049); !r) return r;
  return s.commit();
}

// runs `work(store, writer, deadline)` on `writers` threads, each with its own Store; returns the
// summed count per wall second
template <typename Work>
Result<double> measure(const std::string& target, int writers, double seconds, Work work) {
  std::vector<Store> stores;
  for (int w = 0; w < writers; ++w) {
    auto s = Store::open(target);
    if (!s) return s.error();
    stores.push_back(std::move(*s));
  }
  std::atomic<long long> total{0};
  std::vector<std::string> errors(static_cast<std::size_t>(writers));
  const auto start = Clock::now();
  const auto deadline =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  std::vector<std::thread> th;
  for (int w = 0; w < writers; ++w)
    th.emplace_back([&, w] {
      auto n = work(stores[static_cast<std::size_t>(w)], w, deadline);
      if (!n)
        errors[static_cast<std::size_t>(w)] = n.error().message();
      else
        total += *n;
    });
  for (auto& t : th) t.join();
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  for (const auto& e : errors)
    if (!e.empty()) return make_error("bench store", e);
  return static_cast<double>(total.load()) / wall;
}

Row bench_backend(const std::string& backend, const std::string& target, int writers,
                  double seconds) {
  Row row{backend, writers, 0, 0, ""};
  auto sessions = measure(target, writers, seconds,
                          [](Store& s, int w, Clock::time_point end) -> Result<long long> {
                            std::vector<ToolSample> buf(kBlock);
                            long long n = 0;
                            while (Clock::now() < end) {
                              auto id = s.begin_session(bench_def(w));
                              if (!id) return id.error();
                              if (auto r = write_batch(s, *id, 0.0, buf); !r) return r.error();
                              if (auto r = s.end_session(*id, "completed", 0.05); !r)
                                return r.error();
                              ++n;
                            }
                            return n;
                          });
  if (!sessions) {
    row.error = sessions.error().message();
    return row;
  }
  row.sessions_per_s = *sessions;
  auto samples = measure(target, writers, seconds,
                         [](Store& s, int w, Clock::time_point end) -> Result<long long> {
                           std::vector<ToolSample> buf(kBlock);
                           auto id = s.begin_session(bench_def(w));
                           if (!id) return id.error();
                           long long n = 0;
                           double t = 0.0;
                           while (Clock::now() < end) {
                             if (auto r = write_batch(s, *id, t, buf); !r) return r.error();
                             t += 0.05;
                             n += 2 * static_cast<long long>(kBlock);
                           }
                           if (auto r = s.end_session(*id, "completed", t); !r) return r.error();
                           return n;
                         });
  if (!samples) {
    row.error = samples.error().message();
    return row;
  }
  row.samples_per_s = *samples;
  return row;
}

int run_store(const std::vector<std::string>& args) {
  bool json = false;
  double seconds = 2.0;
  std::string pg;
  if (const char* e = std::getenv("TROCAR_BENCH_POSTGRES"); e && *e) pg = e;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--json") {
      json = true;
    } else if (args[i] == "--postgres" && i + 1 < args.size()) {
      pg = args[++i];
    } else if (args[i] == "--seconds" && i + 1 < args.size()) {
      char* end = nullptr;
      seconds = std::strtod(args[++i].c_str(), &end);
      if (!end || *end || !(seconds > 0.05 && seconds <= 600)) {
        std::fprintf(stderr, "trocar bench store: --seconds must be in (0.05, 600]\n");
        return 2;
      }
    } else {
      std::fprintf(stderr, "trocar bench store: unknown or incomplete option '%s'\n",
                   args[i].c_str());
      return 2;
    }
  }
  if (!pg.empty() && !is_server_target(pg)) {
    std::fprintf(stderr, "trocar bench store: --postgres expects a PostgreSQL connection string\n");
    return 2;
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  std::string tmpl = (fs::temp_directory_path(ec) / "trocar-bench-store-XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) {
    std::fprintf(stderr, "trocar bench store: cannot create a temporary folder\n");
    return 1;
  }
  std::vector<Row> rows;
  for (int writers : {1, 16}) {
    rows.push_back(bench_backend("sqlite", tmpl + "/bench-" + std::to_string(writers) + ".db",
                                 writers, seconds));
    if (!pg.empty()) rows.push_back(bench_backend("postgresql", pg, writers, seconds));
  }
  fs::remove_all(tmpl, ec);
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    return a.backend != b.backend ? a.backend > b.backend : a.writers < b.writers;
  });
  int failures = 0;
  if (json) std::printf("[\n");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    failures += !r.error.empty();
    if (json) {
      std::printf(
          "  {\"backend\": \"%s\", \"writers\": %d, \"sessions_per_s\": %.1f, \"samples_per_s\": "
          "%.0f, "
          "\"stations_at_1khz_x2\": %.1f, \"error\": \"%s\"}%s\n",
          r.backend.c_str(), r.writers, r.sessions_per_s, r.samples_per_s, r.samples_per_s / 2000.0,
          json_escape(r.error).c_str(), i + 1 < rows.size() ? "," : "");
    } else if (!r.error.empty()) {
      std::printf("%-10s %2d writers: error: %s\n", r.backend.c_str(), r.writers, r.error.c_str());
    } else {
      std::printf(
          "%-10s %2d writers: %8.1f sessions/s  %10.0f samples/s  (%.1f two-instrument 1 kHz "
          "stations)\n",
          r.backend.c_str(), r.writers, r.sessions_per_s, r.samples_per_s,
          r.samples_per_s / 2000.0);
    }
  }
  if (json) std::printf("]\n");
  if (pg.empty() && !json)
    std::printf(
        "postgresql: not measured (pass --postgres CONNINFO or set TROCAR_BENCH_POSTGRES; "
        "scripts/pg-test-server starts a scratch server)\n");
  return failures ? 1 : 0;
}

bench::BenchmarkRegistration reg{
    {"store", "session store: sessions/s and samples/s per backend, 1 and 16 writers",
     "usage: trocar bench store [--postgres CONNINFO] [--seconds S] [--json]\n"
     "  SQLite in a temporary file; PostgreSQL when --postgres (or $TROCAR_BENCH_POSTGRES) names "
     "a\n"
     "  server; it writes sessions of trainees bench-N there, so use a scratch database.\n"
     "  --seconds S  per measurement (default 2; 8 measurements with PostgreSQL)",
     &run_store}};

}  // namespace
}  // namespace trocar::app
