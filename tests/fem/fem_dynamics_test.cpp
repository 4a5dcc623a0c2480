// Implicit-Euler dynamics of the reference FEM: settles to the static answer, survives inverted
// elements and near-incompressibility without NaN.
#include <catch2/catch.hpp>
#include <cmath>

#include "fem_test_util.h"
#include "trocar/fem.h"

using namespace trocar;
using fem_test::material;
using fem_test::nodes_on;

TEST_CASE("fem: damped implicit Euler settles on the static solution", "[fem]") {
  const TetMesh mesh = build_box_tets(0.04, 0.01, 0.01, 8, 2, 2);
  for (FemFormulation f : {FemFormulation::kLinear, FemFormulation::kCorotational}) {
    auto model = build_fem_model(mesh.nodes, mesh.tets, material(5e4, 0.3), nodes_on(mesh, 0, 0.0), "beam");
    REQUIRE(model.ok());
    model->rayleigh_alpha = 20.0;  // 1/s, heavy damping so 2 s of simulated time settle
    FemLoads loads;
    loads.body_acceleration = Vec3(0, 0, -9.81);
    FemState stat = make_fem_rest_state(*model);
    FemStaticSettings ss;
    ss.formulation = f;
    REQUIRE(fem_solve_static(*model, stat, loads, ss).converged);

    FemState dyn = make_fem_rest_state(*model);
    FemWorkspace ws;
    FemStepSettings st;
    st.formulation = f;
    st.dt = 0.005;
    for (int k = 0; k < 400; ++k) {
      const StepReport rep = fem_step(*model, dyn, loads, st, ws);
      REQUIRE(rep.flags == kStepOk);
    }
    const std::int32_t tip = static_cast<std::int32_t>(mesh.nodes.size()) - 1;
    INFO(fem_formulation_name(f) << " static " << stat.pos[tip].z << " dynamic " << dyn.pos[tip].z);
    CHECK(dyn.pos[tip].z - mesh.nodes[tip].z ==
          Approx(stat.pos[tip].z - mesh.nodes[tip].z).epsilon(1e-3));
  }
}

TEST_CASE("fem: CG and Cholesky steps agree", "[fem]") {
  const TetMesh mesh = build_box_tets(0.03, 0.01, 0.01, 6, 2, 2);
  auto model = build_fem_model(mesh.nodes, mesh.tets, material(5e4, 0.3), nodes_on(mesh, 0, 0.0), "beam");
  REQUIRE(model.ok());
  FemLoads loads;
  loads.body_acceleration = Vec3(0, 0, -9.81);
  FemState a = make_fem_rest_state(*model), b = a;
  FemWorkspace wa, wb;
  FemStepSettings sa, sb;
  sb.linear_solver = LinearSolver::kConjugateGradient;
  sb.cg_tolerance = 1e-12;
  sb.max_cg_iterations = 2000;
  for (int k = 0; k < 20; ++k) {
    REQUIRE(fem_step(*model, a, loads, sa, wa).flags == kStepOk);
    REQUIRE(fem_step(*model, b, loads, sb, wb).flags == kStepOk);
  }
  const std::size_t tip = mesh.nodes.size() - 1;
  CHECK(b.pos[tip].z == Approx(a.pos[tip].z).epsilon(1e-6));
}

TEST_CASE("fem: an inverted element recovers under corotational dynamics", "[fem]") {
  // One tet whose apex is pushed through the opposite face: det F < 0. With the reflection fix the
  // element pushes the apex back instead of producing NaN or settling inverted.
  std::vector<Vec3> nodes = {{0, 0, 0}, {0.01, 0, 0}, {0, 0.01, 0}, {0, 0, 0.01}};
  auto model = build_fem_model(nodes, {Tetrahedron{{0, 1, 2, 3}}}, material(1e4, 0.3), {0, 1, 2}, "tet");
  REQUIRE(model.ok());
  model->rayleigh_alpha = 50.0;
  FemState s = make_fem_rest_state(*model);
  s.pos[3] = Vec3(0.002, 0.002, -0.004);
  REQUIRE(fem_inverted_count(*model, s.pos) == 1);
  FemWorkspace ws;
  FemStepSettings st;
  st.dt = 1e-3;
  for (int k = 0; k < 2000; ++k) {
    const StepReport rep = fem_step(*model, s, {}, st, ws);
    REQUIRE((rep.flags & kStepNonFinite) == 0);
  }
  CHECK(fem_inverted_count(*model, s.pos) == 0);
  CHECK(norm(s.pos[3] - nodes[3]) < 1e-4);
}

TEST_CASE("fem: a crushed block (many inverted tets) stays finite and re-inflates", "[fem]") {
  const TetMesh mesh = build_box_tets(0.01, 0.01, 0.01, 3, 3, 3);
  auto model = build_fem_model(mesh.nodes, mesh.tets, material(1e4, 0.3), nodes_on(mesh, 2, 0.0), "block");
  REQUIRE(model.ok());
  model->rayleigh_alpha = 30.0;
  FemState s = make_fem_rest_state(*model);
  for (std::size_t i = 0; i < s.pos.size(); ++i) s.pos[i].z = -0.5 * mesh.nodes[i].z;  // mirrored
  REQUIRE(fem_inverted_count(*model, s.pos) > 0);
  FemWorkspace ws;
  FemStepSettings st;
  st.dt = 1e-3;
  for (int k = 0; k < 3000; ++k) REQUIRE((fem_step(*model, s, {}, st, ws).flags & kStepNonFinite) == 0);
  CHECK(fem_inverted_count(*model, s.pos) == 0);
  double err = 0.0;
  for (std::size_t i = 0; i < s.pos.size(); ++i) err = std::max(err, norm(s.pos[i] - mesh.nodes[i]));
  CHECK(err < 1e-3);
}

TEST_CASE("fem: nu = 0.499 runs without NaN (and locks, as linear tets do)", "[fem]") {
  const double L = 0.05, b = 0.01, h = 0.01, E = 1e4, F = 1e-4;
  const double w_499 = -fem_test::cantilever_tip(L, b, h, 10, 2, 2, E, 0.499, F, FemFormulation::kLinear);
  const double w_030 = -fem_test::cantilever_tip(L, b, h, 10, 2, 2, E, 0.3, F, FemFormulation::kLinear);
  const double w_cor = -fem_test::cantilever_tip(L, b, h, 10, 2, 2, E, 0.499, F, FemFormulation::kCorotational);
  CHECK(std::isfinite(w_499));
  CHECK(std::isfinite(w_cor));
  CHECK(w_499 > 0.0);
  // volumetric locking: at nu -> 0.5 constant-strain tets become much stiffer than the beam
  // (whose E-B deflection barely depends on nu); documented, not a bug.
  INFO("tip nu=0.3 " << w_030 << " nu=0.499 " << w_499);
  CHECK(w_499 < 0.8 * w_030);
  // dynamic steps stay finite too
  const TetMesh mesh = build_box_tets(L, b, h, 10, 2, 2);
  auto model = build_fem_model(mesh.nodes, mesh.tets, material(E, 0.499), nodes_on(mesh, 0, 0.0), "inc");
  REQUIRE(model.ok());
  FemState s = make_fem_rest_state(*model);
  FemWorkspace ws;
  FemLoads loads;
  loads.body_acceleration = Vec3(0, 0, -9.81);
  FemStepSettings st;
  for (int k = 0; k < 200; ++k) REQUIRE(fem_step(*model, s, loads, st, ws).flags == kStepOk);
  CHECK(fem_inverted_count(*model, s.pos) == 0);
}
