// trocar stress [--case NAME] [--json] [--list]: the hard-case catalogue of [stability].
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "json_text.h"

#include "trocar/bench/stress.h"

namespace trocar::app {
namespace {


// a step in microseconds for the table: "-" when not given, "inf" when unconditional
std::string micro(double s) {
  if (!(s > 0.0)) return "-";
  if (!std::isfinite(s)) return "inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", s * 1e6);
  return buf;
}

int run_stress_cmd(const std::vector<std::string>& argv) {
  Args args("stress", {"--json", "--list"}, {"--case"});
  if (!args.parse(argv)) return usage_error("stress", args.error());
  if (!args.positional().empty()) return usage_error("stress", "unexpected argument '" + args.positional()[0] + "'");
  const auto& cases = trocar::bench::stress_cases();
  if (args.has("--list")) {
    for (const auto& c : cases) std::printf("%-22s %s\n", c.name, c.description);
    return kExitOk;
  }
  std::vector<const trocar::bench::StressCase*> chosen;
  if (auto name = args.get("--case")) {
    const auto* c = trocar::bench::find_stress_case(*name);
    if (!c) {
      std::string names;
      for (const auto& k : cases) names += std::string(names.empty() ? "" : ", ") + k.name;
      return usage_error("stress", "unknown case '" + *name + "' (cases: " + names + ")");
    }
    chosen.push_back(c);
  } else {
    for (const auto& c : cases) chosen.push_back(&c);
  }
  const bool json = args.has("--json");
  std::vector<trocar::bench::StressRow> rows;
  for (const auto* c : chosen) {
    if (!json) std::fprintf(stderr, "running %s ...\n", c->name);
    c->run(rows);
  }
  bool all = true;
  for (const auto& r : rows) all = all && r.pass;
  if (json) {
    std::printf("[\n");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& r = rows[i];
      std::printf("  {\"case\": \"%s\", \"integrator\": \"%s\", \"pass\": %s, \"energy_ratio\": %s, "
                  "\"recovered\": %s, \"steps\": %ld, \"max_displacement_m\": %.6g, "
                  "\"displacement_bound_m\": %.6g, \"nan_seen\": %s, \"guard_interventions\": %d, "
                  "\"dt_s\": %s, \"stable_dt_s\": %s, \"note\": \"%s\"}%s\n",
                  r.case_name.c_str(), r.integrator.c_str(), r.pass ? "true" : "false",
                  json_number(r.energy_ratio).c_str(), r.recovered ? "true" : "false", r.steps, r.max_displacement,
                  r.displacement_bound, r.nan_seen ? "true" : "false", r.guard_interventions,
                  r.dt > 0.0 ? json_number(r.dt).c_str() : "null",
                  r.stable_dt > 0.0 ? json_number(r.stable_dt).c_str() : "null",
                  json_escape(r.note).c_str(), i + 1 < rows.size() ? "," : "");
    }
    std::printf("]\n");
  } else {
    std::printf("%-20s %-24s %8s %11s %8s %5s %9s %6s %9s %10s %5s\n", "case", "integrator",
                "steps", "max disp mm", "E ratio", "NaN", "recovered", "guard", "dt us",
                "stable us", "pass");
    for (const auto& r : rows)
      std::printf("%-20s %-24s %8ld %11.3f %8.4f %5s %9s %6d %9s %10s %5s%s%s\n", r.case_name.c_str(),
                  r.integrator.c_str(), r.steps, r.max_displacement * 1e3, r.energy_ratio,
                  r.nan_seen ? "yes" : "no", r.recovered ? "yes" : "no", r.guard_interventions,
                  micro(r.dt).c_str(), micro(r.stable_dt).c_str(), r.pass ? "PASS" : "FAIL",
                  r.note.empty() ? "" : "  ", r.note.c_str());
    std::printf("%zu rows, %s\n", rows.size(), all ? "all pass" : "FAILURES");
  }
  return all ? kExitOk : kExitFailure;
}

CommandRegistration reg{"stress", "run the numerical-stability hard-case catalogue",
                        "usage: trocar stress [--case NAME] [--json] [--list]\n"
                        "  Runs each hard case per integrator and prints steps, max displacement,\n"
                        "  energy ratio (E / (E0 + work in + tolerance), <= 1 passes), NaN seen,\n"
                        "  recovered, guard interventions, the step used and the integrator's\n"
                        "  stable-step estimate (trocar/stable_step.h), pass. Exits 1 if any case fails.",
                        &run_stress_cmd};

}  // namespace
}  // namespace trocar::app
