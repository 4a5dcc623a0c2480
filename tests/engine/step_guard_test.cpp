// The run-time guard: stable-step estimates, rollback on bad steps, and freezing.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "trocar/mesh_builders.h"
#include "trocar/stable_step.h"
#include "trocar/step_guard.h"

using namespace trocar;

namespace {
TissueModel oscillator(double m, double k, double gamma = 0.0) {
  TissueModel model;
  model.add_node({0, 0, 0}, m, NodeKind::kPinned);
  model.add_node({0.1, 0, 0}, m, NodeKind::kFree, gamma);
  model.add_spring(0, 1, k);
  return model;
}

TissueModel lattice(double k, double m) {
  CubicLatticeDef def;
  def.nx = def.ny = def.nz = 4;
  def.spacing = 0.01;
  TissueModel model = build_cubic_lattice(def).value();
  for (auto& x : model.node_mass) x = m;
  for (auto& x : model.spring_stiffness) x = k;
  for (std::size_t i = 0; i < model.node_rest_pos.size(); ++i)
    if (model.node_rest_pos[i].x < 1e-12) model.node_kind[i] = NodeKind::kPinned;
  return model;
}
}  // namespace

TEST_CASE("stable step of one oscillator: 2/omega, both estimates") {
  const TissueModel model = oscillator(0.01, 100.0);
  const TissueState s = make_rest_state(model);
  const double omega = std::sqrt(100.0 / 0.01);
  for (auto method : {StableStepMethod::kGershgorin, StableStepMethod::kPowerIteration}) {
    const auto est = estimate_stable_step(model, s, {}, Integrator::kSymplecticEuler, method);
    // Gershgorin on one spring counts its block twice (diagonal + off-diagonal to the pinned
    // node), so it bounds omega^2 by 2 k / m; the power iteration finds k / m exactly
    if (method == StableStepMethod::kPowerIteration) {
      CHECK(est.omega_max == Approx(omega).epsilon(1e-6));
      CHECK(est.dt_max == Approx(2.0 / omega).epsilon(1e-6));
    } else {
      CHECK(est.omega_max >= omega * (1.0 - 1e-12));
    }
  }
  CHECK(std::isinf(estimate_stable_step(model, s, {}, Integrator::kImplicitEuler).dt_max));
  CHECK(estimate_stable_step(model, s, {}, Integrator::kForwardEulerWang).dt_max == 0.0);
}

TEST_CASE("damping shortens the explicit limit as the Jury conditions say") {
  const double m = 0.01, k = 100.0, gamma = 0.5;  // c = 50 1/s, omega = 100 rad/s
  const TissueModel model = oscillator(m, k, gamma);
  const TissueState s = make_rest_state(model);
  const auto est = estimate_stable_step(model, s, {}, Integrator::kSymplecticEuler,
                                        StableStepMethod::kPowerIteration);
  const double c = gamma / m, w2 = k / m;
  CHECK(est.dt_max == Approx((std::sqrt(c * c + 4 * w2) - c) / w2).epsilon(1e-6));
  // and it is the real limit: just below is bounded, just above grows
  for (double factor : {0.98, 1.05}) {
    TissueState st = make_rest_state(model);
    st.pos[1].x += 0.001;
    StepSettings settings;
    settings.dt = factor * est.dt_max;
    StepWorkspace ws;
    StepInputs in;
    in.gravity = {0, 0, 0};
    for (int i = 0; i < 3000; ++i) step(model, st, in, settings, ws);
    const double amp = std::abs(st.pos[1].x - 0.1);
    if (factor < 1.0) CHECK(amp < 0.001);
    else CHECK(amp > 0.01);
  }
}

TEST_CASE("Gershgorin bounds the power-iteration estimate from above on a lattice") {
  const TissueModel model = lattice(500.0, 1e-3);
  const TissueState s = make_rest_state(model);
  const auto g = estimate_stable_step(model, s, {}, Integrator::kSymplecticEuler);
  const auto p = estimate_stable_step(model, s, {}, Integrator::kSymplecticEuler,
                                      StableStepMethod::kPowerIteration);
  CHECK(g.omega_max >= p.omega_max);
  CHECK(g.omega_max < 4.0 * p.omega_max);  // and is not uselessly loose
  // attachments stiffen the system and shorten the step
  std::vector<Attachment> at = {{model.node_count() - 1, {}, {}, 1e6, 0.0}};
  StepInputs in;
  in.attachments = at;
  CHECK(estimate_stable_step(model, s, in, Integrator::kSymplecticEuler).dt_max < g.dt_max);
}

TEST_CASE("guard rolls back a step that produced NaN and retries it") {
  TissueModel model = lattice(500.0, 1e-3);
  TissueState state = make_rest_state(model);
  StepGuard guard(model);
  StepWorkspace ws;
  StepSettings settings;
  settings.dt = 1e-4;
  StepInputs in;
  // a NaN external force on one node poisons every attempt: the guard keeps the last good state
  state.external_force[10].x = std::numeric_limits<double>::quiet_NaN();
  const GuardReport r = guard.step(model, state, in, settings, ws);
  CHECK((r.cause & kGuardNonFinite) != 0);
  CHECK(r.action == GuardAction::kRejected);
  CHECK((r.step.flags & kStepGuardRejected) != 0);  // hosts (the world, the haptic model) see it
  CHECK(state_is_finite(state));
  REQUIRE(guard.events().size() == 1);
  CHECK(guard.events()[0].action == GuardAction::kRejected);
  // repeated failure freezes the tissue, safely
  guard.step(model, state, in, settings, ws);
  const GuardReport r3 = guard.step(model, state, in, settings, ws);
  CHECK(r3.action == GuardAction::kFrozen);
  CHECK((r3.step.flags & kStepFrozen) != 0);
  CHECK((guard.step(model, state, in, settings, ws).step.flags & kStepFrozen) != 0);  // while frozen
  CHECK(guard.frozen());
  CHECK(state_is_finite(state));
  // once the host removes the cause and resets, stepping resumes normally
  state.external_force[10] = Vec3{};
  guard.reset();
  const GuardReport r4 = guard.step(model, state, in, settings, ws);
  CHECK(r4.action == GuardAction::kNone);
  CHECK(r4.step.flags == kStepOk);
}

TEST_CASE("guard catches an explicit blow-up that the unguarded run suffers") {
  TissueModel model = lattice(2e3, 1e-3);
  const TissueState rest = make_rest_state(model);
  const double limit = estimate_stable_step(model, rest, {}, Integrator::kSymplecticEuler,
                                            StableStepMethod::kPowerIteration).dt_max;
  StepSettings settings;
  settings.dt = 2.5 * limit;
  StepInputs in;
  TissueState plain = rest, guarded = rest;
  plain.pos.back().z += 1e-3;
  guarded.pos.back().z += 1e-3;
  StepWorkspace w1, w2;
  StepGuard guard(model);
  int interventions = 0;
  for (int i = 0; i < 200; ++i) {
    step(model, plain, in, settings, w1);
    if (guard.step(model, guarded, in, settings, w2).action != GuardAction::kNone) ++interventions;
  }
  double plain_max = 0.0, guarded_max = 0.0;
  for (std::size_t i = 0; i < rest.pos.size(); ++i) {
    plain_max = std::max(plain_max, std::isfinite(plain.pos[i].z) ? std::abs(plain.pos[i].z - rest.pos[i].z) : 1e300);
    guarded_max = std::max(guarded_max, std::abs(guarded.pos[i].z - rest.pos[i].z));
  }
  CHECK(plain_max > 1.0);        // the unguarded run explodes
  CHECK(guarded_max < 0.01);     // the guarded one stays physical
  CHECK(interventions > 0);
  CHECK_FALSE(guard.frozen());
}
