// `trocar bench drill-jitter`: the flap drill's expert path perturbed (read early or late, rounded
// to float32, wobbled) and run through the whole session, one line per perturbation: outcome, tear
// events of the peritoneum, its largest strain. The sweep behind the contact-stiffness numbers in
// docs/performance.md and docs/world.md; the asserted cases are in tests/session/path_jitter_test.
// It lives in the command (not trocar_bench) because it runs sessions, a layer above the bench.
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include "trocar/bench/benchmark.h"
#include "trocar/session/path_perturbation.h"

namespace trocar::app {
namespace {

int run_drill_jitter(const std::vector<std::string>& args) {
  std::string path = "scenarios/drills/flap_retraction.lua";
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--scenario" && i + 1 < args.size()) {
      path = args[++i];
    } else {
      std::fprintf(stderr, "trocar bench drill-jitter: unknown or incomplete option '%s'\n", args[i].c_str());
      return 2;
    }
  }
  lua::LoadResult loaded = lua::load_scenario(path);
  if (!loaded.ok()) {
    for (const auto& p : loaded.problems) std::fprintf(stderr, "%s\n", p.text().c_str());
    return 1;
  }
  const lua::TrajectoryDef* expert = loaded.scenario->find_trajectory("expert");
  if (!expert) {
    std::fprintf(stderr, "trocar bench drill-jitter: %s has no 'expert' trajectory\n", path.c_str());
    return 1;
  }
  const std::vector<haptics::Keyframe> keys = session::trajectory_keyframes(*expert);
  std::vector<session::PathPerturbation> cases;
  for (double ms : {-0.5, -0.4, -0.3, -0.2, -0.15, -0.1, -0.05, -0.02, 0.0, 0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5})
    cases.push_back({ms * 1e-3, false, 0.0});
  cases.push_back({0.0, true, 0.0});
  for (double a : {1e-9, 1e-8, 1e-7, 1e-6}) cases.push_back({0.0, false, a});
  int torn = 0;
  for (const session::PathPerturbation& c : cases) {
    lua::LoadResult fresh = lua::load_scenario(path);  // each run starts from the scenario's own state
    auto x = session::run_perturbed(*fresh.scenario, keys, c, "peritoneum");
    if (!x.ok()) {
      std::fprintf(stderr, "trocar bench drill-jitter: %s\n", x.error().message().c_str());
      return 1;
    }
    torn += x->tears > 0;
    std::printf("shift %+.2f ms  float32 %d  wobble %.0e m: %-9s tears %d (first %.3f s)  max strain %.3f at %.3f s\n",
                c.shift * 1e3, c.float32 ? 1 : 0, c.wobble, x->outcome.c_str(), x->tears, x->first_tear_t,
                x->max_strain, x->max_strain_t);
  }
  std::printf("%d of %zu perturbed runs tore the peritoneum\n", torn, cases.size());
  return 0;
}

bench::BenchmarkRegistration reg{{"drill-jitter", "the flap drill's expert path perturbed: tears and peak strain",
                                  "usage: trocar bench drill-jitter [--scenario FILE.lua]\n"
                                  "  22 perturbations of the expert path (about 30 s).",
                                  &run_drill_jitter}};

}  // namespace
}  // namespace trocar::app
