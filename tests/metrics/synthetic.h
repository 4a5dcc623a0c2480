// Synthetic trajectories with known metric values, shared by the metrics tests.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include "trocar/metrics/records.h"

namespace trocar::metrics::test {

constexpr double kPi = 3.14159265358979323846;

/// Samples `f(t)` (tip position) at `rate` Hz for t in [0, T] (inclusive), instrument `inst`.
inline std::vector<ToolSample> sample_path(const std::function<Vec3(double)>& f, double T, double rate, int inst = 0) {
  std::vector<ToolSample> out;
  const auto n = static_cast<int>(std::lround(T * rate));
  for (int i = 0; i <= n; ++i) {
    ToolSample s;
    s.t = i / rate;
    const Vec3 p = f(s.t);
    s.pos[0] = static_cast<float>(p.x);
    s.pos[1] = static_cast<float>(p.y);
    s.pos[2] = static_cast<float>(p.z);
    s.instrument = static_cast<std::uint8_t>(inst);
    out.push_back(s);
  }
  return out;
}

/// Minimum-jerk position profile from 0 to 1 over tau in [0, 1] (clamped outside).
inline double min_jerk(double tau) {
  if (tau <= 0) return 0.0;
  if (tau >= 1) return 1.0;
  return tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
}

}  // namespace trocar::metrics::test
