// Passivity of a virtual wall rendered by the haptic core at the loop's sample time.
//
// The operator is a position source pressing into the wall, x(t) = -A (1 - cos wt) / 2 along z
// (always inside). The display force on the hand is the sampled wall force F_n = -K x(nT), held
// for one period T, plus the device's own damping -b v. Energy the display delivers to the hand
// over whole cycles,
//     W = sum_n F_n (x((n+1)T) - x(nT)) - b * integral(v^2 dt),
// is <= 0 for a passive display. A held spring acts like a negative damper of K T / 2, so the
// documented range is K <= 2 b / T (passive_stiffness_limit); above it W turns positive at low
// frequency. The wall is published as a local linear model (F0 = 0, K = -K_wall on z) every tick.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "trocar/haptics/haptic_core.h"

using namespace trocar;
using namespace trocar::haptics;

namespace {

constexpr double kT = 1e-3;  // s, the loop's period

// Energy (J) delivered to the hand over `cycles` full cycles at frequency f.
double delivered_energy(double k_wall, double b, double amplitude, double f, int cycles) {
  HapticSettings s;
  s.period = kT;
  s.limits.damping = b;
  s.limits.max_stiffness = 1e6;  // the wall itself is measured, above the device limit too
  HapticCore core(s);
  const double w = 2.0 * std::numbers::pi * f;
  auto x = [&](double t) { return -0.5 * amplitude * (1.0 - std::cos(w * t)); };
  auto v = [&](double t) { return -0.5 * amplitude * w * std::sin(w * t); };
  const double duration = cycles / f;
  const long ticks = std::lround(duration / kT);
  LocalForceModel wall;
  wall.stiffness.m[8] = -k_wall;  // F_z = -K z (x0 = 0 on the surface, F0 = 0)
  double wall_work = 0.0;
  for (long n = 0; n < ticks; ++n) {
    const double t = n * kT;
    wall.sequence = static_cast<std::uint64_t>(n + 1);
    wall.t0 = t;
    DeviceInput in;
    in.time = t;
    in.position = {0.0, 0.0, x(t)};
    in.linear_velocity = {0.0, 0.0, v(t)};
    const TickResult r = core.tick(t, DeviceStatus::kOk, in, wall);
    REQUIRE((r.flags & (kTickClamped | kTickRateLimited | kTickStiffnessLimited)) == 0u);
    wall_work += r.output.force.z * (x(t + kT) - x(t));  // force held over the period
  }
  // integral of v^2 over whole cycles = (A w / 2)^2 * duration / 2
  const double damper_work = b * std::pow(0.5 * amplitude * w, 2) * 0.5 * duration;
  return wall_work - damper_work;
}

}  // namespace

TEST_CASE("virtual wall is passive across the documented stiffness range K <= 2b/T",
          "[haptics][passivity]") {
  const double b = 0.5;  // N*s/m, device damping (the default limits)
  const double kmax = passive_stiffness_limit(b, kT);
  CHECK(kmax == Approx(1000.0));  // 1 N/mm at 1 kHz, the Touch's stiffness
  for (double frac : {0.1, 0.5, 0.9}) {
    for (double f : {0.5, 2.0, 10.0}) {
      const double amplitude = 2e-3;  // m: 2 N at K = 1000 N/m, under the 3.3 N clamp
      const double w = delivered_energy(frac * kmax, b, amplitude, f, 4);
      INFO("K = " << frac * kmax << " N/m, f = " << f << " Hz, W = " << w << " J");
      CHECK(w < 0.0);
    }
  }
}

TEST_CASE("virtual wall above 2b/T delivers energy: the passivity check can fail",
          "[haptics][passivity]") {
  const double b = 0.5;
  const double kmax = passive_stiffness_limit(b, kT);
  // At 1.3 x the bound the held spring's negative damping (K T / 2 = 0.65) beats b = 0.5.
  const double w = delivered_energy(1.3 * kmax, b, 2e-3, 0.5, 4);
  INFO("W = " << w << " J");
  CHECK(w > 0.0);
  // The energy balance matches the analytic prediction (K T / 2 - b) * integral(v^2) to 5 %.
  const double omega = 2.0 * std::numbers::pi * 0.5;
  const double v2 = std::pow(0.5 * 2e-3 * omega, 2) * 0.5 * (4 / 0.5);
  const double predicted = (1.3 * kmax * kT / 2.0 - b) * v2;
  CHECK(w == Approx(predicted).epsilon(0.05));
}
