// run_session_with_view(): see trocar/session/view_session.h.
#include "trocar/session/view_session.h"

#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>

#include "trocar/session/session_hud.h"
#include "trocar/viewer/view_window.h"

namespace trocar::session {

Result<SessionResult> run_session_with_view(lua::Scenario& scenario, SessionOptions options,
                                                 double linger) {
  using namespace trocar::viewer;
  FrameBuffer buffer;
  SessionHud hud(scenario);
  ViewFrame latest;

  const bool keyboard = options.device.empty() || options.device == "keyboard";
  KeyboardMouseDevice* keys = nullptr;
  std::unique_ptr<KeyboardMouseDevice> owned;
  if (keyboard) {
    owned = std::make_unique<KeyboardMouseDevice>(
        scenario.world.instruments.empty() ? Vec3{} : scenario.world.instruments.front().initial_tip);
    keys = owned.get();
    // the session owns a forwarding device; `owned` lives until the window thread has ended
    options.make_device = [keys]() { return forwarding_device(*keys); };
    std::printf("keyboard/mouse device: W/S A/D move the tip in the image, I/K or wheel insert/retract,\n"
                "left-drag moves, Space toggles the jaws, Q/E roll, 1/2 buttons, Esc or close ends.\n");
  }

  ViewerSettings vs;
  vs.view.window_title = "Trocar - " + (scenario.info.title.empty() ? scenario.info.name : scenario.info.title);
  vs.input = keys;
  ViewerWindow window(buffer, vs);
  window.start();

  options.realtime = true;  // a trainee watches: wall-clock pace
  auto user_message = options.message;
  auto user_print = options.print;
  options.message = [&hud, user_message, user_print](MessageKind kind, const std::string& text) {
    hud.add_message(kind, text);
    if (user_message) user_message(kind, text);
    else if (user_print) user_print(text);
    else std::printf("%s\n", text.c_str());
  };
  int since_publish = 1 << 20;
  options.on_step = [&](const World& world, const lua::ProcedureRunner& runner) {
    if (window.closed()) return false;  // the trainee closed the window: end the session cleanly
    // publish when the viewer has taken the last frame, and at least every 16 steps
    if (!buffer.has_new() || ++since_publish >= 16) {
      hud.fill(world, runner, latest);
      buffer.back() = latest;
      buffer.publish();
      since_publish = 0;
    }
    return true;
  };
  auto r = run_session(scenario, options);
  if (r.ok() && !window.closed()) {
    SessionHud::finish(r.value(), latest);
    latest.hud.messages = hud.messages();
    buffer.back() = latest;
    buffer.publish();
    const double wait = keyboard ? -1.0 : linger;
    if (wait < 0) std::printf("session over: close the window (or press Esc) to exit\n");
    std::fflush(stdout);
    const auto t0 = std::chrono::steady_clock::now();
    while (!window.closed() &&
           (wait < 0 || std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < wait))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  window.request_close();
  window.join();
  std::printf("viewer: %llu frames, %.1f frames/s\n", static_cast<unsigned long long>(window.frames_rendered()),
              window.mean_fps());
  return r;
}

}  // namespace trocar::session
