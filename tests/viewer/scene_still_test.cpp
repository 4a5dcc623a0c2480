// Scene stills for the report (session/viewer scene_still.h): the orthographic view from above and
// the scope's view with their world-to-pixel matrices, checked against what VTK drew; and
// `trocar report` end to end: a real session's path drawn over the real still, read back from
// headless Chromium's DOM. Scene: the flap drill (see viewer_test.cpp): wall top face z = 0 over
// x, y in [-0.04, 0.04], peritoneum x in [-0.03, 0.03], y in [-0.03, 0.02], grasper tip at rest at
// (0, 0.05, 0.03).
#include <catch2/catch.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>

#include "svg_dom.h"
#include "trocar/lua/scenario.h"
#include "trocar/session/scene_still.h"
#include "trocar/session/session_hud.h"
#include "trocar/viewer/view_renderer.h"

using namespace trocar;
using namespace trocar::viewer;

namespace {

const std::string kFlap = std::string(TROCAR_SOURCE_DIR) + "/scenarios/drills/flap_retraction.lua";

std::unique_ptr<lua::Scenario> load_flap() {
  lua::LoadResult r = lua::load_scenario(kFlap);
  REQUIRE(r.ok());
  return std::move(r.scenario);
}

bool is_background(const std::uint8_t* p) {
  for (int c = 0; c < 3; ++c)
    if (std::abs(p[c] - static_cast<int>(ViewColours::background[c] * 255.0 + 0.5)) > 3) return false;
  return true;
}

std::array<double, 2> apply(const std::array<double, 12>& m, const Vec3& p) {
  const double w = m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11];
  return {(m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3]) / w, (m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7]) / w};
}

struct Tmp {
  std::string dir;
  Tmp() {
    std::string t = (std::filesystem::temp_directory_path() / "trocar-still-XXXXXX").string();
    if (char* p = ::mkdtemp(t.data())) dir = p;
  }
  ~Tmp() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  std::string file(const std::string& n) const { return dir + "/" + n; }
};

Image decode(const std::string& png, const Tmp& tmp, const std::string& name) {
  const std::string f = tmp.file(name);
  std::ofstream(f, std::ios::binary) << png;
  auto img = read_png(f);
  REQUIRE(img.ok());
  return *img;
}

std::string base64_decode(const std::string& s) {
  std::string out;
  int bits = 0;
  unsigned acc = 0;
  for (char c : s) {
    int v = c >= 'A' && c <= 'Z' ? c - 'A' : c >= 'a' && c <= 'z' ? c - 'a' + 26 : c >= '0' && c <= '9' ? c - '0' + 52
            : c == '+' ? 62 : c == '/' ? 63 : -1;
    if (v < 0) continue;
    acc = acc << 6 | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>(acc >> bits & 0xff);
    }
  }
  return out;
}

int run(const std::string& cmd, std::string& out) {
  out.clear();
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = ::pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

}  // namespace

TEST_CASE("the still from above is orthographic over the asked window and shows the anatomy where its matrix says",
          "[viewer][report]") {
  auto s = load_flap();
  Tmp tmp;
  session::StillView v;
  v.centre = Vec3{0.0, 0.0, 0.0};
  v.height_m = 0.1;  // 360 px: 3600 px per metre
  v.width = 480;
  v.height = 360;
  auto still = session::render_scene_still(*s, v);
  REQUIRE(still.ok());
  REQUIRE(still->png.rfind("\x89PNG", 0) == 0);
  const auto& m = still->world_to_pixel;
  CHECK(m[8] == Approx(0).margin(1e-12));
  CHECK(m[9] == Approx(0).margin(1e-12));
  CHECK(m[10] == Approx(0).margin(1e-12));
  // the centre at the image centre, +x to the right and +y up at 3600 px/m, z does not move a point
  auto c = apply(m, {0, 0, 0});
  CHECK(c[0] == Approx(240).margin(0.01));
  CHECK(c[1] == Approx(180).margin(0.01));
  auto q = apply(m, {0.05, 0.025, 0.03});
  CHECK(q[0] == Approx(240 + 0.05 * 3600).margin(0.01));
  CHECK(q[1] == Approx(180 - 0.025 * 3600).margin(0.01));

  const Image img = decode(still->png, tmp, "above.png");
  REQUIRE(img.width == 480);
  REQUIRE(img.height == 360);
  auto px = [&](const Vec3& p) {
    const auto uv = apply(m, p);
    return img.at(static_cast<int>(uv[0]), static_cast<int>(uv[1]));
  };
  const std::uint8_t* wall = px({0.035, -0.02, 0.0});    // wall beside the sheet
  const std::uint8_t* sheet = px({-0.01, -0.01, 0.0});   // the peritoneum
  const std::uint8_t* outside = px({0.06, -0.02, 0.0});  // beyond the wall's 4 cm
  INFO("wall " << int(wall[0]) << "," << int(wall[1]) << "," << int(wall[2]) << "; sheet " << int(sheet[0]) << ","
               << int(sheet[1]) << "," << int(sheet[2]));
  CHECK_FALSE(is_background(wall));
  CHECK(wall[0] > wall[1] + 40);  // muscle red
  CHECK_FALSE(is_background(sheet));
  CHECK(sheet[1] > wall[1] + 40);  // pale pink, much lighter than the wall
  CHECK(is_background(outside));
  // the wall's edge at x = 0.04 m lands at 240 + 144 = 384 px: red just inside, background just outside
  CHECK_FALSE(is_background(img.at(380, 200)));
  CHECK(is_background(img.at(389, 200)));

  v.height_m = 0.0;
  CHECK_FALSE(session::render_scene_still(*s, v).ok());
}

TEST_CASE("the world-to-pixel matrix agrees with VTK's own projection for the scope and the ortho camera",
          "[viewer][report]") {
  auto s = load_flap();
  auto fr = session::frame_at(*s, "", 0.0);
  REQUIRE(fr.ok());
  for (bool ortho : {false, true}) {
    ViewOptions o;
    o.width = 480;
    o.height = 360;
    o.hud = false;
    if (ortho) o.ortho = OrthoView{Vec3{0.01, 0.0, 0.0}, Vec3{0.0, 0.0, -1.0}, Vec3{0.0, 1.0, 0.0}, 0.12};
    SceneRenderer r(o);
    r.render(fr->frame);
    const auto m = r.world_to_pixel_matrix();
    for (const Vec3& p : {Vec3{0, 0, 0}, Vec3{0.02, -0.02, 0}, Vec3{-0.03, 0.032, 0}, Vec3{0, 0.05, 0.03}}) {
      double x = 0, y = 0;
      INFO((ortho ? "ortho" : "scope") << " point " << p.x << ", " << p.y << ", " << p.z);
      REQUIRE(r.world_to_pixel(p, &x, &y));
      const auto uv = apply(m, p);
      // within a pixel: world_to_pixel() counts rows from height - 1, the matrix from the top edge
      CHECK(uv[0] == Approx(x).margin(1.01));
      CHECK(uv[1] == Approx(y).margin(1.01));
    }
  }
}

TEST_CASE("trocar report draws a real session's path over the rendered scene, in headless Chromium",
          "[viewer][report][browser]") {
  const std::string trocar = std::string(TROCAR_BINARY_DIR) + "/apps/trocar";
  if (!std::filesystem::exists(trocar)) {
    WARN("SKIP: " << trocar << " is not built");
    return;
  }
  Tmp tmp;
  const std::string db = tmp.file("s.db"), html = tmp.file("s.html");
  std::string out;
  REQUIRE(run(trocar + " run " + kFlap + " --device scripted:expert --trainee 'ex <pert>' --db " + db + " 2>&1", out) == 0);
  INFO(out);
  REQUIRE(run(trocar + " report --db " + db + " --session 1 --format html --out " + html + " --data " +
                  std::string(TROCAR_SOURCE_DIR) + " 2>&1",
              out) == 0);
  std::ifstream in(html, std::ios::binary);
  const std::string page((std::istreambuf_iterator<char>(in)), {});
  CHECK(page.find("<script") == std::string::npos);
  CHECK(page.find("ex &lt;pert&gt;") != std::string::npos);
  CHECK(page.find("flap_retraction.lua at rest (t = 0 s), orthographic, from above") != std::string::npos);

  // the embedded still from above, and where the path starts on it: the grasper's tip at rest,
  // the point between its open jaws: the grey jaws are drawn around it (the still's own pixels
  // where the overlay put the path's first point)
  const auto scenes = trocar::test::svg_elements(page, "plot scene");
  REQUIRE(scenes.size() == 2);
  std::smatch m;
  REQUIRE(std::regex_search(scenes[0], m, std::regex("href=\"data:image/png;base64,([A-Za-z0-9+/=]+)\"")));
  Tmp t2;
  const Image img = decode(base64_decode(m[1]), t2, "embedded.png");
  REQUIRE(std::regex_search(scenes[0], m, std::regex("<circle class=\"start\" cx=\"([0-9.]+)\" cy=\"([0-9.]+)\"")));
  const int sx = static_cast<int>(std::stod(m[1])), sy = static_cast<int>(std::stod(m[2]));
  REQUIRE(sx >= 0);
  REQUIRE(sy >= 0);
  REQUIRE(sx < img.width);
  REQUIRE(sy < img.height);
  int instrument = 0;
  for (int dy = -20; dy <= 20; ++dy)
    for (int dx = -20; dx <= 20; ++dx) {
      const std::uint8_t* p = img.at(std::clamp(sx + dx, 0, img.width - 1), std::clamp(sy + dy, 0, img.height - 1));
      // steel: drawn and unsaturated, unlike every tissue colour
      instrument += !is_background(p) && std::abs(p[0] - p[1]) < 20 && std::abs(p[1] - p[2]) < 20 ? 1 : 0;
    }
  CHECK(instrument > 20);

  if (std::system("command -v chromium > /dev/null 2>&1") != 0) {
    WARN("SKIP: chromium is not installed; the page was not rendered in a browser");
    return;
  }
  std::string dom;
  const std::string common =
      "chromium --headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update "
      "--disable-sync --no-first-run --user-data-dir=" + tmp.file("profile") + " --window-size=1200,1600 ";
  REQUIRE(run(common + "--dump-dom file://" + html + " 2>/dev/null", dom) == 0);
  const auto views = trocar::test::svg_elements(dom, "plot scene");
  REQUIRE(views.size() == 2);
  for (const auto& v : views) {
    CHECK(v.find("<image class=\"still\"") != std::string::npos);
    CHECK(v.find("data:image/png;base64,iVBORw0KGgo") != std::string::npos);  // a PNG signature
    // the path lies on the image and spans a sensible part of it (it is about 12 cm long)
    const auto img_box = trocar::test::frame_box(v);
    auto line = trocar::test::series_box(v);
    REQUIRE_FALSE(line.empty());
    line.y0 += img_box.y0;  // the paths are drawn in the image's frame, below the title
    line.y1 += img_box.y0;
    CHECK(line.x0 >= img_box.x0);
    CHECK(line.x1 <= img_box.x1);
    CHECK(line.y0 >= img_box.y0);
    CHECK(line.y1 <= img_box.y1);
    CHECK(std::max(line.width() / img_box.width(), line.height() / img_box.height()) > 0.3);
  }
  CHECK(views[0].find("class=\"scale-bar\"") != std::string::npos);  // orthographic: a scale
  CHECK(views[1].find("class=\"scale-bar\"") == std::string::npos);  // perspective: none
  CHECK(trocar::test::svg_elements(dom, "plot path").size() == 3);
  const std::string png = tmp.file("s.png");
  REQUIRE(run(common + "--screenshot=" + png + " file://" + html + " > /dev/null 2>&1", out) == 0);
  CHECK(std::filesystem::file_size(png) > 50000);

  // without the scene: said on the page, the plain views stay
  REQUIRE(run(trocar + " report --db " + db + " --session 1 --format html --no-scene --out " + html + " 2>&1", out) == 0);
  std::ifstream in2(html, std::ios::binary);
  const std::string plain((std::istreambuf_iterator<char>(in2)), {});
  CHECK(plain.find("No rendered scene under the path (--no-scene)") != std::string::npos);
  CHECK(plain.find("data:image/png") == std::string::npos);
}
