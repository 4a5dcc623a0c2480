// Single spring-mass oscillator against its analytic solution, for each explicit integrator.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "test_models.h"
#include "trocar/energy.h"

using namespace trocar;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kMass = 0.01;     // kg
constexpr double kStiff = 40.0;    // N/m
constexpr double kRest = 0.1;      // m
constexpr double kAmp = 0.002;     // m, initial stretch

StepInputs no_gravity() {
  StepInputs in;
  in.gravity = {0, 0, 0};
  return in;
}

// Oscillator energy 1/2 m v^2 + 1/2 k x^2 (x = stretch), J.
double oscillator_energy(const TissueState& s) {
  const double x = s.pos[1].x - kRest;
  return 0.5 * kMass * norm2(s.vel[1]) + 0.5 * kStiff * x * x;
}
}  // namespace

TEST_CASE("symplectic Euler period is within 0.5% of 2 pi sqrt(m/k) at dt = T/200") {
  const double period = 2.0 * kPi * std::sqrt(kMass / kStiff);
  TissueModel model = test::oscillator(kMass, kStiff, kRest);
  TissueState state = make_rest_state(model);
  state.pos[1].x += kAmp;
  StepSettings settings;
  settings.integrator = Integrator::kSymplecticEuler;
  settings.dt = period / 200.0;
  StepWorkspace ws;
  const StepInputs in = no_gravity();
  // upward zero crossings of the stretch, linearly interpolated
  std::vector<double> crossings;
  double prev = state.pos[1].x - kRest, prev_t = 0.0;
  for (int i = 0; i < 200 * 20; ++i) {
    step(model, state, in, settings, ws);
    const double x = state.pos[1].x - kRest;
    if (prev < 0.0 && x >= 0.0) crossings.push_back(prev_t + settings.dt * (-prev) / (x - prev));
    prev = x;
    prev_t = state.time;
  }
  REQUIRE(crossings.size() >= 10);
  const double measured = (crossings.back() - crossings.front()) / double(crossings.size() - 1);
  CHECK(std::abs(measured - period) / period < 0.005);
}

TEST_CASE("velocity Verlet energy drift is below 1e-4 relative over 100 periods") {
  const double period = 2.0 * kPi * std::sqrt(kMass / kStiff);
  TissueModel model = test::oscillator(kMass, kStiff, kRest);
  TissueState state = make_rest_state(model);
  state.pos[1].x += kAmp;
  StepSettings settings;
  settings.integrator = Integrator::kVelocityVerlet;
  settings.dt = period / 200.0;
  StepWorkspace ws;
  const StepInputs in = no_gravity();
  const double e0 = oscillator_energy(state);
  // mean energy over the first and over the last period: their difference is the secular drift
  double first = 0.0, last = 0.0;
  const int per = 200, periods = 100;
  for (int i = 0; i < per * periods; ++i) {
    step(model, state, in, settings, ws);
    const double e = oscillator_energy(state);
    if (i < per) first += e / per;
    if (i >= per * (periods - 1)) last += e / per;
  }
  CHECK(std::abs(last - first) / e0 < 1e-4);
  // and the engine's own energy accounting agrees with the closed form
  CHECK(compute_energy(model, state, in).total() == Approx(oscillator_energy(state)).epsilon(1e-9));
}

TEST_CASE("damped oscillator: successive maxima decay as exp(-gamma T_d / 2m)") {
  const double gamma = 0.02;  // N*s/m
  TissueModel model = test::oscillator(kMass, kStiff, kRest, gamma);
  TissueState state = make_rest_state(model);
  state.pos[1].x += kAmp;
  const double omega = std::sqrt(kStiff / kMass);
  const double decay = gamma / (2.0 * kMass);  // 1/s
  const double omega_d = std::sqrt(omega * omega - decay * decay);
  const double td = 2.0 * kPi / omega_d;
  StepSettings settings;
  settings.integrator = Integrator::kSymplecticEuler;
  settings.dt = td / 4000.0;
  StepWorkspace ws;
  const StepInputs in = no_gravity();
  std::vector<double> maxima;
  double x_prev2 = kAmp, x_prev = kAmp;
  for (int i = 0; i < 4000 * 6; ++i) {
    step(model, state, in, settings, ws);
    const double x = state.pos[1].x - kRest;
    if (i > 2 && x_prev > x_prev2 && x_prev >= x) maxima.push_back(x_prev);
    x_prev2 = x_prev;
    x_prev = x;
  }
  REQUIRE(maxima.size() >= 4);
  const double expected_ratio = std::exp(-decay * td);
  for (std::size_t i = 1; i < maxima.size(); ++i)
    CHECK(maxima[i] / maxima[i - 1] == Approx(expected_ratio).epsilon(0.005));
}

TEST_CASE("forward Euler (2.7)-(2.8) undamped grows by (1 + w^2 T^2) in energy per step") {
  // For x' = x + T v, v' = v - T w^2 x the quadratic form w^2 x^2 + v^2 is multiplied exactly by
  // (1 + w^2 T^2) each step, so the scheme is unconditionally unstable without damping.
  TissueModel model = test::oscillator(kMass, kStiff, kRest);
  TissueState state = make_rest_state(model);
  state.pos[1].x += kAmp;
  const double omega = std::sqrt(kStiff / kMass);
  StepSettings settings;
  settings.integrator = Integrator::kForwardEulerWang;
  settings.dt = 2.0 * kPi / omega / 100.0;
  StepWorkspace ws;
  const StepInputs in = no_gravity();
  const double e0 = oscillator_energy(state);
  const int steps = 500;
  for (int i = 0; i < steps; ++i) step(model, state, in, settings, ws);
  const double predicted = std::pow(1.0 + omega * omega * settings.dt * settings.dt, steps);
  CHECK(predicted > 2.0);  // it really grows
  CHECK(oscillator_energy(state) / e0 == Approx(predicted).epsilon(1e-9));
}
