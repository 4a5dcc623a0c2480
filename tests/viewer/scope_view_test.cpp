// The scope's view: real VTK rendering under Xvfb of tests/viewer/data/scope_scene.lua (a
// textured wall, a blue vein on it, a translucent wet peritoneum over both, an open grasper) at
// 1280x720, the image size of an HD laparoscopy monitor. The golden image guards the whole look;
// the other cases check what a golden image could be regenerated to hide: the round field of view,
// the lamp's distance falloff, the texture and its projection, translucency, the jaws and the HUD.
//
// Regenerate the golden image (and the test texture it uses) after an intended change of the look:
//   TROCAR_UPDATE_GOLDEN=1 xvfb-run -a -s "-screen 0 1280x1024x24" build/tests/test_viewer
//   "[golden]"
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "trocar/lua/scenario.h"
#include "trocar/viewer/texture.h"
#include "trocar/viewer/view_frame.h"
#include "trocar/viewer/view_renderer.h"

using namespace trocar;
using namespace trocar::viewer;

namespace {

const std::string kSource = TROCAR_SOURCE_DIR;
const std::string kScene = kSource + "/tests/viewer/data/scope_scene.lua";
const std::string kTexture = kSource + "/tests/data/textures/fibres_128.png";
const std::string kGolden = kSource + "/tests/viewer/golden/scope_scene_1280x720.png";
constexpr double kFibre[3] = {0.72, 0.24, 0.20};  // RGB of the test texture's muscle fibres
constexpr std::uint32_t kFibreSeed = 7;

bool updating_golden() {
  const char* u = std::getenv("TROCAR_UPDATE_GOLDEN");
  return u && std::string(u) == "1";
}

/// The scene at rest as the viewer gets it (the world's render snapshot).
ViewFrame scene_frame() {
  if (updating_golden()) REQUIRE(write_png(fibre_texture(128, kFibreSeed, kFibre), kTexture).ok());
  lua::LoadOptions o;
  o.data_root = kSource;
  lua::LoadResult r = lua::load_scenario(kScene, o);
  for (const auto& p : r.problems) UNSCOPED_INFO(p.text());
  REQUIRE(r.ok());
  Result<World> w = create_world(r.scenario->world);
  if (!w.ok()) FAIL(w.error().message());
  ViewFrame f;
  fill_frame_from_world(w.value(), InstrumentId{}, f);
  f.hud.title = "Scope view test scene";
  return f;
}

ViewOptions hd(bool hud = false) {
  ViewOptions o;
  o.width = 1280;
  o.height = 720;
  o.hud = hud;
  return o;
}

Image render(const ViewFrame& f, const ViewOptions& o, SceneRenderer** keep = nullptr) {
  static std::unique_ptr<SceneRenderer> last;
  last = std::make_unique<SceneRenderer>(o);
  last->render(f);
  if (keep) *keep = last.get();
  return last->capture();
}

double luminance(const std::uint8_t* p) {
  return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
}

/// Mean luminance and colour of a (2r+1)^2 patch.
double patch_luminance(const Image& img, double x, double y, int r, double rgb[3] = nullptr) {
  double sum = 0, c[3] = {0, 0, 0};
  int n = 0;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const std::uint8_t* p = img.at(std::clamp(static_cast<int>(x) + dx, 0, img.width - 1),
                                     std::clamp(static_cast<int>(y) + dy, 0, img.height - 1));
      sum += luminance(p);
      for (int k = 0; k < 3; ++k) c[k] += p[k];
      ++n;
    }
  if (rgb)
    for (int k = 0; k < 3; ++k) rgb[k] = c[k] / n;
  return sum / n;
}

Vec3 pixel_of(SceneRenderer& r, const Vec3& p) {
  double x = 0, y = 0;
  REQUIRE(r.world_to_pixel(p, &x, &y));
  return {x, y, 0};
}

double blueness(const double rgb[3]) {
  return rgb[2] / (rgb[0] + rgb[1] + rgb[2] + 1e-9);
}

}  // namespace

TEST_CASE("scope view: golden image of the test scene at 1280x720", "[viewer][golden]") {
  const ViewFrame f = scene_frame();
  const Image img = render(f, hd());
  REQUIRE(img.width == 1280);
  REQUIRE(img.height == 720);
  if (updating_golden()) {
    std::filesystem::create_directories(std::filesystem::path(kGolden).parent_path());
    REQUIRE(write_png(img, kGolden).ok());
    WARN("golden image rewritten: " << kGolden);
  }
  auto g = read_png(kGolden);
  REQUIRE(g.ok());
  REQUIRE(g->width == img.width);
  REQUIRE(g->height == img.height);
  // per channel absolute differences; an outlier is a pixel with any channel off by more than 48
  Image diff = img;
  double sum = 0;
  std::size_t outliers = 0;
  for (std::size_t i = 0; i < img.rgb.size(); i += 3) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(img.rgb[i + c] - g->rgb[i + c]);
      sum += d;
      worst = std::max(worst, d);
      diff.rgb[i + c] = static_cast<std::uint8_t>(std::min(255, 4 * d));  // amplified for the eye
    }
    outliers += worst > 48 ? 1 : 0;
  }
  const double pixels = static_cast<double>(img.rgb.size() / 3);
  const double mean_abs = sum / (3.0 * pixels), outlier_fraction = outliers / pixels;
  std::printf(
      "scope view golden: mean absolute difference %.3f / 255 per channel (limit 2.0), "
      "outliers %.4f %% of pixels (limit 0.5 %%)\n",
      mean_abs, 100.0 * outlier_fraction);
  // tolerance: llvmpipe and other drivers move edges by a pixel and shading by a few levels
  const bool ok = mean_abs < 2.0 && outlier_fraction < 0.005;
  if (!ok) {
    const std::string out = std::string(TROCAR_BINARY_DIR) + "/scope_scene_1280x720";
    CHECK(write_png(img, out + "_actual.png").ok());
    CHECK(write_png(diff, out + "_diff.png").ok());
    WARN("wrote " << out << "_actual.png and " << out << "_diff.png (differences x4)");
  }
  CHECK(mean_abs < 2.0);
  CHECK(outlier_fraction < 0.005);
}

TEST_CASE("scope view: a round field of view, black outside, lit inside, with the HUD on top",
          "[viewer]") {
  const ViewFrame f = scene_frame();
  SceneRenderer* r = nullptr;
  const Image img = render(f, hd(true), &r);
  // the corners and the sides beyond the circle (diameter = image height, centred) are black
  auto black = [&](int x, int y) {
    const std::uint8_t* p = img.at(x, y);
    return p[0] <= 2 && p[1] <= 2 && p[2] <= 2;
  };
  int corner_black = 0;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x)
      corner_black += black(1279 - x, 719 - y) + black(1279 - x, 100 + y) + black(x, 300 + y);
  CHECK(corner_black == 3 * 64);  // bottom-right, right side, left side (the HUD is elsewhere)
  CHECK(black(640 - 370, 360));   // just outside the circle, left and right of the centre
  CHECK(black(640 + 370, 360));
  // the centre is lit: the wall and peritoneum under the scope's lamp
  CHECK(patch_luminance(img, 640, 360, 20) > 60.0);
  // inside the rim the image is not black: a ring of pixels at 0.8 of the radius
  int lit = 0;
  for (int k = 0; k < 64; ++k) {
    const double a = 6.283185307179586 * k / 64;
    lit += !black(static_cast<int>(640 + 288 * std::cos(a)),
                  static_cast<int>(360 + 288 * std::sin(a)));
  }
  CHECK(lit == 64);
  // the HUD draws over the black mask: the title's white letters in the top-left corner
  int white = 0;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 260; ++x) {
      const std::uint8_t* p = img.at(x, y);
      white += (p[0] > 200 && p[1] > 200 && p[2] > 200) ? 1 : 0;
    }
  CHECK(white > 50);
  CHECK(r->hud_text().find("Scope view test scene") != std::string::npos);
}

TEST_CASE("scope view: the lamp at the lens falls off with distance", "[viewer]") {
  ViewFrame near = scene_frame();
  ViewFrame far = near;
  // the point the scope looks at on the peritoneum, and the scope moved back twice as far from it
  const CameraSnapshot& cam = near.snapshot.camera;
  const double t = (0.006 - cam.position.z) / cam.view_direction.z;  // the sheet's plane z = 6 mm
  const Vec3 target = cam.position + t * cam.view_direction;
  far.snapshot.camera.position = target - 2.0 * t * cam.view_direction;
  far.snapshot.instruments.clear();  // nothing in front of the target
  near.snapshot.instruments.clear();
  SceneRenderer* rn = nullptr;
  const Image a = render(near, hd(), &rn);
  const Vec3 pa = pixel_of(*rn, target);
  const double la = patch_luminance(a, pa.x, pa.y, 6);
  SceneRenderer* rf = nullptr;
  const Image b = render(far, hd(), &rf);
  const Vec3 pb = pixel_of(*rf, target);
  const double lb = patch_luminance(b, pb.x, pb.y, 6);
  INFO("luminance at " << t << " m: " << la << ", at " << 2 * t << " m: " << lb);
  // same point, same angle of incidence: only the distance changed. Quadratic falloff with the
  // floor gives about 0.45 of the brightness (the weak headlight does not fall off).
  CHECK(lb < 0.7 * la);
  CHECK(lb > 0.15 * la);
}

TEST_CASE("scope view: the author's texture shows on the wall along the documented projection",
          "[viewer]") {
  const ViewFrame f = scene_frame();
  REQUIRE(f.snapshot.tissues.size() == 3);
  const TissueSnapshot& wall = f.snapshot.tissues[0];
  REQUIRE(wall.name == "wall");
  CHECK(wall.appearance.texture.find("fibres_128.png") != std::string::npos);
  SceneRenderer* r = nullptr;
  const Image img = render(f, hd(), &r);
  CHECK(r->warnings().empty());
  // the bare wall right of the peritoneum, its top face
  const Vec3 c = pixel_of(*r, Vec3{0.04, -0.02, 0.0});
  double rgb[3];
  patch_luminance(img, c.x, c.y, 12, rgb);
  INFO("wall patch at (" << c.x << ", " << c.y << "): " << rgb[0] << ", " << rgb[1] << ", "
                         << rgb[2]);
  // the fibres' colour (red muscle), not the wall's default colour times the pale serosa
  CHECK(rgb[0] > 1.8 * rgb[1]);
  // the pixels vary, and more across the fibres (image y, the wall's v = y axis) than along them
  // (image x ~ the wall's u = x axis, its longest side)
  double along = 0, across = 0, mean = 0, sq = 0;
  int n = 0;
  for (int y = static_cast<int>(c.y) - 12; y <= static_cast<int>(c.y) + 12; ++y)
    for (int x = static_cast<int>(c.x) - 6; x <= static_cast<int>(c.x) + 6; ++x) {
      const double l = luminance(img.at(x, y));
      along += std::abs(luminance(img.at(x + 1, y)) - l);
      across += std::abs(luminance(img.at(x, y + 1)) - l);
      mean += l;
      sq += l * l;
      ++n;
    }
  mean /= n;
  const double sd = std::sqrt(std::max(0.0, sq / n - mean * mean));
  INFO("luminance sd " << sd << ", mean |d/dx| " << along / n << ", mean |d/dy| " << across / n);
  CHECK(sd > 4.0);
  CHECK(along < 0.8 * across);
}

TEST_CASE(
    "scope view: the landmark shows through the translucent peritoneum, not through an opaque one",
    "[viewer]") {
  ViewFrame f = scene_frame();
  REQUIRE(f.snapshot.tissues[2].name == "peritoneum");
  CHECK(f.snapshot.tissues[2].appearance.opacity == Approx(0.55));
  f.snapshot.instruments.clear();
  // the vein's top face seen through the sheet, and the wall beside the vein seen through it
  const Vec3 over_vein{-0.015, 0.006, 0.0042}, beside{-0.015, -0.02, 0.0};
  SceneRenderer* r = nullptr;
  double on[3], off[3];
  const Image img = render(f, hd(), &r);
  patch_luminance(img, pixel_of(*r, over_vein).x, pixel_of(*r, over_vein).y, 3, on);
  patch_luminance(img, pixel_of(*r, beside).x, pixel_of(*r, beside).y, 3, off);
  INFO("over the vein " << on[0] << "," << on[1] << "," << on[2] << "; beside " << off[0] << ","
                        << off[1] << "," << off[2]);
  CHECK(blueness(on) > blueness(off) + 0.08);
  f.snapshot.tissues[2].appearance.opacity = 1.0;
  const Image opaque = render(f, hd(), &r);
  patch_luminance(opaque, pixel_of(*r, over_vein).x, pixel_of(*r, over_vein).y, 3, on);
  patch_luminance(opaque, pixel_of(*r, beside).x, pixel_of(*r, beside).y, 3, off);
  INFO("opaque: over the vein " << on[0] << "," << on[1] << "," << on[2]);
  CHECK(std::abs(blueness(on) - blueness(off)) < 0.03);
}

TEST_CASE("scope view: the wet highlight follows the tissue's specular strength", "[viewer]") {
  ViewFrame f = scene_frame();
  f.snapshot.instruments.clear();
  // the scope straight above the peritoneum: the lamp's mirror image is in the middle of the view
  f.snapshot.camera.position = Vec3{-0.02, 0.0, 0.13};  // 12.4 cm: the lamp's normalising distance
  f.snapshot.camera.view_direction = Vec3{0.0, 0.0, -1.0};
  f.snapshot.camera.up = Vec3{0.0, 1.0, 0.0};
  const double wet = patch_luminance(render(f, hd()), 640, 360, 4);
  for (TissueSnapshot& t : f.snapshot.tissues) t.appearance.specular = 0.0;
  const double matt = patch_luminance(render(f, hd()), 640, 360, 4);
  INFO("centre luminance wet " << wet << ", matt " << matt);
  CHECK(wet > matt + 40.0);
}

TEST_CASE("scope view: the jaws are models that open and close with the jaw state", "[viewer]") {
  ViewFrame open = scene_frame();
  REQUIRE(open.snapshot.instruments.size() == 1);
  ViewFrame closed = open;
  InstrumentSnapshot& c = closed.snapshot.instruments[0];
  c.jaw_tip[0] = c.jaw_tip[1] = c.tip;  // as the engine's pose does for closed jaws
  c.jaw_closed = true;
  const InstrumentSnapshot& o = open.snapshot.instruments[0];
  REQUIRE(norm(o.jaw_tip[0] - o.jaw_tip[1]) > 0.01);  // 1 rad opening of 2 cm jaws
  SceneRenderer* r = nullptr;
  const Image a = render(open, hd(), &r);
  // 70 % along the open jaw 0, offset half a jaw thickness outwards from its grip face
  const Vec3 along = o.hinge + 0.7 * (o.jaw_tip[0] - o.hinge);
  const Vec3 p = pixel_of(*r, along);
  const Image b = render(closed, hd(), &r);
  double jaw_open[3], jaw_closed[3];
  patch_luminance(a, p.x, p.y, 1, jaw_open);
  patch_luminance(b, p.x, p.y, 1, jaw_closed);
  INFO("pixel (" << p.x << ", " << p.y << "): open " << jaw_open[0] << "," << jaw_open[1] << ","
                 << jaw_open[2] << "; closed " << jaw_closed[0] << "," << jaw_closed[1] << ","
                 << jaw_closed[2]);
  // open: steel, unsaturated and lit; closed: what lies behind the jaw, not steel
  CHECK(std::abs(jaw_open[0] - jaw_open[2]) < 25.0);
  CHECK(jaw_open[1] > 60.0);
  CHECK(std::abs(jaw_open[0] - jaw_closed[0]) + std::abs(jaw_open[1] - jaw_closed[1]) +
            std::abs(jaw_open[2] - jaw_closed[2]) >
        120.0);
  int changed = 0;
  for (std::size_t i = 0; i < a.rgb.size(); i += 3)
    changed += (std::abs(a.rgb[i] - b.rgb[i]) + std::abs(a.rgb[i + 1] - b.rgb[i + 1]) > 40) ? 1 : 0;
  CHECK(changed > 300);
}

TEST_CASE(
    "scope view: a texture file that does not decode is a warning naming it, and the tissue is "
    "still drawn",
    "[viewer]") {
  ViewFrame f = scene_frame();
  const std::string bad = std::string(TROCAR_BINARY_DIR) + "/scope_view_corrupt.png";
  {
    // a real PNG cut in the middle of its image data: the loader's structural check would refuse
    // it; the viewer meets it when the file is replaced after loading
    std::ifstream in(kTexture, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    REQUIRE(bytes.size() > 200);
    std::ofstream(bad, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  f.snapshot.tissues[0].appearance.texture = bad;
  f.snapshot.tissues[1].appearance.texture =
      std::string(TROCAR_BINARY_DIR) + "/no_such_texture.png";
  SceneRenderer* r = nullptr;
  const Image img = render(f, hd(), &r);
  REQUIRE(r->warnings().size() == 2);
  CHECK(r->warnings()[0].find("tissue 'wall': ") == 0);
  CHECK(r->warnings()[0].find(bad) != std::string::npos);
  CHECK(r->warnings()[1].find("no_such_texture.png") != std::string::npos);
  CHECK(patch_luminance(img, 640, 360, 20) > 60.0);
  std::filesystem::remove(bad);
}
