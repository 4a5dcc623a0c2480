// Smoothness: log dimensionless jerk (LDLJ), Balasubramanian, Melendez-Calderon, Roby-Brami and
// Burdet (2015): LDLJ = -ln( T^3 / v_peak^2 * integral_T |d^3 x / dt^3|^2 dt ).
//
// Third differences of 1 kHz float positions amplify quantisation noise by dt^-3 = 1e9, so the
// positions are first resampled every `smoothness_bin` (10 ms, noise gain 1e6) and differenced there.
#include <algorithm>
#include <cmath>
#include <limits>

#include "trocar/metrics/metrics.h"

namespace trocar::metrics {

double log_dimensionless_jerk(std::span<const ToolSample> s, double t0, double t1, const MetricSettings& m) {
  const double T = t1 - t0;
  const double h = m.smoothness_bin;
  if (!(T > 0) || !(h > 0)) return std::numeric_limits<double>::quiet_NaN();
  // the jerk integral runs over the movement plus three steps either side: the differences of the
  // first and last points see the jerk at the movement's ends, which would otherwise be cut off
  const double w0 = std::max(t0 - 3 * h, s.empty() ? t0 : s.front().t);
  const double w1 = std::min(t1 + 3 * h, s.empty() ? t1 : s.back().t);
  // positions resampled on a uniform grid of step h by linear interpolation (robust to jittered
  // sample times, unlike averaging a varying number of samples per bin)
  std::vector<Vec3> p;
  std::size_t i = 0;
  for (double t = w0; t <= w1 + 1e-9 * h; t = w0 + static_cast<double>(p.size()) * h) {
    while (i + 1 < s.size() && s[i + 1].t < t) ++i;
    if (i + 1 >= s.size()) break;
    const double ta = s[i].t, tb = s[i + 1].t;
    if (tb - ta > 4 * h) return std::numeric_limits<double>::quiet_NaN();  // sampling too sparse here
    const double u = tb > ta ? std::clamp((t - ta) / (tb - ta), 0.0, 1.0) : 0.0;
    p.push_back(to_vec3(s[i].pos) * (1 - u) + to_vec3(s[i + 1].pos) * u);
  }
  if (p.size() < 4) return std::numeric_limits<double>::quiet_NaN();
  // differences: velocity (n-1), acceleration (n-2), jerk (n-3)
  const std::size_t n = p.size();
  std::vector<Vec3> v(n - 1), a(n - 2);
  double vpeak = 0.0;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    v[k] = (p[k + 1] - p[k]) / h;
    vpeak = std::max(vpeak, norm(v[k]));
  }
  for (std::size_t k = 0; k + 1 < v.size(); ++k) a[k] = (v[k + 1] - v[k]) / h;
  double jj = 0.0;  // integral of |jerk|^2 dt, m^2/s^5
  for (std::size_t k = 0; k + 1 < a.size(); ++k) jj += norm2((a[k + 1] - a[k]) / h) * h;
  if (vpeak <= 0 || jj <= 0) return std::numeric_limits<double>::quiet_NaN();
  return -std::log(T * T * T / (vpeak * vpeak) * jj);
}

std::pair<double, double> task_phase(std::span<const ToolSample> s, const MetricSettings& m) {
  const auto mv = movements(s, m);
  if (mv.empty()) return {0.0, 0.0};
  // from the first movement's onset back, and from the last one's end on, to where the tip is at
  // rest (speed below 1 % of the movement threshold, at most 0.5 s further): a threshold that trims
  // a slow reach's tails more than a fast one's would make the same path read smoother when slowed
  const auto v = tip_speed(s);
  const double rest = 0.01 * m.move_speed, reach = 0.5;
  std::size_t a = 0, b = s.size() - 1;
  while (a + 1 < s.size() && s[a + 1].t <= mv.front().first) ++a;
  while (a > 0 && v[a - 1] > rest && s[a - 1].t >= mv.front().first - reach) --a;
  while (b > 0 && s[b - 1].t >= mv.back().second) --b;
  while (b + 1 < s.size() && v[b] > rest && s[b + 1].t <= mv.back().second + reach) ++b;
  return {std::min(s[a].t, mv.front().first), std::max(s[b].t, mv.back().second)};
}

double smoothness(std::span<const ToolSample> s, const MetricSettings& m) {
  const auto [t0, t1] = task_phase(s, m);
  if (!(t1 > t0)) return std::numeric_limits<double>::quiet_NaN();
  return log_dimensionless_jerk(s, t0, t1, m);
}

}  // namespace trocar::metrics
