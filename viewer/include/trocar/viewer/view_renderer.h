// SceneRenderer: draws a ViewFrame (render snapshot + HUD) with VTK, as the laparoscope sees it.
//
// - camera: at the snapshot's camera position, looking along its (already 30-degree tilted) view
//   direction with its vertical field of view;
// - light: the scope's own lamp at the lens (positional, quadratic distance falloff, a wide cone)
//   and a weak headlight as fill; the image is the round field of a rod-lens scope, black outside
//   a circle as high as the window, with a soft rim;
// - tissues: smooth-shaded, textured surfaces (normals recomputed every frame): the tissue colour
//   (optionally blended towards red by the node strain) times its texture (the author's PNG or a
//   procedural serosa), a tight wet highlight of the tissue's specular strength, its opacity;
// - instruments: insulated shaft, steel clevis and two tapered steel jaws that open and close
//   with the jaw state; ports as small spheres;
// - regions (only those asked for): their nodes as spheres, targets green, dangers red;
// - HUD: step instruction (top left), elapsed time (top right), force gauge with the threshold
//   mark (bottom right), recent messages (bottom left) and, at the end, the score card (centre).
//
// VTK stays inside the library (pimpl): this header has no VTK types. One SceneRenderer belongs to
// one thread (the one that created it).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "trocar/result.h"
#include "trocar/viewer/view_frame.h"

namespace trocar::viewer {

/// A virtual orthographic (parallel) camera instead of the scope, e.g. the workspace seen from
/// above for the report's path view: looking along `view_direction` at `centre`, `height` m of
/// the world across the image height (the width follows the image's aspect). Units: m.
struct OrthoView {
  Vec3 centre{0.0, 0.0, 0.0};
  Vec3 view_direction{0.0, 0.0, -1.0};
  Vec3 up{0.0, 1.0, 0.0};
  double height = 0.1;
};

struct ViewOptions {
  int width = 960, height = 720;      // pixels
  bool offscreen = true;              // false: an on-screen window (the viewer)
  std::string window_title = "Trocar";
  bool strain_overlay = false;        // colour tissue by node strain
  double strain_full_red = 0.4;       // strain that shows fully red
  std::vector<std::string> regions;   // names of regions to draw; "all" = every region
  bool hud = true;
  std::optional<OrthoView> ortho;     // set: draw from this camera, not the scope
  bool scope_mask = true;             // the round field of view (false: the whole rectangle)
};

/// An RGB image, rows from top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;      // width * height * 3
  const std::uint8_t* at(int x, int y) const { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
};

/// PNG files <-> Image (any PNG libpng reads, at most 4096 pixels a side; alpha is dropped). For
/// golden-image tests; read_png is the decoder the textures use.
Result<Image> read_png(const std::string& path);
Result<void> write_png(const Image& image, const std::string& path);

/// Colours the renderer uses (RGB 0..1), for tests and docs.
struct ViewColours {
  static constexpr double background[3] = {0.06, 0.02, 0.02};
  static constexpr double shaft[3] = {0.12, 0.12, 0.13};  // black insulation
  static constexpr double jaw[3] = {0.75, 0.77, 0.80};
  static constexpr double port[3] = {0.35, 0.65, 0.95};
  static constexpr double target[3] = {0.10, 0.85, 0.25};
  static constexpr double danger[3] = {0.95, 0.10, 0.10};
};

class SceneRenderer {
 public:
  explicit SceneRenderer(const ViewOptions& options);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  /// Updates every actor from the frame (creates them on the first call) and renders.
  void render(const ViewFrame& frame);
  /// The last rendered image (reads back the window).
  Image capture();
  /// Writes the last rendered image as PNG.
  Result<void> write_png(const std::string& path);
  /// The last rendered image as the bytes of a PNG file (for embedding, e.g. in a report).
  Result<std::string> png_bytes();
  /// The current camera's projection to pixels as a row-major 3x4 matrix M: [u, v, w] = M [p, 1],
  /// pixel = (u / w, v / w), x from the left and y from the top of the image, edges at 0 and
  /// width / height. Orthographic cameras give a last row (0, 0, 0, 1).
  std::array<double, 12> world_to_pixel_matrix();
  /// Pixel (x from the left, y from the top) a world point projects to with the current camera;
  /// false if it is behind the camera or outside the image.
  bool world_to_pixel(const Vec3& p, double* x, double* y);
  /// The text currently shown by the HUD's instruction and message actors (for tests).
  std::string hud_text() const;
  /// Problems met while building the scene, one line each (a texture file that does not decode:
  /// the tissue is drawn with the procedural texture instead).
  const std::vector<std::string>& warnings() const;

  // on-screen use (view_window.cpp)
  void* vtk_render_window();          // vtkRenderWindow*
  const ViewOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace trocar::viewer
