// render_scene_still: see scene_still.h.
#include "trocar/session/scene_still.h"

#include <cstdlib>

#include "trocar/session/session_hud.h"
#include "trocar/viewer/view_renderer.h"

namespace trocar::session {

Result<SceneStillImage> render_scene_still(lua::Scenario& scenario, const StillView& view) {
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display)
    return make_error(scenario.display_path, "no X display for VTK to render the scene (run under xvfb-run -a)");
  if (view.width < 16 || view.height < 16 || view.width > 4096 || view.height > 4096 || !(view.height_m > 0))
    return make_error(scenario.display_path, "scene still: bad image size or window");
  auto frame = frame_at(scenario, "", 0.0);  // the scene at rest: no session is run
  if (!frame.ok()) return frame.error();
  viewer::ViewOptions opt;
  opt.width = view.width;
  opt.height = view.height;
  opt.offscreen = true;
  opt.hud = false;
  if (view.from_above) opt.ortho = viewer::OrthoView{view.centre, Vec3{0.0, 0.0, -1.0}, Vec3{0.0, 1.0, 0.0}, view.height_m};
  viewer::SceneRenderer renderer(opt);
  renderer.render(frame->frame);
  auto png = renderer.png_bytes();
  if (!png.ok()) return png.error();
  SceneStillImage out;
  out.png = std::move(png.value());
  out.width = view.width;
  out.height = view.height;
  out.world_to_pixel = renderer.world_to_pixel_matrix();
  return out;
}

}  // namespace trocar::session
