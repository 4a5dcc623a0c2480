// Backward Euler on a stiff lattice at 100x the explicit stable step.
#include <catch2/catch.hpp>

#include <cmath>

#include "test_models.h"
#include "trocar/energy.h"
#include "trocar/static_solve.h"

using namespace trocar;

namespace {
// Gershgorin bound of omega_max^2 for uniform k and m: each node's row sum is 2 * k * degree / m.
double explicit_stable_dt(const TissueModel& model) {
  std::vector<double> row(model.node_rest_pos.size(), 0.0);
  for (std::size_t e = 0; e < model.spring_nodes.size(); ++e) {
    row[static_cast<std::size_t>(model.spring_nodes[e].a)] += 2.0 * model.spring_stiffness[e];
    row[static_cast<std::size_t>(model.spring_nodes[e].b)] += 2.0 * model.spring_stiffness[e];
  }
  double w2 = 0.0;
  for (std::size_t i = 0; i < row.size(); ++i) w2 = std::max(w2, row[i] / model.node_mass[i]);
  return 2.0 / std::sqrt(w2);
}

double max_displacement(const TissueModel& m, const TissueState& s) {
  double d = 0.0;
  for (std::size_t i = 0; i < s.pos.size(); ++i) d = std::max(d, norm(s.pos[i] - m.node_rest_pos[i]));
  return d;
}
}  // namespace

TEST_CASE("implicit Euler stays bounded at 100x the explicit stable step on a stiff lattice") {
  // 6x4x4 lattice, 1 cm spacing, k = 5e4 N/m, m = 1 g: explicit dt limit ~ 20 us.
  TissueModel model = test::uniform_lattice(6, 4, 4, 0.01, 1e-3, 5e4);
  const double dt_explicit = explicit_stable_dt(model);
  const double dt = 100.0 * dt_explicit;
  StepInputs in;  // gravity on
  for (Integrator solver_choice : {Integrator::kImplicitEuler}) {
    for (LinearSolver ls : {LinearSolver::kConjugateGradient, LinearSolver::kSparseCholesky}) {
      TissueState state = make_rest_state(model);
      StepSettings settings;
      settings.integrator = solver_choice;
      settings.dt = dt;
      settings.implicit.linear_solver = ls;
      StepWorkspace ws;
      const double e0 = compute_energy(model, state, in).total();
      double e_max = -1e300;
      for (int i = 0; i < 400; ++i) {
        const StepReport rep = step(model, state, in, settings, ws);
        REQUIRE((rep.flags & kStepNonFinite) == 0);
        e_max = std::max(e_max, compute_energy(model, state, in).total());
      }
      // energy never rises above the start (gravity only does work as the lattice sags) ...
      CHECK(e_max <= e0 + 1e-12 * std::abs(e0));
      // ... and the sag is bounded by the static solution's scale (mg / k per layer: < 1 mm)
      CHECK(max_displacement(model, state) < 1e-3);
      CHECK(state_is_finite(state));
    }
  }
  // the same step blows up an explicit integrator, so the case is genuinely stiff
  TissueState state = make_rest_state(model);
  state.pos.back().z += 1e-4;
  StepSettings explicit_settings;
  explicit_settings.integrator = Integrator::kSymplecticEuler;
  explicit_settings.dt = dt;
  StepWorkspace ws;
  for (int i = 0; i < 50; ++i) step(model, state, in, explicit_settings, ws);
  CHECK((!state_is_finite(state) || max_displacement(model, state) > 1.0));
}

TEST_CASE("implicit Euler converges to the static sag of a lattice") {
  TissueModel model = test::uniform_lattice(5, 3, 3, 0.01, 1e-3, 2e3, true, 0.5);
  StepInputs in;
  TissueState dynamic = make_rest_state(model);
  StepSettings settings;
  settings.integrator = Integrator::kImplicitEuler;
  settings.dt = 0.01;
  StepWorkspace ws;
  for (int i = 0; i < 500; ++i) step(model, dynamic, in, settings, ws);
  TissueState stat = make_rest_state(model);
  const StaticSolveReport rep = solve_static(model, stat, in);
  REQUIRE(rep.converged);
  double diff = 0.0, sag = 0.0;
  for (std::size_t i = 0; i < stat.pos.size(); ++i) {
    diff = std::max(diff, norm(stat.pos[i] - dynamic.pos[i]));
    sag = std::max(sag, norm(stat.pos[i] - model.node_rest_pos[i]));
  }
  CHECK(sag > 1e-5);
  CHECK(diff / sag < 1e-3);
}
