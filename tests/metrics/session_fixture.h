// Records a complete synthetic two-instrument session through the Recorder (as a real session
// would be), finishes and evaluates it. Used by the replay and report tests.
#pragma once

#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "synthetic.h"
#include "trocar/metrics/evaluate.h"
#include "trocar/metrics/recorder.h"

namespace trocar::metrics::test {

inline ScoringRules fixture_rules() {
  ScoringRules r;
  r.metrics = {{"total_time", -1, 4.0, 4.0, 1.0, Direction::LowerIsBetter},
               {"path_length", -1, 0.2, 0.3, 1.0, Direction::LowerIsBetter},
               {"force_peak", -1, 2.5, 2.0, 2.0, Direction::LowerIsBetter},
               {"economy_of_motion", 0, 0.9, 0.5, 1.0, Direction::HigherIsBetter}};
  r.pass_score = 60;
  r.critical = {{"staple_in_danger_zone", "staple in the triangle of doom"}};
  r.fls_cutoff_s = 30;
  r.fls_penalties = {{"tear", "", 2.0}};
  return r;
}

inline MetricSettings fixture_settings() {
  MetricSettings m;
  m.force_threshold = 2.5;
  m.ports = {{0, Vec3{-0.05, 0, 0.15}}, {1, Vec3{0.05, 0, 0.15}}};
  CameraFrustum c;
  c.eye = {0, -0.05, 0.15};
  c.forward = {0, 0.3, -1};
  c.up = {0, 1, 0};
  m.camera = c;
  return m;
}

struct FixtureSession {
  std::int64_t id = 0;
  std::vector<ToolSample> samples;  // exactly what was pushed
  std::vector<StoredEvent> events;
  std::vector<StepResult> steps;
  double duration_s = 0;
};

/// `sloppiness` >= 1 scales path wiggle and force: 1 = a clean run, 3 = a poor one.
inline FixtureSession record_fixture_session(const std::string& db, const std::string& trainee, double sloppiness,
                                             bool critical = false, const ScoringRules& rules = fixture_rules()) {
  FixtureSession f;
  SessionDef def;
  def.trainee = trainee;
  def.scenario = "tapp_inguinal";
  def.scenario_version = "0.1";
  def.scenario_hash = "f00d";
  def.device = "synthetic";
  def.instruments = {"left grasper", "right scissors"};
  def.scoring_rules_json = to_json(rules).dump();
  def.metric_settings_json = to_json(fixture_settings()).dump();
  auto rec = Recorder::start(db, def);
  if (!rec) return f;
  Recorder& r = **rec;
  f.id = r.session_id();
  const double T = 2.0 + sloppiness;  // s
  const int n = static_cast<int>(std::lround(T * 1000));
  for (int i = 0; i <= n; ++i) {
    const double t = 0.001 * i;
    for (int k = 0; k < 2; ++k) {
      const double side = k == 0 ? -1.0 : 1.0;
      ToolSample s;
      s.t = t;
      s.instrument = static_cast<std::uint8_t>(k);
      const double reach = min_jerk((t - 0.5) / (T - 1.0));
      const double wiggle = 0.004 * (sloppiness - 1.0) * std::sin(2 * kPi * 3 * t);
      s.pos[0] = static_cast<float>(side * 0.03 + 0.02 * reach);
      s.pos[1] = static_cast<float>(0.06 * reach + wiggle);
      s.pos[2] = static_cast<float>(0.05 - 0.01 * reach);
      const double th = 0.3 * reach * side;
      s.quat[0] = static_cast<float>(std::cos(th / 2));
      s.quat[1] = static_cast<float>(std::sin(th / 2));
      const double pulse = std::exp(-std::pow((t - 0.6 * T) / 0.2, 2));
      s.force[2] = static_cast<float>(1.5 * sloppiness * pulse * (k == 0 ? 1.0 : 0.5));
      s.jaw = static_cast<float>(k == 0 ? 0.4 * reach : 0.0);
      r.push_sample(s);
      f.samples.push_back(s);
    }
    if (i == n / 3) {
      r.push_event(make_event(t, "grasp", R"({"instrument":0,"tissue":"peritoneum"})"));
      f.events.push_back({t, "grasp", R"({"instrument":0,"tissue":"peritoneum"})"});
    }
    if (sloppiness > 2 && i == n / 2) {
      r.push_event(make_event(t, "tear", R"({"tissue":"peritoneum","strain":0.61})"));
      f.events.push_back({t, "tear", R"({"tissue":"peritoneum","strain":0.61})"});
    }
    if (critical && i == 2 * n / 3) {
      r.push_event(make_event(t, "staple_in_danger_zone", R"({"zone":"triangle_of_doom"})"));
      f.events.push_back({t, "staple_in_danger_zone", R"({"zone":"triangle_of_doom"})"});
    }
  }
  f.steps = {{"expose", 0.0, 0.4 * T, true, 1}, {"dissect", 0.4 * T, T, true, 2}};
  for (const auto& s : f.steps) r.add_step_result(s);
  r.add_scenario_metric("mesh_overlap", 0.031, "m");
  f.duration_s = 0.001 * n;
  if (!r.finish("completed", f.duration_s).ok()) f.id = 0;
  rec->reset();
  auto store = Store::open(db);
  if (!store || !evaluate_session(*store, f.id).ok()) f.id = 0;
  return f;
}

}  // namespace trocar::metrics::test
