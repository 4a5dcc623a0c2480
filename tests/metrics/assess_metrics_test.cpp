// Issue [assess]: the metric definitions fixed at the shipped settings, each against a trajectory
// with a known answer, and the scoring rules that make a stored "passed" mean the task was done
// safely (completion gate, no time credit, limits, growing penalties, cohort z-scores).
#include <catch2/catch.hpp>

#include <cmath>

#include "synthetic.h"
#include "trocar/metrics/metrics.h"
#include "trocar/metrics/scoring.h"

using namespace trocar;
using namespace trocar::metrics;
using namespace trocar::metrics::test;

namespace {

const double kMinJerkLdlj = -std::log(720.0 / (1.875 * 1.875));  // -ln(204.8) = -5.32

// one minimum-jerk reach of D over T starting at t0
Vec3 reach(double t, double t0, double T, double D) { return {D * min_jerk((t - t0) / T), 0, 0}; }

}  // namespace

TEST_CASE("LDLJ over the task phase: a reach is -ln(204.8) whatever its speed", "[metrics][assess][smoothness]") {
  const MetricSettings m;  // shipped settings: 0.01 m/s movement threshold, 10 ms resampling
  // 0.1 m in 1 s and the same reach slowed to 3 s, with rest before and after
  const auto fast = sample_path([](double t) { return reach(t, 1.0, 1.0, 0.1); }, 3.0, 1000.0);
  const auto slow = sample_path([](double t) { return reach(t, 1.0, 3.0, 0.1); }, 5.0, 1000.0);
  const double a = smoothness(fast, m), b = smoothness(slow, m);
  // the phase runs to where the tip is at rest, so little of the reach is trimmed
  CHECK(a == Approx(kMinJerkLdlj).margin(0.15));
  CHECK(b == Approx(kMinJerkLdlj).margin(0.15));
  // slowing the same path does not make it read smoother (dimensionless: time-scale invariant)
  CHECK(std::fabs(a - b) < 0.15);
}

TEST_CASE("LDLJ: a 55 ms fragment after the release cannot lift the score", "[metrics][assess][smoothness]") {
  const MetricSettings m;
  // the reach, then 1 s later a 2 mm twitch of 90 ms (the jaws opening): the old mean over
  // speed-threshold movements scored that fragment +2.6..+6.2 and lifted the session's value
  auto f = [](double t) {
    Vec3 p = reach(t, 1.0, 1.0, 0.1);
    if (t > 3.0) p.y = 0.002 * min_jerk((t - 3.0) / 0.09);
    return p;
  };
  const auto s = sample_path(f, 4.0, 1000.0);
  const auto mv = movements(s, m);
  REQUIRE(mv.size() == 2);  // the fragment is detected as a movement of its own
  const double whole = smoothness(s, m);
  CHECK(whole < kMinJerkLdlj);  // a pause and a twitch make the task less smooth, not more
  CHECK(whole < 0.0);
  const auto phase = task_phase(s, m);
  CHECK(phase.first <= mv.front().first);
  CHECK(phase.first > mv.front().first - 0.5);
  CHECK(phase.second >= mv.back().second);
  CHECK(phase.second < mv.back().second + 0.5);
}

TEST_CASE("mean speed divides by the time moving, not by the session", "[metrics][assess][motion]") {
  const MetricSettings m;
  // 3 s at rest, 0.2 m at a constant 0.1 m/s, 3 s at rest
  auto f = [](double t) { return Vec3{0.1 * std::clamp(t - 3.0, 0.0, 2.0), 0, 0}; };
  const auto s = sample_path(f, 8.0, 1000.0);
  CHECK(mean_speed(s, m) == Approx(0.1).epsilon(0.005));
  CHECK(path_length(s) / 8.0 == Approx(0.025).epsilon(0.005));  // what the old definition read
  // without movement there is no speed
  const auto still = sample_path([](double) { return Vec3{}; }, 2.0, 1000.0);
  CHECK(mean_speed(still, m) == 0.0);
}

TEST_CASE("time out of view uses the view direction given (the scope's tilted one)", "[metrics][assess][view]") {
  // a 30 degree scope at the origin whose axis points along -z; its view direction tilts 30 degrees
  // towards +y. A tip 0.1 m away along the view direction is in view; with the axis as the view
  // direction and a 20 degree field of view it would be out of view.
  CameraFrustum axis_cam;
  axis_cam.eye = {0, 0, 0};
  axis_cam.forward = {0, 0, -1};
  axis_cam.vertical_fov = 20.0 * kPi / 180.0;
  CameraFrustum view_cam = axis_cam;
  const double a = 30.0 * kPi / 180.0;
  view_cam.forward = {0, std::sin(a), -std::cos(a)};
  const Vec3 tip{0, 0.1 * std::sin(a), -0.1 * std::cos(a)};
  CHECK(in_view(view_cam, tip));
  CHECK_FALSE(in_view(axis_cam, tip));
  const auto s = sample_path([&](double) { return tip; }, 2.0, 100.0);
  CHECK(time_out_of_view(s, view_cam) == 0.0);
  CHECK(time_out_of_view(s, axis_cam) == Approx(2.0).margin(0.011));
}

TEST_CASE("tissue force and device force are separate metrics", "[metrics][assess][force]") {
  // the tissue pushes 4 N for 1 s; the device's safety stages clamp what is sent to 3 N
  auto s = sample_path([](double) { return Vec3{}; }, 2.0, 1000.0);
  for (auto& x : s) {
    const float f = x.t < 1.0 ? 4.0f : 0.0f;
    x.force[2] = f;                         // tissue
    x.device_force[2] = std::min(f, 3.0f);  // sent to the device
  }
  const MetricSettings m;
  CHECK(force_stats(s, m, ForceKind::Tissue).peak == Approx(4.0));
  CHECK(force_stats(s, m, ForceKind::Device).peak == Approx(3.0));
  SessionData d;
  d.duration_s = 2.0;
  d.instrument_count = 1;
  d.samples = s;
  const auto v = compute_metrics(d, m);
  CHECK(find_metric(v, "force_peak", 0)->value == Approx(4.0));          // tissue
  CHECK(find_metric(v, "device_force_peak", 0)->value == Approx(3.0));   // sent to the device
  CHECK(find_metric(v, "time_above_force_threshold", 0)->value == Approx(1.0).margin(0.002));
}

TEST_CASE("scoring: unfinished sessions never pass and earn no time credit", "[metrics][assess][scoring]") {
  ScoringRules r;
  r.metrics.push_back({"total_time", -1, 12, 25, 1, Direction::LowerIsBetter});
  r.metrics.push_back({"force_peak", -1, 1.5, 2, 1, Direction::LowerIsBetter});
  std::vector<MetricValue> v{{"total_time", -1, 3.0, "s"}, {"force_peak", -1, 0.0, "N"}};
  const ScoreResult done = score_session(r, v, {}, 3.0, "completed");
  CHECK(done.passed);
  CHECK(done.score == 100.0);
  for (const char* outcome : {"failed", "aborted", "running"}) {
    const ScoreResult s = score_session(r, v, {}, 3.0, outcome, 0.4);
    CHECK_FALSE(s.passed);
    CHECK_FALSE(s.completed);
    CHECK(s.per_metric[0].no_time_credit);
    CHECK(s.per_metric[0].score == 0.0);
    CHECK(s.score == Approx(0.4 * 50.0));  // (0 + 100) / 2, times the progress
  }
  // does nothing at all: progress 0 scores 0
  CHECK(score_session(r, v, {}, 0.0, "failed", 0.0).score == 0.0);
}

TEST_CASE("scoring: penalties past the benchmark keep growing, limits can be critical", "[metrics][assess][scoring]") {
  MetricRule force{"force_peak", -1, 1.5, 2.0, 1, Direction::LowerIsBetter};
  CHECK(score_metric(force, 3.5) == 0.0);
  CHECK(score_metric(force, 7.5) == 0.0);  // bounded: a yank at 7.5 N costs no more than 3.5 N
  force.growing = true;
  CHECK(score_metric(force, 3.5) == Approx(0.0));
  CHECK(score_metric(force, 7.5) == Approx(-200.0));
  ScoringRules r;
  r.metrics.push_back(force);
  r.metrics.push_back({"path_length", -1, 0.2, 0.2, 1, Direction::LowerIsBetter});
  std::vector<MetricValue> v{{"force_peak", -1, 7.5, "N"}, {"path_length", -1, 0.1, "m"}};
  const ScoreResult s = score_session(r, v, {}, 10.0);
  CHECK(s.score == 0.0);  // (-200 + 100) / 2, clamped at 0
  CHECK_FALSE(s.passed);
  // a limit declared critical fails a session that scores well otherwise
  MetricRule pen{"penetration_max.wall", -1, 0.004, 0.004, 0.1, Direction::LowerIsBetter};
  pen.limit = 0.009;
  pen.critical = true;
  pen.description = "pushed 9 mm into the wall";
  ScoringRules r2;
  r2.metrics.push_back(pen);
  r2.metrics.push_back({"path_length", -1, 0.2, 0.2, 10, Direction::LowerIsBetter});
  const ScoreResult c = score_session(r2, {{"penetration_max.wall", -1, 0.013, "m"}, {"path_length", -1, 0.1, "m"}}, {}, 10.0);
  CHECK(c.score > 70.0);
  CHECK(c.critical_failure);
  CHECK(c.critical_reason.find("pushed 9 mm") != std::string::npos);
  CHECK_FALSE(c.passed);
  // rules JSON keeps the new fields
  auto back = rules_from_json(to_json(r2));
  REQUIRE(back.ok());
  REQUIRE(back->metrics[0].limit);
  CHECK(*back->metrics[0].limit == 0.009);
  CHECK(back->metrics[0].critical);
}

TEST_CASE("scoring: a cohort rule scores by z against the expert median and spread", "[metrics][assess][scoring]") {
  MetricRule t{"total_time", -1, 10.0, 6.0, 1, Direction::LowerIsBetter};
  t.spread = 1.0;  // expert median 10 s, robust SD 1 s; expert band 2 spreads, 0 at 6 spreads beyond
  CHECK(score_metric(t, 9.0) == 100.0);
  CHECK(score_metric(t, 12.0) == 100.0);           // z = 2: still expert level
  CHECK(score_metric(t, 15.0) == Approx(50.0));    // z = 5: 3 of 6 spreads beyond the band
  CHECK(score_metric(t, 18.0) == 0.0);             // z = 8
  CHECK(rule_z(t, 15.0) == Approx(5.0));
  MetricRule sm{"smoothness_ldlj", -1, -20.0, 6.0, 1, Direction::HigherIsBetter};
  sm.spread = 1.0;
  CHECK(rule_z(sm, -25.0) == Approx(5.0));  // lower than the median is worse for higher-is-better
  const ScoreResult s = score_session({{t}, 70.0, {}, 0, 0, {}}, {{"total_time", -1, 15.0, "s"}}, {}, 15.0);
  REQUIRE(s.per_metric[0].z);
  CHECK(*s.per_metric[0].z == Approx(5.0));
}
