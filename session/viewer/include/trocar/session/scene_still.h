// A still of a scenario's workspace at rest, rendered offscreen for the report's path views, with
// the projection that maps world points onto it (so a stored tool path can be drawn over it).
#pragma once

#include <array>
#include <string>

#include "trocar/lua/scenario.h"
#include "trocar/result.h"
#include "trocar/vec3.h"

namespace trocar::session {

struct StillView {
  bool from_above = true;   // orthographic, looking down -z (z is up), +y up in the image; else the scope
  Vec3 centre{};            // m, centre of the window (from above)
  double height_m = 0.075;  // m of the world across the image height (from above)
  int width = 480, height = 360;  // pixels
};

struct SceneStillImage {
  std::string png;          // PNG file bytes
  int width = 0, height = 0;
  std::array<double, 12> world_to_pixel{};  // row-major 3x4, see SceneRenderer::world_to_pixel_matrix
};

/// The scene at rest (t = 0: tissues, instruments and ports where the scenario puts them, no HUD).
/// Needs an X display for VTK (xvfb-run on a headless machine); errors say so.
Result<SceneStillImage> render_scene_still(lua::Scenario& scenario, const StillView& view);

}  // namespace trocar::session
