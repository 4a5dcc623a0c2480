// A self-equilibrated preload (node preloads summing to zero) must not move anything.
#include <catch2/catch.hpp>

#include <cmath>

#include "test_models.h"

using namespace trocar;

TEST_CASE("a cube whose node preloads sum to zero stays at rest under every integrator") {
  // One lattice cell: 12 edges with tension P, 12 face diagonals Q, 4 body diagonals R.
  // At a corner: 3 edges give P (1,1,1), 3 face diagonals Q/sqrt2 (2,2,2), 1 body diagonal
  // R/sqrt3 (1,1,1), so the node balances when P + sqrt2 Q + R/sqrt3 = 0.
  TissueModel model = test::uniform_lattice(2, 2, 2, 0.02, 1e-3, 300.0, false);
  const double p = 2.0, q = -0.5;
  const double r = -std::sqrt(3.0) * (p + std::sqrt(2.0) * q);
  for (std::size_t e = 0; e < model.spring_nodes.size(); ++e) {
    switch (model.spring_role[e]) {
      case SpringRole::kStructural: model.spring_preload[e] = p; break;
      case SpringRole::kShear: model.spring_preload[e] = q; break;
      case SpringRole::kBodyDiagonal: model.spring_preload[e] = r; break;
      default: FAIL("unexpected spring role");
    }
  }
  REQUIRE(model.spring_nodes.size() == 12 + 12 + 4);
  for (const Vec3& f : rest_preload_imbalance(model)) CHECK(norm(f) < 1e-12);

  // node damping 0.5 N*s/m (500 1/s per unit mass) makes the printed forward Euler stable
  // (T < c / omega^2 with omega_max^2 ~ 4.2e6 1/s^2); without it the scheme amplifies round-off.
  for (auto& d : model.node_damping) d = 0.5;
  StepInputs in;
  in.gravity = {0, 0, 0};
  for (Integrator integ : {Integrator::kForwardEulerWang, Integrator::kSymplecticEuler,
                           Integrator::kVelocityVerlet, Integrator::kImplicitEuler}) {
    TissueState state = make_rest_state(model);
    StepSettings settings;
    settings.integrator = integ;
    settings.dt = 1e-4;
    StepWorkspace ws;
    for (int i = 0; i < 2000; ++i) step(model, state, in, settings, ws);
    double moved = 0.0;
    for (std::size_t i = 0; i < state.pos.size(); ++i)
      moved = std::max(moved, norm(state.pos[i] - model.node_rest_pos[i]));
    INFO(integrator_name(integ));
    CHECK(moved < 1e-12);
  }
}

TEST_CASE("an unbalanced preload does move the nodes (the test above can fail)") {
  TissueModel model = test::uniform_lattice(2, 2, 2, 0.02, 1e-3, 300.0, false);
  for (auto& p : model.spring_preload) p = 1.0;
  StepInputs in;
  in.gravity = {0, 0, 0};
  TissueState state = make_rest_state(model);
  StepSettings settings;
  StepWorkspace ws;
  settings.dt = 1e-4;
  for (int i = 0; i < 100; ++i) step(model, state, in, settings, ws);
  double moved = 0.0;
  for (std::size_t i = 0; i < state.pos.size(); ++i)
    moved = std::max(moved, norm(state.pos[i] - model.node_rest_pos[i]));
  CHECK(moved > 1e-6);
}
