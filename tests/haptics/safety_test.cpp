// Safety layers of the haptic core, each on its own: clamp, rate limit, stall fade-out, bad-state
// fade-out, NaN/Inf in the model and in the device reading, device loss. Simulated clock.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "trocar/haptics/haptic_core.h"

using namespace trocar;
using namespace trocar::haptics;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

LocalForceModel constant_force(std::uint64_t seq, double t, Vec3 f) {
  LocalForceModel m;
  m.sequence = seq;
  m.t0 = t;
  m.f0 = f;
  return m;
}

DeviceInput at_rest(double t) {
  DeviceInput in;
  in.time = t;
  return in;
}

bool finite(const DeviceOutput& o) { return is_finite(o.force) && is_finite(o.torque); }

}  // namespace

TEST_CASE("clamp: force magnitude never exceeds max_force and keeps its direction",
          "[haptics][safety]") {
  HapticSettings s;
  s.limits.max_force = 3.3;
  s.limits.max_force_rate = 1e9;  // no rate limit in this test
  HapticCore core(s);
  const Vec3 f{6.0, -8.0, 0.0};  // 10 N
  const TickResult r = core.tick(0.0, DeviceStatus::kOk, at_rest(0.0), constant_force(1, 0.0, f));
  CHECK(norm(r.output.force) == Approx(3.3).epsilon(1e-12));
  CHECK(r.output.force.x == Approx(6.0 * 0.33));
  CHECK(r.output.force.y == Approx(-8.0 * 0.33));
  CHECK((r.flags & kTickClamped) != 0u);
  CHECK(norm(r.raw_force - f) < 1e-12);  // the raw model force is reported unchanged

  // Random stiff models and device positions: the output stays inside the ball, always.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 1; n < 5000; ++n) {
    LocalForceModel m = constant_force(static_cast<std::uint64_t>(n + 1), n * 1e-3,
                                       {20 * u(rng), 20 * u(rng), 20 * u(rng)});
    for (double& k : m.stiffness.m) k = 5000.0 * u(rng);
    DeviceInput in = at_rest(n * 1e-3);
    in.position = {0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)};
    const TickResult rr = core.tick(n * 1e-3, DeviceStatus::kOk, in, m);
    REQUIRE(norm(rr.output.force) <= 3.3 * (1.0 + 1e-12));
  }
}

TEST_CASE("rate limit: a force step is spread at max_force_rate", "[haptics][safety]") {
  HapticSettings s;
  s.limits.max_force = 3.3;
  s.limits.max_force_rate = 500.0;  // N/s -> 0.5 N per 1 ms tick
  HapticCore core(s);
  const LocalForceModel m = constant_force(1, 0.0, {0.0, 0.0, 2.0});
  const double expected[] = {0.5, 1.0, 1.5, 2.0, 2.0};
  for (int n = 0; n < 5; ++n) {
    const TickResult r = core.tick(n * 1e-3, DeviceStatus::kOk, at_rest(n * 1e-3), m);
    CHECK(r.output.force.z == Approx(expected[n]).margin(1e-12));
    CHECK(((r.flags & kTickRateLimited) != 0u) == (n < 3));
  }
  // Back down: the same limit applies when the force drops (not during a fade, see below).
  const LocalForceModel zero = constant_force(2, 0.005, {});
  const TickResult r = core.tick(0.005, DeviceStatus::kOk, at_rest(0.005), zero);
  CHECK(r.output.force.z == Approx(1.5).margin(1e-12));
}

TEST_CASE("stall: force holds until stall_timeout, then fades to zero within fade_time",
          "[haptics][safety]") {
  HapticSettings s;
  s.stall_timeout = 0.0505;  // half a tick past 50 ms, so the detection tick is unambiguous
  s.fade_time = 0.04;
  HapticCore core(s);
  const Vec3 f{0.0, 1.0, 2.0};
  LocalForceModel m;
  int n = 0;
  for (; n < 100; ++n) {  // physics publishes every tick for 100 ms, output settles at f
    m = constant_force(static_cast<std::uint64_t>(n + 1), n * 1e-3, f);
    core.tick(n * 1e-3, DeviceStatus::kOk, at_rest(n * 1e-3), m);
  }
  REQUIRE(norm(core.last_output().force - f) < 1e-12);
  // Physics stops: the last model (sequence 100, seen at t = 0.099 s) stays in the exchange.
  double stall_detected = -1.0, zero_at = -1.0, prev = norm(f);
  for (; n < 400; ++n) {
    const double t = n * 1e-3;
    const TickResult r = core.tick(t, DeviceStatus::kOk, at_rest(t), m);
    const double mag = norm(r.output.force);
    REQUIRE(mag <= prev + 1e-12);  // never increases while stalled
    prev = mag;
    if ((r.flags & kTickStalled) && stall_detected < 0) stall_detected = t;
    if (!(r.flags & kTickStalled)) REQUIRE(norm(r.output.force - f) < 1e-12);  // still held
    if (mag == 0.0 && zero_at < 0) zero_at = t;
  }
  CHECK(stall_detected == Approx(0.150).margin(1e-9));  // first tick more than 50.5 ms after 0.099 s
  REQUIRE(zero_at > 0.0);
  CHECK(zero_at - stall_detected <= 0.04 + 1e-9);
  CHECK(zero_at - stall_detected <= 0.05);  // the promise: zero within 50 ms

  // Physics comes back: the force returns at the rate limit, no jump.
  const double step = s.limits.max_force_rate * s.period;
  Vec3 last = core.last_output().force;
  for (int k = 0; k < 20; ++k, ++n) {
    const double t = n * 1e-3;
    m = constant_force(1000 + static_cast<std::uint64_t>(k), t, f);
    const TickResult r = core.tick(t, DeviceStatus::kOk, at_rest(t), m);
    REQUIRE(norm(r.output.force - last) <= step + 1e-12);
    last = r.output.force;
  }
  CHECK(norm(last - f) < 1e-12);
}

TEST_CASE("a state flagged bad fades out even while fresh models keep coming",
          "[haptics][safety]") {
  HapticSettings s;
  s.fade_time = 0.02;
  HapticCore core(s);
  int n = 0;
  for (; n < 20; ++n) {
    core.tick(n * 1e-3, DeviceStatus::kOk, at_rest(n * 1e-3),
              constant_force(static_cast<std::uint64_t>(n + 1), n * 1e-3, {1.0, 0.0, 0.0}));
  }
  REQUIRE(core.last_output().force.x == Approx(1.0));
  for (int k = 0; k <= 20; ++k, ++n) {
    LocalForceModel m = constant_force(static_cast<std::uint64_t>(n + 1), n * 1e-3, {1.0, 0.0, 0.0});
    m.flags = kModelBad;
    const TickResult r = core.tick(n * 1e-3, DeviceStatus::kOk, at_rest(n * 1e-3), m);
    CHECK((r.flags & kTickBadModel) != 0u);
    CHECK(r.output.force.x == Approx(1.0 - k / 20.0).margin(1e-9));  // linear ramp over 20 ms
  }
  CHECK(core.last_output().force.x == 0.0);
}

TEST_CASE("NaN or Inf in the model never reaches the device", "[haptics][safety]") {
  HapticSettings s;
  HapticCore core(s);
  int n = 0;
  for (; n < 10; ++n) {
    core.tick(n * 1e-3, DeviceStatus::kOk, at_rest(n * 1e-3),
              constant_force(static_cast<std::uint64_t>(n + 1), n * 1e-3, {0.0, 0.0, 1.0}));
  }
  const double before = core.last_output().force.z;
  REQUIRE(before > 0.0);
  SECTION("NaN force") {
    const TickResult r = core.tick(0.01, DeviceStatus::kOk, at_rest(0.01),
                                   constant_force(100, 0.01, {kNaN, 0.0, 0.0}));
    CHECK(finite(r.output));
    CHECK((r.flags & kTickBadModel) != 0u);
    CHECK(r.output.force.z == Approx(before));  // first tick of the fade
  }
  SECTION("Inf stiffness") {
    LocalForceModel m = constant_force(100, 0.01, {0.0, 0.0, 1.0});
    m.stiffness.m[4] = kInf;
    const TickResult r = core.tick(0.01, DeviceStatus::kOk, at_rest(0.01), m);
    CHECK(finite(r.output));
    CHECK((r.flags & kTickBadModel) != 0u);
  }
  SECTION("finite model whose force overflows") {
    LocalForceModel m = constant_force(100, 0.01, {0.0, 0.0, 1.0});
    m.damping.m[0] = 1e308;  // the damping Jacobian is not stiffness limited
    DeviceInput in = at_rest(0.01);
    in.linear_velocity = {1e10, 0.0, 0.0};
    const TickResult r = core.tick(0.01, DeviceStatus::kOk, in, m);
    CHECK(finite(r.output));
    CHECK((r.flags & kTickBadModel) != 0u);
  }
  SECTION("NaN torque") {
    LocalForceModel m = constant_force(100, 0.01, {0.0, 0.0, 1.0});
    m.torque = {kNaN, 0.0, 0.0};
    const TickResult r = core.tick(0.01, DeviceStatus::kOk, at_rest(0.01), m);
    CHECK(finite(r.output));
  }
}

TEST_CASE("NaN in the device reading is ignored, the previous reading is used",
          "[haptics][safety]") {
  HapticSettings s;
  s.limits.max_force_rate = 1e9;
  HapticCore core(s);
  LocalForceModel m = constant_force(1, 0.0, {});
  m.stiffness = Mat3::diagonal(-100.0);  // F = -100 x
  DeviceInput in = at_rest(0.0);
  in.position = {0.01, 0.0, 0.0};
  TickResult r = core.tick(0.0, DeviceStatus::kOk, in, m);
  CHECK(r.output.force.x == Approx(-1.0));
  DeviceInput bad = in;
  bad.position.x = kNaN;
  m.sequence = 2;
  r = core.tick(0.001, DeviceStatus::kOk, bad, m);
  CHECK((r.flags & kTickBadInput) != 0u);
  CHECK(finite(r.output));
  CHECK(r.output.force.x == Approx(-1.0));
  CHECK(r.input.position.x == 0.01);
  bad.linear_velocity.y = kInf;
  r = core.tick(0.002, DeviceStatus::kOk, bad, m);
  CHECK(finite(r.output));
  CHECK(!r.end_session);
}

TEST_CASE("a device that stops answering ends the session with zero force", "[haptics][safety]") {
  HapticSettings s;
  s.device_timeout = 0.0105;
  SECTION("silent (no data) past the timeout") {
    HapticCore core(s);
    const LocalForceModel m = constant_force(1, 0.0, {0.0, 0.0, 1.0});
    core.tick(0.0, DeviceStatus::kOk, at_rest(0.0), m);
    TickResult r;
    int n = 1;
    for (; n < 100; ++n) {
      r = core.tick(n * 1e-3, DeviceStatus::kNoData, at_rest(n * 1e-3), m);
      if (r.end_session) break;
      CHECK((r.flags & kTickDeviceStale) != 0u);
    }
    CHECK(n == 11);  // first tick more than 10.5 ms after the last fresh reading
    CHECK((r.flags & kTickDeviceLost) != 0u);
    CHECK(norm(r.output.force) == 0.0);
  }
  SECTION("NaN readings count as silence") {
    HapticCore core(s);
    DeviceInput bad = at_rest(0.0);
    bad.position.z = kNaN;
    core.tick(0.0, DeviceStatus::kOk, at_rest(0.0), LocalForceModel{});
    bool ended = false;
    for (int n = 1; n < 100 && !ended; ++n) {
      ended = core.tick(n * 1e-3, DeviceStatus::kOk, bad, LocalForceModel{}).end_session;
    }
    CHECK(ended);
  }
  SECTION("failed at once") {
    HapticCore core(s);
    const TickResult r = core.tick(0.0, DeviceStatus::kFailed, at_rest(0.0), LocalForceModel{});
    CHECK(r.end_session);
    CHECK(norm(r.output.force) == 0.0);
  }
}

TEST_CASE("stiffness limit: K is softened to the device's max_stiffness, F0 kept",
          "[haptics][safety]") {
  HapticSettings s;
  s.limits.max_stiffness = 1000.0;  // N/m
  s.limits.max_force_rate = 1e9;
  HapticCore core(s);
  LocalForceModel m = constant_force(1, 0.0, {0.0, 0.0, 0.5});
  m.stiffness = Mat3::diagonal(-4000.0);  // a wall four times too stiff
  DeviceInput in = at_rest(0.0);
  TickResult r = core.tick(0.0, DeviceStatus::kOk, in, m);  // at x0: F0 exactly
  CHECK(r.output.force.z == Approx(0.5));
  in.position = {0.0, 0.0, -0.001};  // 1 mm into the wall
  r = core.tick(0.001, DeviceStatus::kOk, in, m);
  CHECK((r.flags & kTickStiffnessLimited) != 0u);
  CHECK(r.output.force.z == Approx(0.5 + 1000.0 * 0.001));  // slope 1000 N/m, not 4000
  // Off-diagonal terms count: rows summing to more than the limit are scaled as a whole.
  m.stiffness = Mat3{{-600.0, -600.0, 0, -600.0, -600.0, 0, 0, 0, -100.0}};
  in.position = {0.001, 0.0, 0.0};
  r = core.tick(0.002, DeviceStatus::kOk, in, m);
  CHECK(r.output.force.x == Approx(-600.0 * 0.001 * (1000.0 / 1200.0)));
  // Within the limit nothing changes.
  m.stiffness = Mat3::diagonal(-900.0);
  r = core.tick(0.003, DeviceStatus::kOk, in, m);
  CHECK((r.flags & kTickStiffnessLimited) == 0u);
  CHECK(r.output.force.x == Approx(-0.9));
}

TEST_CASE("no model published yet gives zero force", "[haptics][safety]") {
  HapticCore core(HapticSettings{});
  const TickResult r = core.tick(0.0, DeviceStatus::kOk, at_rest(0.0), LocalForceModel{});
  CHECK((r.flags & kTickNoModel) != 0u);
  CHECK(norm(r.output.force) == 0.0);
}

TEST_CASE("settings validation names the bad field", "[haptics][safety]") {
  HapticSettings s;
  CHECK(validate_settings(s).ok());
  s.fade_time = 0.06;
  auto r = validate_settings(s);
  REQUIRE(!r.ok());
  CHECK(r.error().message().find("fade_time") != std::string::npos);
  s = HapticSettings{};
  s.limits.max_force = kNaN;
  r = validate_settings(s);
  REQUIRE(!r.ok());
  CHECK(r.error().message().find("max_force") != std::string::npos);
}
