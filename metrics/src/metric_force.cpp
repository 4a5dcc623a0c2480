// Force metrics of one instrument (sample-and-hold in time), from the instrument-tissue force or
// the force sent to the device.
#include <algorithm>
#include <cmath>

#include "trocar/metrics/metrics.h"

namespace trocar::metrics {

ForceStats force_stats(std::span<const ToolSample> s, const MetricSettings& m, ForceKind kind) {
  ForceStats f;
  double T = 0.0, f2 = 0.0, nz_int = 0.0, nz_T = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double F = kind == ForceKind::Tissue ? force_magnitude(s[i]) : device_force_magnitude(s[i]);
    f.peak = std::max(f.peak, F);
    if (i + 1 == s.size()) break;
    const double dt = s[i + 1].t - s[i].t;
    T += dt;
    f2 += F * F * dt;
    if (F > m.nonzero_force) {
      nz_int += F * dt;
      nz_T += dt;
    }
    if (F > m.force_threshold) {
      f.time_above += dt;
      f.impulse_above += (F - m.force_threshold) * dt;
    }
  }
  f.rms = T > 0 ? std::sqrt(f2 / T) : f.peak;
  f.mean_nonzero = nz_T > 0 ? nz_int / nz_T : 0.0;
  return f;
}

}  // namespace trocar::metrics
