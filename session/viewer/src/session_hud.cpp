// frame_at(): see trocar/session/session_hud.h.
#include "trocar/session/session_hud.h"

#include <filesystem>
#include <string>

#include <unistd.h>

namespace trocar::session {

Result<FrameAtResult> frame_at(lua::Scenario& scenario, const std::string& device, double at) {
  FrameAtResult out;
  SessionHud hud(scenario);
  if (at <= 0.0) {  // the scene at rest, before the first step
    auto w = create_world(scenario.world);
    if (!w.ok()) return make_error(scenario.display_path, "cannot build the world: " + w.error().message());
    viewer::fill_frame_from_world(w.value(), w->find_instrument(scenario.world.instruments.empty()
                                                             ? std::string()
                                                             : scenario.world.instruments.front().name),
                          out.frame);
    out.frame.hud.title = scenario.info.title;
    if (!scenario.procedure.steps.empty()) {
      out.frame.hud.step_name = scenario.procedure.steps.front().name;
      out.frame.hud.instruction = scenario.procedure.steps.front().instruction;
    }
    return out;
  }
  const std::filesystem::path db = std::filesystem::temp_directory_path() /
                                   ("trocar-snapshot-" + std::to_string(::getpid()) + ".db");
  SessionOptions so;
  so.device = device;
  so.db_path = db.string();
  so.progress_interval = 0.0;
  so.message = [&hud](MessageKind kind, const std::string& text) { hud.add_message(kind, text); };
  const double half_dt = 0.5 * scenario.info.dt;
  bool reached = false;
  so.on_step = [&](const World& world, const lua::ProcedureRunner& runner) {
    hud.fill(world, runner, out.frame);
    reached = world.time() + half_dt >= at;
    return !reached;
  };
  auto r = run_session(scenario, so);
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"})
    std::filesystem::remove(db.string() + suffix, ec);
  if (!r.ok()) return r.error();
  out.session = std::move(r.value());
  out.ended_early = !reached;
  if (out.ended_early) SessionHud::finish(out.session, out.frame);
  return out;
}

}  // namespace trocar::session
