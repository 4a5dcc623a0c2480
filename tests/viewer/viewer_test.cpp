// The VTK viewer: real offscreen and on-screen rendering under Xvfb (scripts/test runs ctest under
// xvfb-run -a). The scene is the flap-retraction drill (scenarios/drills/flap_retraction.lua):
// camera behind the hinge at (0, -0.10, 0.12) looking at the origin through a 30-degree scope,
// wall top face z = 0 over x, y in [-0.04, 0.04], peritoneum sheet x in [-0.03, 0.03],
// y in [-0.03, 0.02] 0.5 mm above it, grasper from the port at (0, 0.12, 0.10), tip at (0, 0.05, 0.03).
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "trocar/lua/scenario.h"
#include "trocar/viewer/view_frame.h"
#include "trocar/viewer/view_renderer.h"
#include "trocar/session/session_hud.h"
#include "trocar/viewer/view_window.h"

using namespace trocar;
using namespace trocar::viewer;
using namespace trocar::session;

namespace {

const std::string kFlap = std::string(TROCAR_SOURCE_DIR) + "/scenarios/drills/flap_retraction.lua";

std::unique_ptr<lua::Scenario> load_flap() {
  lua::LoadResult r = lua::load_scenario(kFlap);
  for (const auto& p : r.problems) UNSCOPED_INFO(p.text());
  REQUIRE(r.ok());
  return std::move(r.scenario);
}

ViewFrame frame_of(lua::Scenario& s, double at, const std::string& device = "scripted:expert") {
  auto r = frame_at(s, device, at);
  if (!r.ok()) FAIL(r.error().message());
  return r->frame;
}

bool is_background(const std::uint8_t* p) {
  for (int c = 0; c < 3; ++c)
    if (std::abs(p[c] - static_cast<int>(ViewColours::background[c] * 255.0 + 0.5)) > 3) return false;
  return true;
}

/// Fraction of background pixels within the scope's round field (0.9 of its radius: inside the
/// soft rim; the black outside is the mask, not background).
double background_fraction(const Image& img, int x0, int y0, int x1, int y1) {
  const double cx = 0.5 * img.width, cy = 0.5 * img.height, r = 0.45 * img.height;
  int n = 0, bg = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > r * r) continue;
      ++n;
      bg += is_background(img.at(x, y)) ? 1 : 0;
    }
  return n > 0 ? static_cast<double>(bg) / n : 1.0;
}

/// Chromaticity distance between a pixel and a reference colour (shading scales all channels, so
/// compare r,g,b / (r+g+b)).
double chroma_distance(const std::uint8_t* p, const double ref[3]) {
  const double s = p[0] + p[1] + p[2] + 1e-9, rs = ref[0] + ref[1] + ref[2];
  double d = 0;
  for (int c = 0; c < 3; ++c) d += std::pow(p[c] / s - ref[c] / rs, 2);
  return std::sqrt(d);
}

/// Mean colour of a (2r+1)^2 pixel patch.
void patch_mean(const Image& img, double x, double y, int r, std::uint8_t out[3]) {
  double sum[3] = {0, 0, 0};
  int n = 0;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int px = std::clamp(static_cast<int>(x) + dx, 0, img.width - 1);
      const int py = std::clamp(static_cast<int>(y) + dy, 0, img.height - 1);
      for (int c = 0; c < 3; ++c) sum[c] += img.at(px, py)[c];
      ++n;
    }
  for (int c = 0; c < 3; ++c) out[c] = static_cast<std::uint8_t>(sum[c] / n + 0.5);
}

ViewOptions small(int w = 480, int h = 360) {
  ViewOptions o;
  o.width = w;
  o.height = h;
  o.offscreen = true;
  return o;
}

}  // namespace

TEST_CASE("the triple buffer hands over the newest frame without tearing", "[viewer]") {
  FrameBuffer buf;
  CHECK_FALSE(buf.acquire());  // nothing published yet
  buf.back().hud.time = 1.0;
  buf.publish();
  buf.back().hud.time = 2.0;
  buf.publish();  // overwrites the unread frame: the consumer sees only the newest
  REQUIRE(buf.acquire());
  CHECK(buf.front().hud.time == 2.0);
  CHECK(buf.front().serial == 2);
  CHECK_FALSE(buf.acquire());
  CHECK(buf.front().hud.time == 2.0);  // unchanged until the next publish

  // two threads: every frame the reader sees is complete (time and step written together) and
  // serials never go backwards
  FrameBuffer shared;
  constexpr int kFrames = 20000;
  std::thread writer([&] {
    for (int i = 1; i <= kFrames; ++i) {
      ViewFrame& f = shared.back();
      f.hud.time = i;
      f.snapshot.step = static_cast<std::uint64_t>(i);
      f.snapshot.time = i;
      shared.publish();
    }
  });
  std::uint64_t last = 0;
  bool torn = false, backwards = false;
  while (last < kFrames) {
    if (!shared.acquire()) continue;
    const ViewFrame& f = shared.front();
    torn = torn || f.hud.time != static_cast<double>(f.snapshot.step) || f.snapshot.time != f.hud.time;
    backwards = backwards || f.serial < last;
    last = f.serial;
  }
  writer.join();
  CHECK_FALSE(torn);
  CHECK_FALSE(backwards);
  CHECK(last == kFrames);
}

TEST_CASE("the keyboard/mouse device maps keys to tip moves and jaws and buttons", "[viewer]") {
  const Vec3 start{0.0, 0.05, 0.03};
  KeyboardMouseDevice d(start);
  d.set_frame(Vec3{1, 0, 0}, Vec3{0, 0, 1}, Vec3{0, -0.6, -0.8});
  const double s = KeyboardMouseDevice::kKeyStep;
  CHECK(d.key("w", true));
  CHECK(d.key("Right", true));
  CHECK(d.key("i", true));
  CHECK_FALSE(d.key("x", true));  // not mapped
  haptics::DeviceInput in;
  REQUIRE(d.read(0.5, &in) == haptics::DeviceStatus::kOk);
  CHECK(in.position.x == Approx(start.x + s).margin(1e-12));
  CHECK(in.position.y == Approx(start.y - 0.6 * s).margin(1e-12));
  CHECK(in.position.z == Approx(start.z + s - 0.8 * s).margin(1e-12));
  CHECK((in.buttons & haptics::kButtonJawClose) == 0);
  CHECK(in.jaw_angle > 0.05);
  d.key("space", true);
  d.key("1", true);
  d.read(0.6, &in);
  CHECK((in.buttons & haptics::kButtonJawClose) != 0);
  CHECK((in.buttons & haptics::kButtonStapleFire) != 0);
  CHECK(in.jaw_angle == 0.0);
  d.key("1", false);
  d.drag(10, -20);
  d.wheel(-2);
  d.read(0.7, &in);
  CHECK((in.buttons & haptics::kButtonStapleFire) == 0);
  const double p = KeyboardMouseDevice::kPixelStep;
  CHECK(in.position.x == Approx(start.x + s + 10 * p).margin(1e-12));
  CHECK(in.position.z == Approx(start.z + s - 0.8 * s - 20 * p + 2 * 0.8 * s).margin(1e-12));
}

TEST_CASE("snapshot of the drill at rest is not blank and has tissue and instrument colours where the scope sees them",
          "[viewer]") {
  auto s = load_flap();
  const ViewFrame f = frame_of(*s, 0.0);
  REQUIRE(f.snapshot.camera.present);
  REQUIRE(f.snapshot.tissues.size() == 2);
  ViewOptions o = small();
  o.hud = false;
  SceneRenderer r(o);
  r.render(f);
  const Image img = r.capture();
  REQUIRE(img.width == 480);
  REQUIRE(img.height == 360);
  // not blank: the 8 cm block seen from about 18 cm with a 70-degree field covers roughly a fifth
  // of the round field (an empty scene would be 100% background)
  const double bg = background_fraction(img, 0, 0, img.width, img.height);
  CHECK(bg < 0.95);
  CHECK(bg > 0.5);  // and the camera is not inside a tissue

  double wall_rgb[3], peri_rgb[3];
  tissue_colour("wall", 0, wall_rgb);
  tissue_colour("peritoneum", 1, peri_rgb);
  auto expect_tissue = [&](const Vec3& p, const double* want, const double* other) {
    double x = 0, y = 0;
    REQUIRE(r.world_to_pixel(p, &x, &y));
    std::uint8_t c[3];
    patch_mean(img, x, y, 2, c);
    INFO("pixel (" << x << ", " << y << ") = " << int(c[0]) << "," << int(c[1]) << "," << int(c[2]));
    CHECK_FALSE(is_background(c));
    CHECK(chroma_distance(c, want) < chroma_distance(c, other));
    CHECK(chroma_distance(c, want) < 0.06);
  };
  // the middle of the sheet (it lies on the wall) and a strip of wall beyond its free edge
  expect_tissue(Vec3{-0.01, -0.005, 0.0005}, peri_rgb, wall_rgb);
  expect_tissue(Vec3{-0.03, 0.032, 0.0}, wall_rgb, peri_rgb);

  // the grasper shaft, 3 cm behind the jaw hinge: grey steel
  const InstrumentSnapshot& g = f.snapshot.instruments.at(0);
  const Vec3 axis = (1.0 / norm(g.hinge - g.port)) * (g.hinge - g.port);
  double x = 0, y = 0;
  REQUIRE(r.world_to_pixel(g.hinge - 0.03 * axis, &x, &y));
  std::uint8_t c[3];
  patch_mean(img, x, y, 1, c);
  INFO("shaft pixel (" << x << ", " << y << ") = " << int(c[0]) << "," << int(c[1]) << "," << int(c[2]));
  CHECK_FALSE(is_background(c));
  CHECK(std::abs(c[0] - c[1]) < 20);  // unsaturated, unlike every tissue colour
  CHECK(std::abs(c[1] - c[2]) < 20);
}

TEST_CASE("a tissue's display colour from the scenario replaces the one chosen from its name", "[viewer]") {
  auto s = load_flap();
  ViewFrame f = frame_of(*s, 0.0);
  REQUIRE(f.snapshot.tissues.size() == 2);
  REQUIRE(f.snapshot.tissues[1].name == "peritoneum");
  const double green[3] = {0.15, 0.75, 0.25};
  for (int c = 0; c < 3; ++c) f.snapshot.tissues[1].display_color[c] = static_cast<float>(green[c]);
  ViewOptions o = small();
  o.hud = false;
  SceneRenderer r(o);
  r.render(f);
  const Image img = r.capture();
  double peri_rgb[3];
  tissue_colour("peritoneum", 1, peri_rgb);
  double x = 0, y = 0;
  REQUIRE(r.world_to_pixel(Vec3{-0.01, -0.005, 0.0005}, &x, &y));  // the middle of the sheet
  std::uint8_t c[3];
  patch_mean(img, x, y, 2, c);
  INFO("pixel (" << x << ", " << y << ") = " << int(c[0]) << "," << int(c[1]) << "," << int(c[2]));
  CHECK(chroma_distance(c, green) < 0.06);
  CHECK(chroma_distance(c, green) < chroma_distance(c, peri_rgb));
}

TEST_CASE("regions are drawn only when asked and in their colours", "[viewer]") {
  auto s = load_flap();
  ViewFrame f = frame_of(*s, 0.0);
  ViewOptions o = small();
  o.hud = false;
  o.regions = {"flap_edge"};  // on top of the sheet, visible at rest
  SceneRenderer with(o);
  with.render(f);
  const Image a = with.capture();
  o.regions.clear();
  SceneRenderer without(o);
  without.render(f);
  const Image b = without.capture();
  int green = 0, differ = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const std::uint8_t* p = a.at(x, y);
      const std::uint8_t* q = b.at(x, y);
      if (p[0] != q[0] || p[1] != q[1] || p[2] != q[2]) ++differ;
      if (p[1] > 120 && p[1] > 2 * p[0] && p[1] > 2 * p[2]) ++green;
    }
  CHECK(differ > 50);
  CHECK(green > 50);  // 13 nodes drawn as 9 px spheres in the target green
}

TEST_CASE("the HUD shows the instruction and time and force gauge", "[viewer]") {
  auto s = load_flap();
  const ViewFrame f = frame_of(*s, 0.0);
  ViewOptions o = small();
  SceneRenderer with(o);
  with.render(f);
  const Image a = with.capture();
  o.hud = false;
  SceneRenderer without(o);
  without.render(f);
  const Image b = without.capture();
  auto changed = [&](int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const std::uint8_t* p = a.at(x, y);
        const std::uint8_t* q = b.at(x, y);
        n += (std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 30) ? 1 : 0;
      }
    return n;
  };
  CHECK(changed(0, 0, a.width / 2, a.height / 8) > 200);                 // title + instruction, top left
  CHECK(changed(a.width * 3 / 4, 0, a.width, a.height / 10) > 40);       // clock, top right
  CHECK(changed(a.width * 2 / 3, a.height * 8 / 10, a.width, a.height) > 300);  // force gauge, bottom right
  const std::string text = with.hud_text();
  CHECK(text.find("Bring the grasper to the free edge") != std::string::npos);
  CHECK(text.find("0:00.0") != std::string::npos);
  CHECK(text.find("limit 2.5 N") != std::string::npos);
}

TEST_CASE("a frame in the middle of the expert run shows the grasped flap and the later step", "[viewer]") {
  auto s = load_flap();
  const ViewFrame f = frame_of(*s, 3.0);
  CHECK(f.hud.time == Approx(3.0).margin(1e-3));
  REQUIRE(f.snapshot.instruments.size() == 1);
  CHECK(f.snapshot.instruments[0].jaw_closed);  // the expert closes the jaws at 2.6 s
  CHECK(f.snapshot.instruments[0].grasped_count > 0);
  CHECK(f.hud.step_name == "retract");
  ViewOptions o = small();
  o.strain_overlay = true;
  o.strain_full_red = 0.05;  // make the grasped, stretched sheet show red
  SceneRenderer r(o);
  r.render(f);
  const Image img = r.capture();
  CHECK(background_fraction(img, 0, 0, img.width, img.height) < 0.95);
  CHECK(r.hud_text().find("Fold the flap back") != std::string::npos);
}

TEST_CASE("a session that ends before --at shows the score card", "[viewer]") {
  auto s = load_flap();
  auto r = frame_at(*s, "scripted:expert", 1000.0);
  REQUIRE(r.ok());
  CHECK(r->ended_early);
  CHECK(r->frame.hud.finished);
  REQUIRE_FALSE(r->frame.hud.score_card.empty());
  CHECK(r->frame.hud.score_card.front().find("SCORE") != std::string::npos);
  SceneRenderer ren(small());
  ren.render(r->frame);
  CHECK(ren.hud_text().find("SCORE") != std::string::npos);
}

TEST_CASE("the HUD picks its messages by kind, never by their text", "[viewer][hud]") {
  auto s = load_flap();
  SessionHud hud(*s);
  // texts that once decided what a line was (a progress prefix, a banner, "' started") no longer do
  hud.add_message(MessageKind::kBanner, "scenario 'flap_retraction' (Peritoneal flap retraction)");
  hud.add_message(MessageKind::kProgress, "  ... t =    2.0 s  step 'reach'");
  hud.add_message(MessageKind::kInfo, "no --device given: using scripted:expert");
  hud.add_message(MessageKind::kStepStarted, "[   0.00 s] step 1/5 'reach' started: Bring the grasper");
  hud.add_message(MessageKind::kHint, "  ... a hint that reads like a progress line");
  hud.add_message(MessageKind::kStepFinished, "scenario 'reach' started and completed");
  hud.add_message(MessageKind::kStepSkipped, "[   3.00 s] step 2 'grasp' skipped (optional): time limit");
  hud.add_message(MessageKind::kStepFailed, "[   7.28 s] step 4 'hold' FAILED (critical): torn");
  hud.add_message(MessageKind::kWarning, "warning: 3 samples were dropped by the recorder");
  hud.add_message(MessageKind::kError, "session aborted: device failed");
  hud.add_message(MessageKind::kProcedureEnded, "[   7.28 s] procedure ended: stopped after a critical error");
  hud.add_message(MessageKind::kHint, "");  // empty lines never show
  const std::vector<std::string> want = {
      "  ... a hint that reads like a progress line",
      "scenario 'reach' started and completed",
      "[   3.00 s] step 2 'grasp' skipped (optional): time limit",
      "[   7.28 s] step 4 'hold' FAILED (critical): torn",
      "warning: 3 samples were dropped by the recorder",
      "session aborted: device failed",
      "[   7.28 s] procedure ended: stopped after a critical error"};
  CHECK(hud.messages() == want);
  CHECK_FALSE(SessionHud::shown_on_hud(MessageKind::kStepStarted));
  CHECK(SessionHud::shown_on_hud(MessageKind::kHint));

  // a whole session through the hook: the novice's hint, step results and the end, nothing else
  SessionHud live(*s);
  SessionOptions so;
  so.device = "scripted:novice";
  so.db_path = "none";
  so.progress_interval = 2.0;
  std::vector<std::string> all;
  so.message = [&](MessageKind k, const std::string& t) {
    all.push_back(t);
    live.add_message(k, t);
  };
  auto r = run_session(*s, so);
  REQUIRE(r.ok());
  const std::vector<std::string>& m = live.messages();
  REQUIRE(m.size() == 6);  // hint, 3 completed, the critical failure, the procedure's end
  CHECK(m[0].find("hint: The jaws closed on nothing") != std::string::npos);
  CHECK(m[1].find("step 1 'reach' completed") != std::string::npos);
  CHECK(m[4].find("FAILED (critical)") != std::string::npos);
  CHECK(m[5].find("procedure ended") != std::string::npos);
  for (const std::string& line : m) {
    CHECK(line.find("  ... t = ") != 0);
    CHECK(line.find("' started") == std::string::npos);
    CHECK(line.find("scenario '") != 0);
  }
  CHECK(all.size() > m.size());
}

TEST_CASE("the window opens and shows a scripted session and closing it ends the stored session",
          "[viewer]") {
  auto s = load_flap();
  FrameBuffer buffer;
  ViewerSettings vs;
  vs.view.width = 320;
  vs.view.height = 240;
  ViewerWindow window(buffer, vs);
  window.start();

  const std::filesystem::path db = std::filesystem::path(TROCAR_BINARY_DIR) / "viewer_window_test.db";
  std::error_code ec;
  std::filesystem::remove(db, ec);
  SessionHud hud(*s);
  session::SessionOptions so;
  so.device = "scripted:expert";
  so.db_path = db.string();
  so.progress_interval = 0;
  so.message = [&](session::MessageKind k, const std::string& l) { hud.add_message(k, l); };
  bool close_sent = false;
  so.on_step = [&](const World& world, const lua::ProcedureRunner& runner) {
    if (window.closed()) return false;
    if (!buffer.has_new()) {
      hud.fill(world, runner, buffer.back());
      buffer.publish();
    }
    // the first frames: wait (wall clock, bounded) until the window shows one
    for (int i = 0; i < 1000 && !window.showing() && !window.closed(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (world.time() >= 1.0 && !close_sent) {  // the "trainee" closes the window after 1 s
      window.simulate_user_close();
      close_sent = true;
    }
    return true;
  };
  auto r = session::run_session(*s, so);
  window.join();
  REQUIRE(r.ok());
  CHECK(window.closed());
  CHECK(window.frames_rendered() > 0);
  CHECK(close_sent);
  CHECK(r->sim_time < 5.0);  // ended by the close, long before the trajectory's 11.3 s
  CHECK(r->outcome != "aborted");
  CHECK(r->session_id > 0);  // stored
  CHECK(std::filesystem::exists(db));
  std::filesystem::remove(db, ec);
}

TEST_CASE("keys pressed in the window move the instrument and Esc closes the window and ends the session",
          "[viewer]") {
  auto s = load_flap();
  const Vec3 start = s->world.instruments.at(0).initial_tip;
  KeyboardMouseDevice keys(start);
  FrameBuffer buffer;
  ViewerSettings vs;
  vs.view.width = 320;
  vs.view.height = 240;
  vs.input = &keys;
  ViewerWindow window(buffer, vs);
  window.start();

  SessionHud hud(*s);
  session::SessionOptions so;
  so.make_device = [&keys]() { return forwarding_device(keys); };
  so.db_path = "none";
  so.progress_interval = 0;
  so.message = [&](session::MessageKind k, const std::string& l) { hud.add_message(k, l); };
  int phase = 0;  // 0: wait for the window, 1: keys sent, 2: moved, Esc sent
  Vec3 cam_up, tip_before, tip_after;
  bool jaw_after = false;
  const double s_key = KeyboardMouseDevice::kKeyStep;
  so.on_step = [&](const World& world, const lua::ProcedureRunner& runner) {
    if (window.closed()) return false;
    if (!buffer.has_new()) {
      hud.fill(world, runner, buffer.back());
      buffer.publish();
    }
    const InstrumentId tool = world.instrument_at(0);
    if (phase == 0) {
      for (int i = 0; i < 1000 && !window.showing(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (!window.showing()) return false;
      RenderSnapshot rs;  // the camera frame the window maps the keys with
      world.fill_render_snapshot(rs);
      REQUIRE(rs.camera.present);
      cam_up = rs.camera.up;
      tip_before = world.instrument_tip(tool);
      for (int i = 0; i < 4; ++i) window.inject_key("w");
      window.inject_key("space");
      // wait (wall clock, bounded) until the render thread has delivered the keys to the device
      for (int i = 0; i < 1000 && !keys.jaw_closed(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      phase = 1;
    } else if (phase == 1 && world.time() >= 0.2) {
      tip_after = world.instrument_tip(tool);
      jaw_after = world.instrument_pose(tool).jaw_closed;
      window.inject_key("Escape");
      phase = 2;
    }
    return true;
  };
  auto r = session::run_session(*s, so);
  window.join();
  REQUIRE(r.ok());
  CHECK(phase == 2);
  CHECK(window.closed());
  CHECK(r->sim_time < 5.0);
  CHECK(jaw_after);
  // the world's instrument is kinematic: its tip follows the device, 4 key steps up in the image
  const Vec3 moved = tip_after - tip_before;
  CHECK(moved.x == Approx(4 * s_key * cam_up.x).margin(1e-4));
  CHECK(moved.y == Approx(4 * s_key * cam_up.y).margin(1e-4));
  CHECK(moved.z == Approx(4 * s_key * cam_up.z).margin(1e-4));
}
