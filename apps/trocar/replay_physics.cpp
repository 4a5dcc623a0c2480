// replay_through_physics(): see replay_physics.h.
#include "replay_physics.h"

#include <cstdio>

#include "command.h"

#include "trocar/session/replay.h"

namespace trocar::app {

int replay_through_physics(const std::string& scenario_path, const std::string& data_root, const std::string& db,
                           long session_id, double rel_tolerance) {
  trocar::lua::LoadOptions lo;
  lo.data_root = data_root;
  // the scene is rebuilt with the parameters the session ran with
  auto params = trocar::session::stored_params(db, session_id);
  if (!params.ok()) {
    std::fprintf(stderr, "trocar replay: %s\n", params.error().message().c_str());
    return kExitFailure;
  }
  lo.params = params.value();
  for (const auto& [k, v] : lo.params) std::printf("scenario parameter %s = %s (as stored)\n", k.c_str(), v.c_str());
  trocar::lua::LoadResult loaded = trocar::lua::load_scenario(scenario_path, lo);
  if (!loaded.ok()) {
    for (const auto& p : loaded.problems) std::fprintf(stderr, "%s\n", p.text().c_str());
    std::fprintf(stderr, "trocar replay: %s does not load; nothing was replayed\n", scenario_path.c_str());
    return kExitFailure;
  }
  trocar::session::ReplayOptions ro;
  ro.db_path = db;
  ro.session_id = session_id;
  ro.rel_tolerance = rel_tolerance;
  ro.print = [](const std::string& line) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  };
  std::printf("replaying session %ld through %s with the replay device\n", session_id, scenario_path.c_str());
  auto r = trocar::session::replay_session(*loaded.scenario, ro);
  if (!r.ok()) {
    std::fprintf(stderr, "trocar replay: %s\n", r.error().message().c_str());
    return kExitFailure;
  }
  const trocar::session::ReplayResult& x = r.value();
  std::printf("\n%zu samples played back, %.3f s simulated, outcome %s\n", x.samples, x.run.sim_time,
              x.run.outcome.c_str());
  std::printf("%-34s %4s %14s %14s\n", "metric", "tool", "stored", "replayed");
  for (const auto& m : x.metrics)
    std::printf("%-34s %4d %14.6g %14.6g %s%s\n", m.name.c_str(), m.instrument, m.stored, m.replayed, m.unit.c_str(),
                !m.found ? "  MISSING" : (m.match ? "" : "  MISMATCH"));
  if (x.stored_scored) std::printf("score: stored %.2f, replayed %.2f\n", x.stored_score, x.run.score);
  std::printf("%d metrics compared, %d mismatched (relative tolerance %g)\n", x.compared, x.mismatched, rel_tolerance);
  return x.ok() ? kExitOk : kExitFailure;
}

}  // namespace trocar::app
