// Newton static solver on a preloaded cantilevered chain under gravity.
#include <catch2/catch.hpp>

#include <cmath>

#include "trocar/mesh_builders.h"
#include "trocar/static_solve.h"

using namespace trocar;

namespace {
// A chain with structural springs (tension P1) and flexion springs (compression P1/2), whose
// preloads balance at every free node: the last structural spring carries P1/2 so that the free
// end is balanced too. The first two nodes are pinned (a clamped end).
TissueModel preloaded_cantilever(int nodes, double length, double k_struct, double k_flex,
                                 double p1, double mass) {
  ChainDef def;
  def.node_count = nodes;
  def.length = length;
  def.flexion_springs = true;
  auto built = build_chain(def);
  REQUIRE(built.ok());
  TissueModel m = std::move(built.value());
  for (std::size_t i = 0; i < m.node_rest_pos.size(); ++i) m.node_mass[i] = mass;
  m.node_kind[0] = m.node_kind[1] = NodeKind::kPinned;
  const int last = nodes - 1;
  for (std::size_t e = 0; e < m.spring_nodes.size(); ++e) {
    if (m.spring_role[e] == SpringRole::kFlexion) {
      m.spring_stiffness[e] = k_flex;
      m.spring_preload[e] = -0.5 * p1;
    } else {
      m.spring_stiffness[e] = k_struct;
      m.spring_preload[e] = m.spring_nodes[e].b == last ? 0.5 * p1 : p1;
    }
  }
  return m;
}
}  // namespace

TEST_CASE("static solver: a preloaded cantilevered chain under gravity converges to 1e-9") {
  // P1 = 20 N on 1 cm springs is EI = P1 U^2 / 4 = 5e-4 N m^2; 50 mg per node gives q = 0.05 N/m
  // and an Euler-Bernoulli tip sag q L^4 / (8 EI) of about 1.6 cm: geometrically nonlinear. The
  // axial k (2e3 N/m) times position round-off (~3e-17 m) sets a residual floor near 1e-11 relative.
  TissueModel m = preloaded_cantilever(21, 0.2, 2e3, 1e2, 20.0, 5e-5);
  for (std::size_t i = 2; i < m.node_rest_pos.size(); ++i)
    CHECK(norm(rest_preload_imbalance(m)[i]) < 1e-9);
  TissueState s = make_rest_state(m);
  StepInputs in;
  const StaticSolveReport rep = solve_static(m, s, in);
  INFO("iterations " << rep.iterations << " relative residual " << rep.relative_residual);
  CHECK(rep.converged);
  CHECK(rep.relative_residual < 1e-9);
  // the tip sags downward, and by less than the chain length
  const double tip = s.pos.back().z;
  CHECK(tip < -1e-6);
  CHECK(tip > -0.2);
  // the sag is of the order of the Euler-Bernoulli estimate (the exact comparison is the
  // thesis validation case `strip-cantilever`)
  const double eb = 0.05 * std::pow(0.19, 4) / (8.0 * 5e-4);
  CHECK(-tip == Approx(eb).epsilon(0.5));
  // the sag grows monotonically along the chain
  for (std::size_t i = 2; i + 1 < s.pos.size(); ++i) CHECK(s.pos[i + 1].z <= s.pos[i].z + 1e-15);
}

TEST_CASE("static solver reports non-convergence honestly when the iteration cap is hit") {
  TissueModel m = preloaded_cantilever(21, 0.2, 2e3, 1e2, 20.0, 5e-5);
  TissueState s = make_rest_state(m);
  StepInputs in;
  StaticSolveSettings settings;
  settings.max_iterations = 1;
  settings.relative_tolerance = 1e-14;
  const StaticSolveReport rep = solve_static(m, s, in, settings);
  CHECK_FALSE(rep.converged);
  CHECK(rep.relative_residual > 1e-14);
}
