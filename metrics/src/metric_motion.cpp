// Motion metrics of one instrument: path length, angular path, speed, movements, idle time,
// economy of motion, insertion depth (definitions in metrics.h and docs/metrics.md).
#include <algorithm>
#include <cmath>

#include "trocar/metrics/metrics.h"

namespace trocar::metrics {

std::vector<ToolSample> instrument_samples(const std::vector<ToolSample>& all, int instrument) {
  std::vector<ToolSample> out;
  for (const auto& s : all)
    if (s.instrument == instrument) out.push_back(s);
  return out;
}

double path_length(std::span<const ToolSample> s) {
  double L = 0.0;
  for (std::size_t i = 1; i < s.size(); ++i) L += norm(to_vec3(s[i].pos) - to_vec3(s[i - 1].pos));
  return L;
}

double angular_path(std::span<const ToolSample> s) {
  double a = 0.0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const float* p = s[i - 1].quat;
    const float* q = s[i].quat;
    const double np = std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2] + double(p[3]) * p[3]);
    const double nq = std::sqrt(double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2] + double(q[3]) * q[3]);
    if (np == 0 || nq == 0) continue;
    double d = (double(p[0]) * q[0] + double(p[1]) * q[1] + double(p[2]) * q[2] + double(p[3]) * q[3]) / (np * nq);
    d = std::min(1.0, std::fabs(d));  // q and -q are the same rotation
    // 2*acos(d) loses precision for tiny steps; 2*atan2(|sin|, cos) does not
    a += 2.0 * std::atan2(std::sqrt(std::max(0.0, 1.0 - d * d)), d);
  }
  return a;
}

double shaft_swing(std::span<const ToolSample> s, const Vec3& port) {
  double a = 0.0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const Vec3 u = to_vec3(s[i - 1].pos) - port, w = to_vec3(s[i].pos) - port;
    const double nu = norm(u), nw = norm(w);
    if (nu <= 0 || nw <= 0) continue;
    a += std::atan2(norm(cross(u, w)), dot(u, w));
  }
  return a;
}

std::vector<double> tip_speed(std::span<const ToolSample> s) {
  std::vector<double> v(s.size(), 0.0);
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    const double dt = s[i + 1].t - s[i].t;
    v[i] = dt > 0 ? norm(to_vec3(s[i + 1].pos) - to_vec3(s[i].pos)) / dt : 0.0;
  }
  if (s.size() >= 2) v.back() = v[s.size() - 2];
  return v;
}

namespace {

// intervals [t_i, t_i+1) of the samples whose speed satisfies `pred`, joined when contiguous
template <typename Pred>
std::vector<std::pair<double, double>> intervals(std::span<const ToolSample> s, const std::vector<double>& v, Pred pred) {
  std::vector<std::pair<double, double>> out;
  bool open = false;
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    if (pred(v[i])) {
      if (open) out.back().second = s[i + 1].t;
      else out.emplace_back(s[i].t, s[i + 1].t);
      open = true;
    } else {
      open = false;
    }
  }
  return out;
}

}  // namespace

std::vector<std::pair<double, double>> movements(std::span<const ToolSample> s, const MetricSettings& m) {
  const auto v = tip_speed(s);
  auto raw = intervals(s, v, [&](double x) { return x > m.move_speed; });
  // pauses shorter than the merge gap belong to the same movement
  std::vector<std::pair<double, double>> merged;
  for (const auto& iv : raw) {
    if (!merged.empty() && iv.first - merged.back().second < m.move_merge_gap) merged.back().second = iv.second;
    else merged.push_back(iv);
  }
  std::vector<std::pair<double, double>> out;
  for (const auto& iv : merged)
    if (iv.second - iv.first >= m.move_min_duration) out.push_back(iv);
  return out;
}

double idle_time(std::span<const ToolSample> s, const MetricSettings& m) {
  const auto v = tip_speed(s);
  double total = 0.0;
  for (const auto& iv : intervals(s, v, [&](double x) { return x < m.idle_speed; }))
    if (iv.second - iv.first >= m.idle_min_duration) total += iv.second - iv.first;
  return total;
}

double mean_speed(std::span<const ToolSample> s, const MetricSettings& m) {
  double L = 0.0, T = 0.0;
  std::size_t i = 0;
  for (const auto& mv : movements(s, m)) {
    T += mv.second - mv.first;
    while (i < s.size() && s[i].t < mv.first) ++i;
    for (; i + 1 < s.size() && s[i + 1].t <= mv.second; ++i) L += norm(to_vec3(s[i + 1].pos) - to_vec3(s[i].pos));
  }
  return T > 0 ? L / T : 0.0;
}

double economy_of_motion(std::span<const ToolSample> s, const MetricSettings& m) {
  const double L = path_length(s);
  if (s.size() < 2 || L <= 0) return std::nan("");
  const double ref = m.reference_path_length > 0 ? m.reference_path_length
                                                  : norm(to_vec3(s.back().pos) - to_vec3(s.front().pos));
  return std::min(1.0, ref / L);
}

std::pair<double, double> insertion_depth(std::span<const ToolSample> s, const Vec3& port) {
  if (s.empty()) return {0.0, 0.0};
  double max_d = 0.0, integral = 0.0, T = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double d = norm(to_vec3(s[i].pos) - port);
    max_d = std::max(max_d, d);
    if (i + 1 < s.size()) {
      const double dt = s[i + 1].t - s[i].t;
      integral += d * dt;
      T += dt;
    }
  }
  return {max_d, T > 0 ? integral / T : max_d};
}

int count_events(const std::vector<StoredEvent>& events, const std::string& type) {
  return static_cast<int>(std::count_if(events.begin(), events.end(), [&](const StoredEvent& e) { return e.type == type; }));
}

}  // namespace trocar::metrics
