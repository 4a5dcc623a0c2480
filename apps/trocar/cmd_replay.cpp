// trocar replay SESSION: reads a stored session back in time order and recomputes its metrics from
// the stored samples, comparing them with the stored values. (Driving the haptics `replay` device
// through the physics from these samples is wired here once that device exists.)
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "replay_physics.h"

#include "trocar/metrics/metrics.h"
#include "trocar/metrics/replay.h"
#include "trocar/metrics/store.h"

namespace trocar::app {
namespace {

constexpr const char* kUsage =
    "usage: trocar replay SESSION [--db FILE|URL] [--tolerance REL] [--scenario FILE.lua [--data DIR]]\n"
    "\n"
    "  Reads the session's tool samples back in time order, recomputes every built-in metric with\n"
    "  the metric settings stored with the session, and compares with the stored values.\n"
    "  --tolerance REL  relative tolerance (default 1e-6; absolute 1e-9 near zero)\n"
    "  --db FILE|URL    session database, a file or a PostgreSQL connection string\n"
    "                   (default: see 'trocar report --help')\n"
    "  --scenario FILE  re-run the session through this scenario's physics with the replay device\n"
    "                   (the stored samples drive the instrument) and compare the metrics of that run\n"
    "                   (default tolerance then 1e-3: samples are stored as float32)\n"
    "  --data DIR       folder holding assets/ and scenarios/ (with --scenario)\n"
    "  exit 0: all metrics reproduced; 1: a mismatch, or the session cannot be read";

int run_replay(const std::vector<std::string>& argv) {
  Args args("replay", {}, {"--db", "--tolerance", "--scenario", "--data"});
  if (!args.parse(argv)) return usage_error("replay", args.error());
  if (args.help()) {
    std::printf("%s\n", kUsage);
    return kExitOk;
  }
  if (args.positional().size() != 1) return usage_error("replay", "expects one SESSION id");
  char* end = nullptr;
  errno = 0;
  const long id = std::strtol(args.positional()[0].c_str(), &end, 10);
  if (*end != '\0' || id <= 0 || errno == ERANGE)  // no silent clamp of an out-of-range id
    return usage_error("replay", "SESSION must be a positive session id");
  double tol = 1e-6;
  if (!args.get_double("--tolerance", 1e-6, &tol) || !(tol >= 0)) return usage_error("replay", "--tolerance expects a number >= 0");
  if (const std::string scenario = args.get_or("--scenario", ""); !scenario.empty())  // through the physics
    return replay_through_physics(scenario, args.get_or("--data", ""), args.get_or("--db", ""), id,
                                  args.get_or("--tolerance", "").empty() ? 1e-3 : tol);
  using namespace trocar::metrics;
  auto store = Store::open(args.get_or("--db", Store::default_path()), Store::Mode::ReadOnly);
  if (!store) {
    std::fprintf(stderr, "trocar replay: %s\n", store.error().message().c_str());
    return kExitFailure;
  }
  auto info = store->session(id);
  if (!info) {
    std::fprintf(stderr, "trocar replay: %s\n", info.error().message().c_str());
    return kExitFailure;
  }
  auto track = ReplayTrack::load(*store, id);
  auto data = store->session_data(id);
  auto stored = store->metrics(id);
  auto sjson = json::parse(info->metric_settings_json, "session metric settings");
  if (!track || !data || !stored || !sjson) {
    std::fprintf(stderr, "trocar replay: cannot read session %ld\n", id);
    return kExitFailure;
  }
  auto settings = settings_from_json(*sjson);
  if (!settings) {
    std::fprintf(stderr, "trocar replay: %s\n", settings.error().message().c_str());
    return kExitFailure;
  }
  std::printf("session %ld: %s / %s, %.3f s, %d instruments", id, info->trainee.c_str(), info->scenario.c_str(),
              info->duration_s, track->instrument_count());
  for (int k = 0; k < track->instrument_count(); ++k) std::printf("%s%zu", k ? ", " : " (samples: ", track->samples(k).size());
  std::printf("%s\n", track->instrument_count() ? ")" : "");
  const auto recomputed = compute_metrics(*data, *settings);
  int compared = 0, mismatched = 0, missing = 0;
  for (const auto& r : recomputed) {
    const MetricValue* s = find_metric(*stored, r.name, r.instrument);
    if (!s) {
      ++missing;
      continue;
    }
    ++compared;
    const bool both_nan = std::isnan(r.value) && std::isnan(s->value);
    const bool equal = both_nan || std::fabs(r.value - s->value) <= std::max(1e-9, tol * std::fabs(s->value));
    if (!equal) {
      ++mismatched;
      std::printf("  MISMATCH %-32s [%2d] stored %.9g, recomputed %.9g %s\n", r.name.c_str(), r.instrument, s->value, r.value,
                  r.unit.c_str());
    }
  }
  std::printf("%d metrics compared, %d mismatched, %d not stored (session not evaluated?)\n", compared, mismatched, missing);
  return mismatched == 0 && compared > 0 ? kExitOk : kExitFailure;
}

CommandRegistration reg{"replay", "re-read a stored session and recompute its metrics", kUsage, &run_replay};

}  // namespace
}  // namespace trocar::app
