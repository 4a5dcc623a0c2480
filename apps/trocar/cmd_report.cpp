// trocar report: educators' reports from the session database (metrics/include/trocar/metrics/report.h).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "report_stills.h"
#include "trocar/text_escape.h"

#include "trocar/metrics/report.h"
#include "trocar/metrics/store.h"

namespace trocar::app {

/// `trocar report --validity SCENARIO ...`: set by cmd_report_validity.cpp when this build has the
/// session layer (the cohorts are run through it); null otherwise.
ReportValidityFn& report_validity() {
  static ReportValidityFn fn = nullptr;
  return fn;
}

/// Set by report_stills.cpp in builds with the viewer; null otherwise.
ReportStillsFn& report_stills() {
  static ReportStillsFn fn = nullptr;
  return fn;
}

namespace {

constexpr const char* kUsage =
    "usage: trocar report [--db FILE|URL] [--trainee NAME] [--session ID] [--format text|json|csv|html] [--out FILE]\n"
    "                     [--scene SCENARIO.lua] [--data DIR] [--no-scene]\n"
    "       trocar report --validity SCENARIO.lua [--per-group N] [--seed S] [--attempts K] [--threads T]\n"
    "                     [--format text|json|csv] [--out FILE] [--data DIR]\n"
    "\n"
    "  --validity     run cohorts of scripted experts, intermediates and novices and report, per scored\n"
    "                 metric and for the total, group means and spreads, effect size, AUC, overlap and\n"
    "                 test-retest reliability (default 20 per group, 2 attempts; exit 1 when expert and\n"
    "                 novice totals overlap or intermediates do not fall between)\n"
    "  --session ID   one session: outcome, score, step times, tool path (over the scene in html),\n"
    "                 metrics against benchmarks with z-scores, events\n"
    "  --trainee NAME one trainee: learning curves (total and per metric, with the expert band and the\n"
    "                 proficiency level), z-scores per attempt, attempts to proficiency\n"
    "                 (neither: the cohort, trainees side by side per scenario)\n"
    "  --format F     text (default), json (keys: docs/metrics.md), csv, html (self-contained, SVG plots)\n"
    "  --out FILE     write the report to FILE instead of standard output\n"
    "  --scene FILE   html session page: the scenario to render under the path (default: the file named\n"
    "                 after the session's scenario under DATA/scenarios); needs an X display (xvfb-run -a)\n"
    "  --data DIR     folder holding assets/ and scenarios/ (default: found upwards, or $TROCAR_DATA_DIR)\n"
    "  --no-scene     html session page without the rendered scene (the path on plain axes only)\n"
    "  --db FILE|URL  session database: a SQLite file, or a PostgreSQL server as a libpq connection\n"
    "                 string (postgresql://user@host/dbname, or host=... dbname=...; password from\n"
    "                 ~/.pgpass or PGPASSWORD, never printed; docs/institution.md)\n"
    "                 (default: $TROCAR_DB, else $XDG_DATA_HOME/trocar/sessions.db,\n"
    "                 else ~/.local/share/trocar/sessions.db)";

int run_report(const std::vector<std::string>& argv) {
  for (const std::string& a : argv)
    if (a == "--validity") {
      if (!report_validity()) {
        std::fprintf(stderr, "trocar report: --validity needs the session layer, and this build has none\n");
        return kExitFailure;
      }
      return report_validity()(argv);
    }
  Args args("report", {"--no-scene"}, {"--db", "--trainee", "--session", "--format", "--out", "--scene", "--data"});
  if (!args.parse(argv)) return usage_error("report", args.error());
  if (args.help()) {
    std::printf("%s\n", kUsage);
    return kExitOk;
  }
  if (!args.positional().empty()) return usage_error("report", "unexpected argument '" + args.positional()[0] + "'");
  using namespace trocar::metrics;
  ReportRequest req;
  const auto format = parse_report_format(args.get_or("--format", "text"));
  if (!format) return usage_error("report", "--format must be text, json, csv or html");
  req.format = *format;
  long id = 0;
  if (!args.get_int("--session", 0, &id)) return usage_error("report", args.error());
  if (args.get("--session")) {
    if (id <= 0) return usage_error("report", "--session expects a positive session id");
    req.session = id;
  }
  if (auto t = args.get("--trainee")) req.trainee = *t;
  if (req.session && req.format == ReportFormat::Html) {
    if (args.has("--no-scene"))
      req.no_stills_reason = "--no-scene";
    else if (!report_stills())
      req.no_stills_reason = "this build has no viewer";
    else
      req.stills = report_stills()(args.get_or("--scene", ""), args.get_or("--data", ""));
  }

  const std::string path = args.get_or("--db", Store::default_path());
  const bool server = is_server_target(path);
  std::error_code ec;
  // the report never overwrites its input: not the database, nor its journal / WAL files
  if (auto out = args.get("--out"); out && !server) {
    namespace fs = std::filesystem;
    if (out->empty()) return usage_error("report", "--out needs a file name");
    const auto same = [&](const std::string& a, const std::string& b) {
      std::error_code e;
      if (fs::exists(a, e) && fs::exists(b, e)) return fs::equivalent(a, b, e);
      return fs::weakly_canonical(a, e) == fs::weakly_canonical(b, e);
    };
    for (const char* suffix : {"", "-journal", "-wal", "-shm"})
      if (same(*out, path + suffix)) {
        std::fprintf(stderr, "trocar report: --out %s is the session database%s (%s); refusing to overwrite it\n",
                     out->c_str(), *suffix ? " journal" : "", (path + suffix).c_str());
        return kExitUsage;
      }
  }
  if (auto out = args.get("--out"); out && out->empty()) return usage_error("report", "--out needs a file name");
  if (!server && !std::filesystem::exists(path, ec)) {
    std::fprintf(stderr, "trocar report: %s: no session database here (run a session first, or pass --db)\n", path.c_str());
    return kExitFailure;
  }
  // read-write when possible: opening also marks sessions of crashed writers as aborted
  auto store = Store::open(path, Store::Mode::ReadWrite);
  if (!store) {
    auto ro = Store::open(path, Store::Mode::ReadOnly);
    if (!ro) {
      std::fprintf(stderr, "trocar report: %s\n", store.error().message().c_str());
      return kExitFailure;
    }
    store = std::move(ro);
  }
  auto text = make_report(*store, req);
  if (!text) {
    std::fprintf(stderr, "trocar report: %s\n", text.error().message().c_str());
    return kExitFailure;
  }
  if (auto out = args.get("--out")) {
    std::ofstream f(*out, std::ios::binary | std::ios::trunc);
    f << escape_control(*text, /*keep_newlines=*/true);
    f.close();
    if (!f) {
      std::fprintf(stderr, "trocar report: cannot write %s\n", out->c_str());
      return kExitFailure;
    }
    std::fprintf(stderr, "trocar report: wrote %s (%zu bytes)\n", out->c_str(), text->size());
  } else {
    // stored text (abort reasons, event payloads) may hold terminal escapes: never printed raw
    const std::string safe = escape_control(*text, /*keep_newlines=*/true);
    std::fwrite(safe.data(), 1, safe.size(), stdout);
  }
  return kExitOk;
}

CommandRegistration reg{"report", "session, trainee and cohort reports (text, json, csv, html)", kUsage, &run_report};

}  // namespace
}  // namespace trocar::app
