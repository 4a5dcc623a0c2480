// trocar snapshot SCENARIO.lua --at SECONDS --out FILE.png: one offscreen frame of a session.
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"

#include "trocar/lua/scenario.h"
#include "trocar/viewer/view_renderer.h"
#include "trocar/session/session_hud.h"

namespace trocar::app {
namespace {

bool parse_size(const std::string& s, int* w, int* h) {
  const auto x = s.find('x');
  if (x == std::string::npos) return false;
  char* end = nullptr;
  const long a = std::strtol(s.c_str(), &end, 10);
  if (end != s.c_str() + x) return false;
  const long b = std::strtol(s.c_str() + x + 1, &end, 10);
  if (*end != '\0' || a < 16 || b < 16 || a > 8192 || b > 8192) return false;
  *w = static_cast<int>(a);
  *h = static_cast<int>(b);
  return true;
}

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

int run_snapshot(const std::vector<std::string>& argv) {
  Args args("snapshot", {"--strain", "--no-hud"}, {"--device", "--at", "--out", "--size", "--regions", "--data"});
  if (!args.parse(argv)) return usage_error("snapshot", args.error());
  if (args.positional().size() != 1) return usage_error("snapshot", "expected exactly one scenario file");
  if (!args.get("--at")) return usage_error("snapshot", "--at SECONDS is required");
  if (!args.get("--out")) return usage_error("snapshot", "--out FILE.png is required");
  double at = 0.0;
  if (!args.get_double("--at", 0.0, &at)) return usage_error("snapshot", args.error());
  if (at < 0.0) return usage_error("snapshot", "--at must be >= 0 s");
  trocar::viewer::ViewOptions view;
  if (auto s = args.get("--size"); s && !parse_size(*s, &view.width, &view.height))
    return usage_error("snapshot", "--size must be WxH in pixels, e.g. 960x720");
  view.offscreen = true;
  view.strain_overlay = args.has("--strain");
  view.hud = !args.has("--no-hud");
  view.regions = split_commas(args.get_or("--regions", ""));
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) {
    std::fprintf(stderr, "trocar snapshot: VTK needs an X display to render (even offscreen); "
                         "run under 'xvfb-run -a trocar snapshot ...'\n");
    return kExitFailure;
  }

  const std::string path = args.positional()[0];
  trocar::lua::LoadOptions opt;
  opt.data_root = args.get_or("--data", "");
  trocar::lua::LoadResult loaded = trocar::lua::load_scenario(path, opt);
  if (!loaded.ok()) {
    for (const auto& p : loaded.problems) std::fprintf(stderr, "%s\n", p.text().c_str());
    std::fprintf(stderr, "%s: %zu problem%s; nothing was rendered\n", path.c_str(), loaded.problems.size(),
                 loaded.problems.size() == 1 ? "" : "s");
    return kExitFailure;
  }
  std::printf("running '%s' to t = %.3f s ...\n", loaded.scenario->info.name.c_str(), at);
  std::fflush(stdout);
  auto fr = trocar::session::frame_at(*loaded.scenario, args.get_or("--device", ""), at);
  if (!fr.ok()) {
    std::fprintf(stderr, "trocar snapshot: %s\n", fr.error().message().c_str());
    return kExitFailure;
  }
  if (fr->ended_early)
    std::printf("note: the session ended at t = %.3f s (%s), before --at; rendering its end with the score card\n",
                fr->frame.hud.time, fr->session.outcome.c_str());
  trocar::viewer::SceneRenderer renderer(view);
  renderer.render(fr->frame);
  const std::string out = *args.get("--out");
  if (auto w = renderer.write_png(out); !w.ok()) {
    std::fprintf(stderr, "trocar snapshot: %s\n", w.error().message().c_str());
    return kExitFailure;
  }
  std::printf("wrote %s (%dx%d, t = %.3f s)\n", out.c_str(), view.width, view.height, fr->frame.hud.time);
  return kExitOk;
}

CommandRegistration reg{"snapshot", "render one frame of a scenario offscreen to a PNG",
                        "usage: trocar snapshot SCENARIO.lua --at SECONDS --out FILE.png [--device SPEC]\n"
                        "                       [--size WxH] [--regions NAME,...|all] [--strain] [--no-hud]\n"
                        "                       [--data DIR]\n\n"
                        "Runs the scenario headless with the device up to the given simulated time and\n"
                        "renders the laparoscope's view with the HUD. Nothing is stored.\n"
                        "  --at SECONDS    simulated time of the frame (0 = the scene at rest)\n"
                        "  --out FILE.png  image to write\n"
                        "  --device SPEC   as for 'trocar run' (default: the scenario's first trajectory)\n"
                        "  --size WxH      image size in pixels (default 960x720)\n"
                        "  --regions LIST  regions to draw (comma separated names, or 'all')\n"
                        "  --strain        colour tissue by strain (red at the tear strain 0.4)\n"
                        "  --no-hud        scene only\n"
                        "Needs an X display (use xvfb-run -a on a headless machine).",
                        &run_snapshot};

}  // namespace
}  // namespace trocar::app
