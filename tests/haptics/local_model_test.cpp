// The local linear model against a nonlinear "physics" force published at 100 Hz: it reproduces
// the physics force at every update instant and stays continuous between updates, unlike a
// zero-order hold.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "trocar/haptics/haptic_core.h"
#include "trocar/haptics/local_model.h"

using namespace trocar;
using namespace trocar::haptics;

namespace {

// Nonlinear environment: F(x, v) = -k x - k3 |x|^2 x - c v (a hardening spring at the origin).
constexpr double kK = 200.0;    // N/m
constexpr double kK3 = 2.0e6;   // N/m^3: doubles the stiffness at |x| = 1 cm
constexpr double kC = 1.0;      // N*s/m

Vec3 physics_force(const Vec3& x, const Vec3& v) { return -kK * x - kK3 * norm2(x) * x - kC * v; }

Mat3 physics_jacobian(const Vec3& x) {
  Mat3 j;
  const double r2 = norm2(x);
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      j.m[a * 3 + b] = -kK3 * 2.0 * x[a] * x[b] - (a == b ? kK + kK3 * r2 : 0.0);
    }
  }
  return j;
}

// Smooth hand motion, amplitude about 1 cm.
Vec3 motion(double t) {
  return {0.010 * std::sin(2.0 * std::numbers::pi * 1.3 * t), 0.008 * std::cos(2.0 * std::numbers::pi * 0.7 * t),
          0.006 * std::sin(2.0 * std::numbers::pi * 2.1 * t + 0.4)};
}
Vec3 motion_velocity(double t) {
  return {0.010 * 2.0 * std::numbers::pi * 1.3 * std::cos(2.0 * std::numbers::pi * 1.3 * t),
          -0.008 * 2.0 * std::numbers::pi * 0.7 * std::sin(2.0 * std::numbers::pi * 0.7 * t),
          0.006 * 2.0 * std::numbers::pi * 2.1 * std::cos(2.0 * std::numbers::pi * 2.1 * t + 0.4)};
}

LocalForceModel physics_step(std::uint64_t seq, double t) {
  LocalForceModel m;
  m.sequence = seq;
  m.t0 = t;
  m.x0 = motion(t);
  m.v0 = motion_velocity(t);
  m.f0 = physics_force(m.x0, m.v0);
  m.stiffness = physics_jacobian(m.x0);
  m.damping = Mat3::diagonal(-kC);
  return m;
}

HapticSettings wide_open(ForceMode mode) {
  HapticSettings s;
  s.mode = mode;
  s.limits.max_force = 1e6;       // limits far away: this test is about the model alone
  s.limits.max_force_rate = 1e9;
  s.limits.max_stiffness = 1e9;
  return s;
}

struct Run {
  std::vector<Vec3> out, truth;
  std::vector<bool> update;
  double max_jump = 0.0;
  double rms_error = 0.0;
};

Run run(ForceMode mode, int physics_every) {
  HapticCore core(wide_open(mode));
  Run r;
  LocalForceModel model;
  const int ticks = 3000;
  double err2 = 0.0;
  for (int n = 0; n < ticks; ++n) {
    const double t = n * 1e-3;
    if (n % physics_every == 0) model = physics_step(model.sequence + 1, t);
    DeviceInput in;
    in.time = t;
    in.position = motion(t);
    in.linear_velocity = motion_velocity(t);
    const TickResult tr = core.tick(t, DeviceStatus::kOk, in, model);
    r.out.push_back(tr.output.force);
    r.truth.push_back(physics_force(in.position, in.linear_velocity));
    r.update.push_back(n % physics_every == 0);
    if (n > 0) r.max_jump = std::max(r.max_jump, norm(r.out[n] - r.out[n - 1]));
    err2 += norm2(r.out.back() - r.truth.back());
  }
  r.rms_error = std::sqrt(err2 / ticks);
  return r;
}

}  // namespace

TEST_CASE("local linear model reproduces the physics force at every update instant",
          "[haptics][local_model]") {
  const Run lin = run(ForceMode::kLocalLinear, 10);  // physics at 100 Hz
  int updates = 0;
  for (std::size_t n = 0; n < lin.out.size(); ++n) {
    if (!lin.update[n]) continue;
    ++updates;
    // Same formula, same inputs: equal to rounding.
    REQUIRE(norm(lin.out[n] - lin.truth[n]) <= 1e-12 * (1.0 + norm(lin.truth[n])));
  }
  CHECK(updates == 300);
}

TEST_CASE("local linear model is continuous between physics updates, within its Taylor bound",
          "[haptics][local_model]") {
  const Run lin = run(ForceMode::kLocalLinear, 10);
  const Run hold = run(ForceMode::kZeroOrderHold, 10);
  // Between updates the model error is the second-order Taylor remainder of the hardening term:
  // |F - F_lin| <= 0.5 * |d2F/dx2| * |dx|^2 with |d2F/dx2| <= 6 k3 |x|max. Over one physics period
  // (10 ms) |dx| <= vmax * 10 ms. Damping is linear, so it adds no error.
  const double xmax = std::sqrt(0.010 * 0.010 + 0.008 * 0.008 + 0.006 * 0.006);
  const double vmax = 2.0 * std::numbers::pi * std::sqrt(std::pow(0.010 * 1.3, 2) + std::pow(0.008 * 0.7, 2) +
                                             std::pow(0.006 * 2.1, 2));
  const double dx = vmax * 0.010;
  const double taylor = 0.5 * 6.0 * kK3 * xmax * dx * dx;
  for (std::size_t n = 0; n < lin.out.size(); ++n) {
    REQUIRE(norm(lin.out[n] - lin.truth[n]) <= taylor);
  }
  // Per-tick change: Lipschitz part (stiffness and damping over 1 ms) plus at most one Taylor
  // remainder at an update.
  const double kmax = kK + 3.0 * kK3 * xmax * xmax;
  const double amax = std::pow(2.0 * std::numbers::pi, 2) * 0.010 * 2.1 * 2.1 * std::sqrt(3.0);
  const double lipschitz = kmax * vmax * 1e-3 + kC * amax * 1e-3;
  CHECK(lin.max_jump <= lipschitz + taylor);
  // The hold steps by the full change over 10 ms at each update: the linear model is much smoother
  // and much closer to the true force.
  CHECK(lin.max_jump < 0.25 * hold.max_jump);
  CHECK(lin.rms_error < 0.05 * hold.rms_error);
  INFO("linear jump " << lin.max_jump << " N, hold jump " << hold.max_jump << " N");
}

TEST_CASE("at 1 kHz physics the linear model and the hold agree at every tick",
          "[haptics][local_model]") {
  const Run lin = run(ForceMode::kLocalLinear, 1);
  const Run hold = run(ForceMode::kZeroOrderHold, 1);
  for (std::size_t n = 0; n < lin.out.size(); ++n) {
    REQUIRE(norm(lin.out[n] - hold.out[n]) <= 1e-12 * (1.0 + norm(hold.out[n])));
  }
}

TEST_CASE("virtual coupling: the proxy moves with its velocity between updates",
          "[haptics][local_model]") {
  LocalForceModel m;
  m.sequence = 1;
  m.t0 = 2.0;
  m.proxy_position = {0.01, 0.0, 0.0};
  m.proxy_velocity = {0.1, 0.0, -0.05};
  m.coupling_stiffness = 300.0;
  m.coupling_damping = 2.0;
  const Vec3 x{0.0, 0.002, 0.0};
  const Vec3 v{0.05, 0.0, 0.0};
  const double t = 2.004;
  const Vec3 proxy = m.proxy_position + m.proxy_velocity * (t - m.t0);
  const Vec3 expected = 300.0 * (proxy - x) + 2.0 * (m.proxy_velocity - v);
  CHECK(norm(evaluate_linear(m, t, x, v) - expected) < 1e-12);
  // The hold evaluates the same formula at the model's own instant and device state.
  m.x0 = x;
  m.v0 = v;
  const Vec3 at_t0 = 300.0 * (m.proxy_position - x) + 2.0 * (m.proxy_velocity - v);
  CHECK(norm(evaluate_hold(m) - at_t0) < 1e-12);
}
