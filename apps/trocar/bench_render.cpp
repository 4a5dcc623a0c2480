// `trocar bench render`: the scope view's render time per frame. Runs the scenario to --at with
// its scripted trainee (frame_at), then renders that frame --frames times offscreen, as the
// viewer's render thread does (every tissue's points, colours and normals updated, the scene
// drawn); once with the read-back of the image as well (what `trocar snapshot` adds). Prints the
// median, p90 and max in ms. Needs an X display (xvfb-run -a). It lives in the command because it
// runs a session, a layer above the bench.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "trocar/bench/benchmark.h"
#include "trocar/lua/scenario.h"
#include "trocar/session/session_hud.h"
#include "trocar/viewer/view_renderer.h"

namespace trocar::app {
namespace {

struct Stats {
  double median = 0, p90 = 0, max = 0;  // ms
};

Stats stats_of(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  Stats s;
  s.median = ms[ms.size() / 2];
  s.p90 = ms[std::min(ms.size() - 1, ms.size() * 9 / 10)];
  s.max = ms.back();
  return s;
}

int run_render(const std::vector<std::string>& args) {
  std::string path = "scenarios/drills/flap_retraction.lua";
  double at = 3.0;
  int frames = 100;
  viewer::ViewOptions view;
  view.width = 1280;
  view.height = 720;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const bool more = i + 1 < args.size();
    if (args[i] == "--scenario" && more) {
      path = args[++i];
    } else if (args[i] == "--at" && more) {
      at = std::atof(args[++i].c_str());
    } else if (args[i] == "--frames" && more) {
      frames = std::clamp(std::atoi(args[++i].c_str()), 1, 100000);
    } else if (args[i] == "--size" && more) {
      if (std::sscanf(args[++i].c_str(), "%dx%d", &view.width, &view.height) != 2 ||
          view.width < 16 || view.height < 16 || view.width > 8192 || view.height > 8192) {
        std::fprintf(stderr, "trocar bench render: --size must be WxH, e.g. 1280x720\n");
        return 2;
      }
    } else {
      std::fprintf(stderr, "trocar bench render: unknown or incomplete option '%s'\n",
                   args[i].c_str());
      return 2;
    }
  }
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) {
    std::fprintf(stderr,
                 "trocar bench render: needs an X display (xvfb-run -a trocar bench render)\n");
    return 1;
  }
  lua::LoadResult loaded = lua::load_scenario(path);
  if (!loaded.ok()) {
    for (const auto& p : loaded.problems) std::fprintf(stderr, "%s\n", p.text().c_str());
    return 1;
  }
  auto fr = session::frame_at(*loaded.scenario, "", at);
  if (!fr.ok()) {
    std::fprintf(stderr, "trocar bench render: %s\n", fr.error().message().c_str());
    return 1;
  }
  viewer::SceneRenderer renderer(view);
  renderer.render(fr->frame);  // builds the actors, textures and shaders: not timed
  using clock = std::chrono::steady_clock;
  std::vector<double> draw, draw_read;
  for (int pass = 0; pass < 2; ++pass)
    for (int k = 0; k < frames; ++k) {
      const auto t0 = clock::now();
      renderer.render(fr->frame);
      if (pass == 1) (void)renderer.capture();
      (pass == 0 ? draw : draw_read)
          .push_back(std::chrono::duration<double, std::milli>(clock::now() - t0).count());
    }
  const Stats a = stats_of(draw), b = stats_of(draw_read);
  std::printf("%s at t = %.2f s, %dx%d, %d frames\n", path.c_str(), fr->frame.hud.time, view.width,
              view.height, frames);
  std::printf("  render            median %6.2f ms  p90 %6.2f ms  max %6.2f ms\n", a.median, a.p90,
              a.max);
  std::printf("  render + readback median %6.2f ms  p90 %6.2f ms  max %6.2f ms\n", b.median, b.p90,
              b.max);
  return 0;
}

bench::BenchmarkRegistration reg{
    {"render", "the scope view's render time per frame (needs an X display)",
     "usage: trocar bench render [--scenario FILE.lua] [--at SECONDS] [--frames N]\n"
     "                           [--size WxH]\n"
     "  defaults: the flap drill at 3 s, 100 frames, 1280x720",
     &run_render}};

}  // namespace
}  // namespace trocar::app
