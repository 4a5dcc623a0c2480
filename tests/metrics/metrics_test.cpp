// Metric definitions against synthetic trajectories whose answers are known in closed form.
#include <catch2/catch.hpp>

#include <cmath>

#include "synthetic.h"
#include "trocar/metrics/metrics.h"

using namespace trocar;
using namespace trocar::metrics;
using namespace trocar::metrics::test;

namespace {

// two minimum-jerk reaches of D = 0.1 m lasting 1 s (x on [1,2], then y on [4,5]), rest elsewhere, T = 6 s
Vec3 two_reaches(double t) {
  const double D = 0.1;
  return {D * min_jerk(t - 1.0), D * min_jerk(t - 4.0), 0.0};
}

// the tau at which a minimum-jerk reach of D/T = 0.1 m/s reaches speed v (rising side), by bisection
double tau_at_speed(double v) {
  double lo = 0.0, hi = 0.5;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double speed = 0.1 * 30.0 * mid * mid * (1 - mid) * (1 - mid);
    (speed < v ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

TEST_CASE("path length of a sampled circle is its circumference", "[metrics][motion]") {
  const double r = 0.05;
  const auto s = sample_path([&](double t) { return Vec3{r * std::cos(kPi * t), r * std::sin(kPi * t), 0.1}; }, 2.0, 1000.0);
  // chord error is (dtheta^2 / 24) relative = 4e-7 at 1 kHz; float32 positions add ~1e-8 m per step
  CHECK(path_length(s) == Approx(2 * kPi * r).epsilon(1e-5));
  CHECK(mean_speed(s, MetricSettings{}) == Approx(kPi * r).epsilon(1e-5));  // always moving
}

TEST_CASE("angular path of a constant-rate rotation is rate times time, for q and -q", "[metrics][motion]") {
  auto s = sample_path([](double) { return Vec3{}; }, 3.0, 1000.0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double th = 1.0 * s[i].t;  // 1 rad/s about z
    const double sign = (i % 7 == 3) ? -1.0 : 1.0;  // -q is the same rotation
    s[i].quat[0] = static_cast<float>(sign * std::cos(th / 2));
    s[i].quat[3] = static_cast<float>(sign * std::sin(th / 2));
  }
  CHECK(angular_path(s) == Approx(3.0).epsilon(1e-4));
}

TEST_CASE("movements, idle time and speed of two minimum-jerk reaches", "[metrics][motion]") {
  const auto s = sample_path(two_reaches, 6.0, 1000.0);
  MetricSettings m;
  const auto mv = movements(s, m);
  REQUIRE(mv.size() == 2);
  // a reach is "moving" while its speed exceeds 0.01 m/s: between tau* and 1 - tau*
  const double tm = tau_at_speed(m.move_speed);
  CHECK(mv[0].first == Approx(1.0 + tm).margin(0.002));
  CHECK(mv[0].second == Approx(2.0 - tm).margin(0.002));
  CHECK(mv[1].first == Approx(4.0 + tm).margin(0.002));
  // idle: speed below 0.005 m/s: T - 2 * (1 - 2 tau_idle); four boundaries of one sample each
  const double ti = tau_at_speed(m.idle_speed);
  CHECK(idle_time(s, m) == Approx(4.0 + 4.0 * ti).margin(0.005));
  CHECK(path_length(s) == Approx(0.2).epsilon(1e-5));
  // mean speed while moving: the path inside the movements over their duration (the idle 4 s do not
  // dilute it); the tails below 0.01 m/s hold a negligible part of the path
  CHECK(mean_speed(s, m) == Approx(0.2 / (2.0 * (1.0 - 2.0 * tm))).epsilon(0.01));

  SECTION("a pause shorter than the merge gap does not split a movement") {
    auto f = [](double t) { return Vec3{0.05 * min_jerk(t) + 0.05 * min_jerk(t - 1.05), 0, 0}; };
    const auto s2 = sample_path(f, 2.5, 1000.0);
    MetricSettings merged;
    merged.move_merge_gap = 0.3;
    CHECK(movements(s2, merged).size() == 1);
    MetricSettings split;
    split.move_merge_gap = 0.01;
    CHECK(movements(s2, split).size() == 2);
  }
}

TEST_CASE("log dimensionless jerk of a minimum-jerk reach matches the closed form", "[metrics][smoothness]") {
  // x = D(10 s^3 - 15 s^4 + 6 s^5): v_peak = 1.875 D/T and integral |jerk|^2 = 720 D^2 / T^5,
  // so LDLJ = -ln(T^3 / v_peak^2 * 720 D^2 / T^5) = -ln(720 / 1.875^2) = -ln(204.8)
  const double expected = -std::log(720.0 / (1.875 * 1.875));
  const auto s = sample_path(two_reaches, 6.0, 1000.0);
  MetricSettings m;
  CHECK(log_dimensionless_jerk(s, 1.0, 2.0, m) == Approx(expected).epsilon(0.01));
  // over the task phase: with a near-zero onset threshold the phase of a single reach is the
  // reach itself, so the same answer
  MetricSettings fine;
  fine.move_speed = 1e-4;
  const auto one = sample_path([](double t) { return Vec3{0.1 * min_jerk(t - 1.0), 0, 0}; }, 3.0, 1000.0);
  CHECK(smoothness(one, fine) == Approx(expected).epsilon(0.02));
  // a reach with a superposed 4 Hz tremor of 2 mm is less smooth (more negative)
  auto tremor = sample_path([](double t) {
    Vec3 p = two_reaches(t);
    if (t > 1 && t < 2) p.z = 0.002 * std::sin(2 * kPi * 4 * (t - 1));
    return p;
  }, 6.0, 1000.0);
  CHECK(log_dimensionless_jerk(tremor, 1.0, 2.0, m) < expected - 1.0);
}

TEST_CASE("economy of motion: 1 on a straight reach, 2/pi on a semicircle", "[metrics][motion]") {
  MetricSettings m;
  const auto straight = sample_path([](double t) { return Vec3{0.1 * min_jerk(t), 0, 0}; }, 1.0, 1000.0);
  CHECK(economy_of_motion(straight, m) == Approx(1.0).epsilon(1e-5));
  const double r = 0.04;
  const auto semi = sample_path([&](double t) { return Vec3{r * std::cos(kPi * t), r * std::sin(kPi * t), 0}; }, 1.0, 1000.0);
  CHECK(economy_of_motion(semi, m) == Approx(2.0 / kPi).epsilon(1e-5));
  // with a reference path from the scenario (an expert's 0.1 m), 0.1 / (pi r)
  m.reference_path_length = 0.1;
  CHECK(economy_of_motion(semi, m) == Approx(std::min(1.0, 0.1 / (kPi * r))).epsilon(1e-5));
}

TEST_CASE("insertion depth along the shaft through the port", "[metrics][motion]") {
  const Vec3 port{0.01, 0.02, 0.2};
  const Vec3 dir{0, 0.6, -0.8};  // unit
  // depth goes linearly 0.02 -> 0.12 m over 1 s: max 0.12, time-mean 0.07
  const auto s = sample_path([&](double t) { return port + dir * (0.02 + 0.1 * t); }, 1.0, 1000.0);
  const auto d = insertion_depth(s, port);
  CHECK(d.first == Approx(0.12).epsilon(1e-5));
  CHECK(d.second == Approx(0.07).epsilon(1e-3));
}

TEST_CASE("time out of view of a tip crossing the camera's field", "[metrics][view]") {
  CameraFrustum cam;
  cam.eye = {0, 0, 0.1};
  cam.forward = {0, 0, -1};
  cam.up = {0, 1, 0};
  cam.vertical_fov = 2 * std::atan(0.5);  // half-height = depth / 2
  cam.aspect = 1.0;
  cam.near_m = 0.01;
  cam.far_m = 0.5;
  // at depth 0.1 m the view is |x| <= 0.05 m; the tip crosses x = -0.2 .. 0.2 m in 4 s
  const auto s = sample_path([](double t) { return Vec3{-0.2 + 0.1 * t, 0, 0}; }, 4.0, 1000.0);
  CHECK(time_out_of_view(s, cam) == Approx(4.0 - 1.0).margin(0.002));
  CHECK(in_view(cam, {0, 0, 0}));
  CHECK_FALSE(in_view(cam, {0, 0, 0.2}));  // behind the camera
  CHECK_FALSE(in_view(cam, {0, 0.06, 0}));
}

TEST_CASE("force metrics of a triangular force pulse", "[metrics][force]") {
  // |F| rises 0 -> 4 N over 1 s and falls back over 1 s
  auto s = sample_path([](double) { return Vec3{}; }, 2.0, 1000.0);
  for (auto& x : s) x.force[2] = static_cast<float>(x.t <= 1 ? 4 * x.t : 4 * (2 - x.t));
  MetricSettings m;
  m.force_threshold = 2.5;
  const ForceStats f = force_stats(s, m);
  CHECK(f.peak == Approx(4.0).epsilon(1e-6));
  CHECK(f.rms == Approx(4.0 / std::sqrt(3.0)).epsilon(2e-3));
  // the mean over |F| > 0.01 N leaves out the 2.5 ms at either end where the pulse is below that
  const double t_zero = 0.01 / 4.0;
  CHECK(f.mean_nonzero == Approx((4.0 - 4.0 * t_zero * t_zero) / (2.0 - 2 * t_zero)).epsilon(1e-3));
  // above 2.5 N for 2 * (1 - 2.5/4) s; the excess is a triangle of base 0.75 s and height 1.5 N
  CHECK(f.time_above == Approx(0.75).margin(0.002));
  CHECK(f.impulse_above == Approx(0.5 * 0.75 * 1.5).epsilon(5e-3));
}

TEST_CASE("compute_metrics lists per-instrument and session-wide values", "[metrics]") {
  SessionData d;
  d.duration_s = 6.0;
  d.instrument_count = 2;
  auto a = sample_path(two_reaches, 6.0, 1000.0, 0);
  auto b = sample_path([](double t) { return Vec3{0.01 * t, 0, 0}; }, 6.0, 1000.0, 1);
  for (auto& x : b) x.force[0] = 3.0f;
  d.samples = a;
  d.samples.insert(d.samples.end(), b.begin(), b.end());
  d.events = {{1.0, "tear", "{}"}, {2.0, "grasp", "{}"}, {3.0, "tear", "{}"}};
  d.steps = {{"expose", 0.5, 2.5, true, 0}};
  MetricSettings m;
  m.ports = {{0, Vec3{0, 0, 0.1}}};
  const auto v = compute_metrics(d, m);
  REQUIRE(find_metric(v, "total_time"));
  CHECK(find_metric(v, "total_time")->value == 6.0);
  REQUIRE(find_metric(v, "step_time.expose"));
  CHECK(find_metric(v, "step_time.expose")->value == Approx(2.0));
  CHECK(find_metric(v, "path_length", 0)->value == Approx(0.2).epsilon(1e-5));
  CHECK(find_metric(v, "path_length", 1)->value == Approx(0.06).epsilon(1e-5));
  CHECK(find_metric(v, "path_length")->value == Approx(0.26).epsilon(1e-5));
  CHECK(find_metric(v, "movements", 0)->value == 2);
  CHECK(find_metric(v, "force_peak")->value == Approx(3.0));
  CHECK(find_metric(v, "time_above_force_threshold", 1)->value == Approx(6.0).margin(1e-9));
  CHECK(find_metric(v, "tissue_damage_events")->value == 2);
  CHECK(find_metric(v, "insertion_depth_max", 0) != nullptr);
  CHECK(find_metric(v, "insertion_depth_max", 1) == nullptr);  // no port for instrument 1
  CHECK(find_metric(v, "time_out_of_view", 0) == nullptr);     // no camera declared
  CHECK(find_metric(v, "path_length", 0)->unit == "m");
}

TEST_CASE("metric settings survive a JSON round trip", "[metrics]") {
  MetricSettings m;
  m.force_threshold = 1.25;
  m.move_speed = 0.02;
  m.ports = {{1, Vec3{0.1, 0.2, 0.3}}};
  CameraFrustum c;
  c.eye = {0, 0, 0.2};
  c.vertical_fov = 0.9;
  m.camera = c;
  auto text = to_json(m).dump();
  auto parsed = json::parse(text);
  REQUIRE(parsed.ok());
  auto back = settings_from_json(*parsed);
  REQUIRE(back.ok());
  CHECK(back->force_threshold == 1.25);
  CHECK(back->move_speed == 0.02);
  REQUIRE(back->ports.size() == 1);
  CHECK(back->ports[0].instrument == 1);
  CHECK(back->ports[0].position.z == 0.3);
  REQUIRE(back->camera);
  CHECK(back->camera->eye.z == 0.2);
  CHECK(back->camera->vertical_fov == 0.9);
}
