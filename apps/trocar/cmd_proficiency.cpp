// trocar proficiency SCENARIO: benchmarks from an expert cohort (docs/metrics.md §10).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "args.h"
#include "assess_cohorts.h"
#include "command.h"

#include "trocar/lua/scenario.h"

namespace trocar::app {
namespace {

constexpr const char* kUsage =
    "usage: trocar proficiency SCENARIO.lua [--experts N] [--seed S] [--threads T] [--out FILE] [--data DIR]\n"
    "\n"
    "Runs N scripted experts (--device scripted:expert, seeds S .. S+N-1, first attempts) through the\n"
    "scenario and writes each metric's benchmark (median and spread of the completed sessions) as the\n"
    "Lua module the scenario requires, with provenance (cohort, seeds, time, scenario version).\n"
    "\n"
    "  --experts N   cohort size (default 20)\n"
    "  --seed S      first trainee seed (default 1)\n"
    "  --threads T   sessions in parallel (default 2)\n"
    "  --out FILE    default DATA/scenarios/lib/benchmarks/NAME.lua (where require(\"benchmarks.NAME\") reads)";

int run_proficiency(const std::vector<std::string>& argv) {
  Args args("proficiency", {}, {"--experts", "--seed", "--threads", "--out", "--data"});
  if (!args.parse(argv)) return usage_error("proficiency", args.error());
  if (args.help()) {
    std::printf("%s\n", kUsage);
    return kExitOk;
  }
  if (args.positional().size() != 1) return usage_error("proficiency", "expected exactly one scenario file");
  long experts = 20, seed = 1, threads = 2;
  if (!args.get_int("--experts", 20, &experts) || !args.get_int("--seed", 1, &seed) ||
      !args.get_int("--threads", 2, &threads))
    return usage_error("proficiency", args.error());
  if (experts < 3 || experts > 1000) return usage_error("proficiency", "--experts must be 3..1000");
  if (seed < 0) return usage_error("proficiency", "--seed must be >= 0");
  session::CohortOptions co;
  co.scenario_path = args.positional()[0];
  co.data_root = args.get_or("--data", "");
  co.threads = static_cast<int>(threads);
  co.print = [](const std::string& l) {
    std::printf("%s\n", l.c_str());
    std::fflush(stdout);
  };
  std::string name, version, error;
  (void)scored_metric_specs(co.scenario_path, co.data_root, &name, &version, &error);
  if (!error.empty()) {
    std::fprintf(stderr, "trocar proficiency: %s\n", error.c_str());
    return kExitFailure;
  }
  std::printf("expert cohort for '%s': %ld trainees from seed %ld\n", name.c_str(), experts, seed);
  auto cohort = session::run_cohort(co, session::Skill::Expert, static_cast<int>(experts),
                                    static_cast<std::uint64_t>(seed), 1);
  if (!cohort.ok()) {
    std::fprintf(stderr, "trocar proficiency: %s\n", cohort.error().message().c_str());
    return kExitFailure;
  }
  session::BenchmarkSet b = session::derive_benchmarks(*cohort);
  b.scenario = name;
  b.scenario_version = version;
  if (b.completed < 3) {
    std::fprintf(stderr, "trocar proficiency: only %d of %ld experts completed the procedure; no benchmarks written\n",
                 b.completed, experts);
    return kExitFailure;
  }
  std::string out = args.get_or("--out", "");
  if (out.empty()) {
    const std::string root = co.data_root.empty() ? lua::find_data_root(co.scenario_path) : co.data_root;
    if (root.empty()) {
      std::fprintf(stderr, "trocar proficiency: no data folder found (pass --data or --out)\n");
      return kExitFailure;
    }
    out = root + "/scenarios/lib/benchmarks/" + name + ".lua";
  }
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(out).parent_path(), ec);
  std::ofstream f(out, std::ios::binary | std::ios::trunc);
  f << session::benchmarks_lua(b);
  f.close();
  if (!f) {
    std::fprintf(stderr, "trocar proficiency: cannot write %s\n", out.c_str());
    return kExitFailure;
  }
  std::printf("%d of %ld experts completed; %zu benchmarks written to %s\n", b.completed, experts, b.metrics.size(),
              out.c_str());
  return kExitOk;
}

CommandRegistration reg{"proficiency", "benchmarks from a scripted expert cohort, written where the scenario reads them",
                        kUsage, &run_proficiency};

}  // namespace
}  // namespace trocar::app
