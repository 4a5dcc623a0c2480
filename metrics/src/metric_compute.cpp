// compute_metrics: every built-in metric of a session in a fixed order, and MetricSettings <-> JSON.
#include <algorithm>
#include <cmath>

#include "trocar/metrics/metrics.h"

namespace trocar::metrics {

namespace {

void add(std::vector<MetricValue>& out, std::string name, int instrument, double value, std::string unit) {
  MetricValue m;
  m.name = std::move(name);
  m.instrument = instrument;
  m.value = value;
  m.unit = std::move(unit);
  out.push_back(std::move(m));
}

json::Value vec_json(const Vec3& v) {
  json::Value a = json::Value::array();
  a.push(v.x);
  a.push(v.y);
  a.push(v.z);
  return a;
}

Vec3 json_vec(const json::Value& v, const Vec3& fallback) {
  if (!v.is_array() || v.items().size() != 3) return fallback;
  return {v.items()[0].as_number(), v.items()[1].as_number(), v.items()[2].as_number()};
}

}  // namespace

const MetricValue* find_metric(const std::vector<MetricValue>& values, const std::string& name, int instrument) {
  for (const auto& m : values)
    if (m.name == name && m.instrument == instrument) return &m;
  return nullptr;
}

std::vector<MetricValue> compute_metrics(const SessionData& data, const MetricSettings& m) {
  std::vector<MetricValue> out;
  add(out, "total_time", -1, data.duration_s, "s");
  for (const auto& st : data.steps) add(out, "step_time." + st.name, -1, st.t_end - st.t_start, "s");

  double sum_path = 0, sum_angle = 0, sum_moves = 0, sum_idle = 0, peak = 0, out_of_view = 0;
  double sum_time_above = 0, sum_impulse = 0;
  for (int i = 0; i < data.instrument_count; ++i) {
    const auto s = instrument_samples(data.samples, i);
    const double L = path_length(s);
    // angular path: the rotation of the recorded orientation (the device's: roll, wrist) plus,
    // with a port, the swing of the shaft about it (the angle between successive port-to-tip
    // directions), so a scripted or 3-DOF device that reports no rotation still has one
    double A = angular_path(s);
    for (const auto& port : m.ports)
      if (port.instrument == i) A += shaft_swing(s, port.position);
    const double moves = static_cast<double>(movements(s, m).size());
    const double idle = idle_time(s, m);
    add(out, "path_length", i, L, "m");
    add(out, "angular_path", i, A, "rad");
    add(out, "movements", i, moves, "count");
    add(out, "economy_of_motion", i, economy_of_motion(s, m), "1");
    add(out, "idle_time", i, idle, "s");
    add(out, "mean_speed", i, mean_speed(s, m), "m/s");
    add(out, "smoothness_ldlj", i, smoothness(s, m), "1");
    for (const auto& port : m.ports) {
      if (port.instrument != i) continue;
      const auto depth = insertion_depth(s, port.position);
      add(out, "insertion_depth_max", i, depth.first, "m");
      add(out, "insertion_depth_mean", i, depth.second, "m");
    }
    if (m.camera) {
      const double t = time_out_of_view(s, *m.camera);
      add(out, "time_out_of_view", i, t, "s");
      out_of_view += t;
    }
    const ForceStats f = force_stats(s, m);
    add(out, "force_peak", i, f.peak, "N");
    add(out, "force_rms", i, f.rms, "N");
    add(out, "force_mean_nonzero", i, f.mean_nonzero, "N");
    add(out, "time_above_force_threshold", i, f.time_above, "s");
    add(out, "impulse_above_force_threshold", i, f.impulse_above, "N*s");
    const ForceStats fd = force_stats(s, m, ForceKind::Device);
    add(out, "device_force_peak", i, fd.peak, "N");
    add(out, "device_force_rms", i, fd.rms, "N");
    sum_path += L;
    sum_angle += A;
    sum_moves += moves;
    sum_idle += idle;
    peak = std::max(peak, f.peak);
    sum_time_above += f.time_above;
    sum_impulse += f.impulse_above;
  }
  // session-wide values (instrument -1): sums over instruments, the peak over instruments
  add(out, "path_length", -1, sum_path, "m");
  add(out, "angular_path", -1, sum_angle, "rad");
  add(out, "movements", -1, sum_moves, "count");
  add(out, "idle_time", -1, sum_idle, "s");
  if (m.camera) add(out, "time_out_of_view", -1, out_of_view, "s");
  add(out, "force_peak", -1, peak, "N");
  add(out, "time_above_force_threshold", -1, sum_time_above, "s");
  add(out, "impulse_above_force_threshold", -1, sum_impulse, "N*s");
  add(out, "tissue_damage_events", -1, count_events(data.events, m.damage_event_type), "count");
  return out;
}

json::Value to_json(const MetricSettings& s) {
  json::Value v = json::Value::object();
  v.set("move_speed", s.move_speed);
  v.set("move_merge_gap", s.move_merge_gap);
  v.set("move_min_duration", s.move_min_duration);
  v.set("idle_speed", s.idle_speed);
  v.set("idle_min_duration", s.idle_min_duration);
  v.set("force_threshold", s.force_threshold);
  v.set("nonzero_force", s.nonzero_force);
  v.set("smoothness_bin", s.smoothness_bin);
  v.set("reference_path_length", s.reference_path_length);
  v.set("damage_event_type", s.damage_event_type);
  json::Value ports = json::Value::array();
  for (const auto& p : s.ports) {
    json::Value o = json::Value::object();
    o.set("instrument", p.instrument);
    o.set("position", vec_json(p.position));
    ports.push(o);
  }
  v.set("ports", ports);
  if (s.camera) {
    json::Value c = json::Value::object();
    c.set("eye", vec_json(s.camera->eye));
    c.set("forward", vec_json(s.camera->forward));
    c.set("up", vec_json(s.camera->up));
    c.set("vertical_fov", s.camera->vertical_fov);
    c.set("aspect", s.camera->aspect);
    c.set("near", s.camera->near_m);
    c.set("far", s.camera->far_m);
    v.set("camera", c);
  }
  return v;
}

Result<MetricSettings> settings_from_json(const json::Value& v) {
  MetricSettings s;
  if (v.is_null()) return s;
  if (!v.is_object()) return make_error("metric settings", "must be a JSON object");
  auto num = [&](const char* key, double& field) {
    if (v[key].is_number()) field = v[key].as_number();
  };
  num("move_speed", s.move_speed);
  num("move_merge_gap", s.move_merge_gap);
  num("move_min_duration", s.move_min_duration);
  num("idle_speed", s.idle_speed);
  num("idle_min_duration", s.idle_min_duration);
  num("force_threshold", s.force_threshold);
  num("nonzero_force", s.nonzero_force);
  num("smoothness_bin", s.smoothness_bin);
  num("reference_path_length", s.reference_path_length);
  if (v["damage_event_type"].is_string()) s.damage_event_type = v["damage_event_type"].as_string();
  for (const auto& p : v["ports"].items()) {
    Port port;
    port.instrument = p["instrument"].as_int(-1, -1, 255);
    port.position = json_vec(p["position"], {});
    s.ports.push_back(port);
  }
  if (v["camera"].is_object()) {
    const auto& c = v["camera"];
    CameraFrustum cam;
    cam.eye = json_vec(c["eye"], cam.eye);
    cam.forward = json_vec(c["forward"], cam.forward);
    cam.up = json_vec(c["up"], cam.up);
    cam.vertical_fov = c["vertical_fov"].as_number(cam.vertical_fov);
    cam.aspect = c["aspect"].as_number(cam.aspect);
    cam.near_m = c["near"].as_number(cam.near_m);
    cam.far_m = c["far"].as_number(cam.far_m);
    s.camera = cam;
  }
  return s;
}

}  // namespace trocar::metrics
