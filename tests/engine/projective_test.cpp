// Integrator::kProjective (engine/src/projective.cpp): converged, it gives the backward-Euler
// answer of the Newton integrator (preloads including k = 0 and P > k L, damping, attachments);
// changing attachment anchors does not refactor; a stiffer attachment does, once.
#include <catch2/catch.hpp>

#include <cmath>

#include "test_models.h"

using namespace trocar;

namespace {

// A lattice with preloads (tension and compression) and damping, some springs with k = 0 and a
// preload (a pure tension), gravity, and two attachments (a contact-like and a grasp-like spring on
// light nodes).
TissueModel awkward_lattice() {
  TissueModel m = test::uniform_lattice(5, 4, 3, 0.01, 2e-4, 40.0, true, 0.002);
  for (std::size_t e = 0; e < m.spring_nodes.size(); ++e) {
    m.spring_preload[e] = 0.02 * static_cast<double>(e % 5) - 0.03;  // -0.03 .. 0.05 N
    if (e % 17 == 3) {
      m.spring_stiffness[e] = 0.0;  // k = 0, P != 0
      m.spring_preload[e] = 0.02;
    }
  }
  for (double& d : m.node_damping) d = 1e-3;
  return m;
}

std::vector<Attachment> attachments(const TissueModel& m, double t) {
  std::vector<Attachment> a;
  const std::int32_t last = m.node_count() - 1;
  a.push_back({last, m.node_rest_pos[static_cast<std::size_t>(last)] + Vec3{0.0, 0.0, 0.004 * std::sin(20.0 * t)},
               Vec3{0.0, 0.0, 0.08 * std::cos(20.0 * t)}, 300.0, 0.05});
  a.push_back({last - 7, m.node_rest_pos[static_cast<std::size_t>(last - 7)] + Vec3{0.003, 0.0, 0.0}, Vec3{}, 80.0, 0.0});
  return a;
}

double max_diff(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, norm(a[i] - b[i]));
  return d;
}

}  // namespace

TEST_CASE("projective: converged, it agrees with Newton's backward Euler") {
  const TissueModel model = awkward_lattice();
  StepSettings newton;
  newton.integrator = Integrator::kImplicitEuler;
  newton.dt = 1e-3;
  newton.implicit.max_newton_iterations = 30;
  newton.implicit.newton_tolerance = 1e-10;
  newton.implicit.linear_solver = LinearSolver::kSparseCholesky;
  StepSettings proj = newton;
  proj.integrator = Integrator::kProjective;
  proj.projective.max_iterations = 400;
  proj.projective.tolerance = 1e-11;
  proj.projective.chebyshev_rho = 0.0;
  TissueState sn = make_rest_state(model), sp = make_rest_state(model);
  StepWorkspace wn, wp;
  double worst = 0.0, scale = 0.0;
  int iterations = 0;
  for (int i = 0; i < 200; ++i) {
    const std::vector<Attachment> att = attachments(model, 1e-3 * i);
    StepInputs in;
    in.attachments = att;
    const StepReport rn = step(model, sn, in, newton, wn);
    const StepReport rp = step(model, sp, in, proj, wp);
    INFO("step " << i << " newton residual " << rn.residual << " projective residual " << rp.residual);
    REQUIRE(rn.flags == kStepOk);
    REQUIRE(rp.flags == kStepOk);
    CHECK(rp.residual <= 1e-11);
    iterations += rp.newton_iterations;
    // start the next step of both from the same state, so the comparison is per step
    worst = std::max(worst, max_diff(sn.pos, sp.pos));
    for (std::size_t k = 0; k < sn.pos.size(); ++k) scale = std::max(scale, norm(sn.pos[k] - model.node_rest_pos[k]));
    sp = sn;
  }
  INFO("largest position difference " << worst << " m; largest displacement " << scale << " m; "
                                      << iterations / 200.0 << " iterations per step");
  CHECK(scale > 1e-3);
  CHECK(worst < 1e-8 * scale);
}

TEST_CASE("projective: a spring with P > k L and one with k = 0 converge to Newton's answer") {
  // node 1 between pinned nodes 0 and 2: spring 0-1 with P = 1.5 k L (Liu's rest length L - P/k is
  // negative), spring 1-2 with k = 0 and P = 1 N (a pure tension), an attachment pulling sideways
  TissueModel m;
  m.add_node({0, 0, 0}, 1e-3, NodeKind::kPinned);
  m.add_node({0.01, 0, 0}, 1e-4);
  m.add_node({0.02, 0, 0}, 1e-3, NodeKind::kPinned);
  m.add_spring(0, 1, 50.0, 1.5 * 50.0 * 0.01);
  m.add_spring(1, 2, 0.0, 1.0);
  StepSettings sn;
  sn.integrator = Integrator::kImplicitEuler;
  sn.implicit.max_newton_iterations = 50;
  sn.implicit.newton_tolerance = 1e-9;
  sn.implicit.linear_solver = LinearSolver::kSparseCholesky;
  StepSettings sp = sn;
  sp.integrator = Integrator::kProjective;
  sp.projective.max_iterations = 500;
  sp.projective.tolerance = 1e-10;
  TissueState a = make_rest_state(m), b = make_rest_state(m);
  StepWorkspace wa, wb;
  std::vector<Attachment> att{{1, Vec3{0.01, 0.004, 0.0}, Vec3{}, 20.0, 0.0}};
  StepInputs in;
  in.gravity = Vec3{};
  in.attachments = att;
  for (int i = 0; i < 50; ++i) {
    const StepReport ra = step(m, a, in, sn, wa);
    const StepReport rb = step(m, b, in, sp, wb);
    INFO("step " << i << " residuals " << ra.residual << " " << rb.residual);
    REQUIRE(ra.flags == kStepOk);
    REQUIRE(rb.flags == kStepOk);
    CHECK(norm(a.pos[1] - b.pos[1]) < 1e-8);
    b = a;
  }
  // it moves where the three forces balance: off the axis, pulled towards node 2 (l01 = 15 mm)
  CHECK(a.pos[1].y > 0.0);
  CHECK(a.pos[1].x > 0.01);
}

TEST_CASE("projective: moving anchors reuse the factor, a stiffer attachment refactors once") {
  const TissueModel model = test::uniform_lattice(4, 3, 3, 0.01, 1e-4, 30.0);
  StepSettings s;
  s.integrator = Integrator::kProjective;
  s.dt = 1e-3;
  TissueState state = make_rest_state(model);
  StepWorkspace ws;
  std::vector<Attachment> att(1);
  att[0].node = model.node_count() - 1;
  att[0].stiffness = 200.0;
  int factorizations = 0;
  for (int i = 0; i < 100; ++i) {
    att[0].anchor = model.node_rest_pos.back() + Vec3{0.0, 0.0, 0.0001 * i};
    StepInputs in;
    in.attachments = att;
    factorizations += step(model, state, in, s, ws).factorizations;
  }
  CHECK(factorizations == 1);  // the first step; anchors move, the matrix does not
  att[0].stiffness = 300.0;    // within the 2x reserve: no refactorization
  StepInputs in;
  in.attachments = att;
  CHECK(step(model, state, in, s, ws).factorizations == 0);
  att[0].stiffness = 1000.0;   // beyond it: once
  CHECK(step(model, state, in, s, ws).factorizations == 1);
  CHECK(step(model, state, in, s, ws).factorizations == 0);
  CHECK(state_is_finite(state));
}
