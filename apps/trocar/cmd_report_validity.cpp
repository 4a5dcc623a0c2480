// trocar report --validity SCENARIO: validity evidence from scripted cohorts (docs/metrics.md §12).
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "args.h"
#include "assess_cohorts.h"
#include "command.h"

namespace trocar::app {
namespace {

int run_validity(const std::vector<std::string>& argv) {
  Args args("report", {"--validity"},
            {"--per-group", "--seed", "--attempts", "--threads", "--format", "--out", "--data"});
  if (!args.parse(argv)) return usage_error("report", args.error());
  if (args.positional().size() != 1) return usage_error("report", "--validity expects one scenario file");
  long per_group = 20, seed = 1, attempts = 2, threads = 2;
  if (!args.get_int("--per-group", 20, &per_group) || !args.get_int("--seed", 1, &seed) ||
      !args.get_int("--attempts", 2, &attempts) || !args.get_int("--threads", 2, &threads))
    return usage_error("report", args.error());
  if (per_group < 2 || per_group > 1000) return usage_error("report", "--per-group must be 2..1000");
  if (attempts < 1 || attempts > 10) return usage_error("report", "--attempts must be 1..10");
  if (seed < 0) return usage_error("report", "--seed must be >= 0");
  const std::string format = args.get_or("--format", "text");
  if (format != "text" && format != "json" && format != "csv")
    return usage_error("report", "--validity --format must be text, json or csv");
  session::CohortOptions co;
  co.scenario_path = args.positional()[0];
  co.data_root = args.get_or("--data", "");
  co.threads = static_cast<int>(threads);
  co.print = [](const std::string& l) {
    std::fprintf(stderr, "%s\n", l.c_str());
  };
  std::string name, version, error;
  const auto specs = scored_metric_specs(co.scenario_path, co.data_root, &name, &version, &error);
  if (!error.empty()) {
    std::fprintf(stderr, "trocar report: %s\n", error.c_str());
    return kExitFailure;
  }
  std::vector<session::CohortSession> groups[3];
  const session::Skill skills[3] = {session::Skill::Expert, session::Skill::Intermediate, session::Skill::Novice};
  for (int g = 0; g < 3; ++g) {
    auto c = session::run_cohort(co, skills[g], static_cast<int>(per_group), static_cast<std::uint64_t>(seed),
                                 static_cast<int>(attempts));
    if (!c.ok()) {
      std::fprintf(stderr, "trocar report: %s\n", c.error().message().c_str());
      return kExitFailure;
    }
    groups[g] = std::move(c.value());
  }
  session::ValidityReport r = session::validity_from_cohorts(groups, specs, static_cast<int>(attempts));
  r.scenario = name;
  const std::string text = format == "json"   ? session::to_json(r).dump(2) + "\n"
                           : format == "csv" ? session::validity_csv(r)
                                             : session::validity_text(r);
  if (auto out = args.get("--out")) {
    std::ofstream f(*out, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) {
      std::fprintf(stderr, "trocar report: cannot write %s\n", out->c_str());
      return kExitFailure;
    }
    std::fprintf(stderr, "trocar report: wrote %s (%zu bytes)\n", out->c_str(), text.size());
  } else {
    std::fwrite(text.data(), 1, text.size(), stdout);
  }
  return r.no_overlap && r.intermediates_between ? kExitOk : kExitFailure;
}

struct Install {
  Install() { report_validity() = &run_validity; }
} install;

}  // namespace
}  // namespace trocar::app
