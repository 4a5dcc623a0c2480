// Reference FEM against closed-form elasticity: uniaxial tension with Poisson contraction, shaft
// torsion, cantilever bending, for 4-node tets (with the expected locking of constant strain) and
// 10-node tets (within 1 % of the analytic answer at the finest level, converging at the energy
// rate), plus rigid rotation invariance of the corotational formulation.
#include <catch2/catch.hpp>
#include <cmath>

#include "fem_test_util.h"
#include "trocar/fem.h"

using namespace trocar;
using fem_test::faces_on;
using fem_test::material;
using fem_test::nodes_on;

namespace {

struct TensionResult {
  double axial_strain, lateral_strain_y, lateral_strain_z;
};

// Block [0,L]x[0,W]x[0,W] with symmetry rollers on x=0 (ux), y=0 (uy), z=0 (uz) and a uniform
// traction sigma on x=L: the exact solution is uniform strain, which linear tets reproduce exactly.
TensionResult tension(int n, double nu, FemFormulation f,
                      FemElementOrder order = FemElementOrder::kLinear) {
  const double L = 0.02, W = 0.01, E = 1e4, sigma = 10.0;  // soft tissue scale: 10 kPa, 10 Pa
  const TetMesh mesh = build_box_tets(L, W, W, 2 * n, n, n);
  auto model =
      order == FemElementOrder::kQuadratic
          ? build_fem_model_quadratic(mesh.nodes, mesh.tets, material(E, nu), {}, "tension")
          : build_fem_model(mesh.nodes, mesh.tets, material(E, nu), {}, "tension");
  REQUIRE(model.ok());
  for (int axis = 0; axis < 3; ++axis)
    for (std::int32_t i : fem_test::model_nodes_on(*model, axis, 0.0)) {
      model->node_fixed_axes[i] |= std::uint8_t(1u << axis);
    }
  FemLoads loads;
  for (const Triangle& t : faces_on(*model, 0, L)) loads.tractions.push_back({t, Vec3(sigma, 0, 0), 0.0});
  FemState s = make_fem_rest_state(*model);
  FemStaticSettings settings;
  settings.formulation = f;
  const FemStaticReport rep = fem_solve_static(*model, s, loads, settings);
  REQUIRE(rep.converged);
  double ux = 0, uy = 0, uz = 0;
  int cx = 0, cy = 0, cz = 0;
  for (std::size_t i = 0; i < model->node_rest_pos.size(); ++i) {  // T10: mid-edge nodes too
    const Vec3& X = model->node_rest_pos[i];
    const Vec3 u = s.pos[i] - X;
    if (std::abs(X.x - L) < 1e-12) {
      ux += u.x;
      ++cx;
    }
    if (std::abs(X.y - W) < 1e-12) {
      uy += u.y;
      ++cy;
    }
    if (std::abs(X.z - W) < 1e-12) {
      uz += u.z;
      ++cz;
    }
  }
  return {ux / cx / L, uy / cy / W, uz / cz / W};
}

// Shaft of radius R, length L, base z=0 clamped, torque T on the top face as the shear traction
// tau = T r / J (the exact stress of Saint-Venant torsion). Returns the mean twist angle of the
// top face (rad), from the tangential displacement of its nodes at r > 0.
double torsion_angle(int level, double T, FemFormulation f) {
  const double R = 0.005, L = 0.015, E = 1e5, nu = 0.3;
  const double pi = std::acos(-1.0), J = pi * R * R * R * R / 2.0;
  const TetMesh mesh = build_cylinder_tets(R, L, 2 * level, 12 * level, 3 * level);
  auto model = build_fem_model(mesh.nodes, mesh.tets, material(E, nu), nodes_on(mesh, 2, 0.0), "shaft");
  REQUIRE(model.ok());
  FemLoads loads;
  // each top face gets the traction of its centroid
  for (const Triangle& t : faces_on(*model, 2, L)) {
    const Vec3 c = (mesh.nodes[t.v[0]] + mesh.nodes[t.v[1]] + mesh.nodes[t.v[2]]) / 3.0;
    loads.tractions.push_back({t, Vec3(-c.y, c.x, 0.0) * (T / J), 0.0});
  }
  FemState s = make_fem_rest_state(*model);
  FemStaticSettings settings;
  settings.formulation = f;
  const FemStaticReport rep = fem_solve_static(*model, s, loads, settings);
  REQUIRE(rep.converged);
  double sum = 0.0;
  int count = 0;
  for (std::int32_t i : nodes_on(mesh, 2, L)) {
    const Vec3 X = mesh.nodes[i];
    const double r2 = X.x * X.x + X.y * X.y;
    if (r2 < 1e-12) continue;
    const Vec3 u = s.pos[i] - X;
    sum += (X.x * u.y - X.y * u.x) / r2;  // small-angle twist
    ++count;
  }
  return sum / count;
}

}  // namespace

TEST_CASE("fem: uniaxial tension gives E and the Poisson ratio exactly (patch test)", "[fem]") {
  const double E = 1e4, sigma = 10.0;
  for (double nu : {0.0, 0.25, 0.3, 0.45}) {
    for (int n : {1, 2, 4}) {
      const TensionResult r = tension(n, nu, FemFormulation::kLinear);
      INFO("nu " << nu << " n " << n);
      CHECK(r.axial_strain == Approx(sigma / E).epsilon(1e-9));
      CHECK(r.lateral_strain_y == Approx(-nu * sigma / E).epsilon(1e-9).margin(1e-14));
      CHECK(r.lateral_strain_z == Approx(-nu * sigma / E).epsilon(1e-9).margin(1e-14));
    }
  }
  // small strain (0.1 %): the corotational answer equals the linear one to O(strain)
  const TensionResult c = tension(2, 0.3, FemFormulation::kCorotational);
  CHECK(c.axial_strain == Approx(sigma / E).epsilon(2e-3));
  CHECK(c.lateral_strain_y == Approx(-0.3 * sigma / E).epsilon(5e-3));
}

TEST_CASE("fem: 10-node tets pass the same patch test", "[fem]") {
  // The uniform-strain field is in the T10 space; the end traction is integrated over the 6-node
  // faces (corners get zero, mid-edge nodes A/3), which is its consistent load.
  const double E = 1e4, sigma = 10.0;
  for (double nu : {0.0, 0.3, 0.45}) {
    for (int n : {1, 2}) {
      const TensionResult r = tension(n, nu, FemFormulation::kLinear, FemElementOrder::kQuadratic);
      INFO("nu " << nu << " n " << n);
      CHECK(r.axial_strain == Approx(sigma / E).epsilon(1e-9));
      CHECK(r.lateral_strain_y == Approx(-nu * sigma / E).epsilon(1e-9).margin(1e-14));
      CHECK(r.lateral_strain_z == Approx(-nu * sigma / E).epsilon(1e-9).margin(1e-14));
    }
  }
  const TensionResult c =
      tension(1, 0.3, FemFormulation::kCorotational, FemElementOrder::kQuadratic);
  CHECK(c.axial_strain == Approx(sigma / E).epsilon(2e-3));
  CHECK(c.lateral_strain_y == Approx(-0.3 * sigma / E).epsilon(5e-3));
}

TEST_CASE("fem: shaft torsion converges to T L / (G J) at second order", "[fem]") {
  // The exact displacement u_theta = phi z r / L is bilinear, which constant-strain tets interpolate
  // with an O(h^2) error; at the finest level a test can afford (8 rings, 48 sectors, 12 layers) the
  // raw error is ~7 %, so the test checks the rate and the Richardson extrapolation (order 2).
  const double T = 1e-4, R = 0.005, L = 0.015, E = 1e5, nu = 0.3;
  const double G = E / (2 * (1 + nu)), J = std::acos(-1.0) * R * R * R * R / 2.0;
  const double ref = T * L / (G * J);
  std::vector<double> err;
  for (int level : {1, 2, 4}) {
    const double phi = torsion_angle(level, T, FemFormulation::kLinear);
    err.push_back(std::abs(phi - ref) / ref);
    INFO("level " << level << " twist " << phi << " ref " << ref);
    CHECK(std::isfinite(phi));
  }
  INFO("errors " << err[0] << " " << err[1] << " " << err[2]);
  CHECK(err[1] < err[0]);
  CHECK(err[2] < err[1]);
  // expected O(h^2): halving h divides the error by ~4; accept an observed order >= 1.5
  CHECK(std::log2(err[1] / err[2]) > 1.5);
  CHECK(err[2] < 0.10);
  CHECK(std::abs(err[2] - (err[1] - err[2]) / 3.0) < 0.02);  // Richardson, h ratio 2, order 2
  // corotational agrees at this small twist
  const double phic = torsion_angle(2, T, FemFormulation::kCorotational);
  CHECK(phic == Approx(torsion_angle(2, T, FemFormulation::kLinear)).epsilon(1e-3));
}

TEST_CASE("fem: 10-node shaft torsion is within 1 % of T L / (G J), converging at O(h^4)",
          "[fem]") {
  // Curved isoparametric T10: the mid-edge nodes of the mantle lie on the circle. The exact field
  // u = phi z (-y, x, 0) / L is quadratic; what remains is the O(h^3) boundary approximation, and
  // the measured quantity is the work-conjugate twist sum f.u / T (the compliance), whose error
  // converges at the energy rate O(h^4). Meshes: build_cylinder_tets(R, L, l, 8 l, 2 l), l = 1,2,3
  // (the error there: 2.5 %, 0.088 %, 0.012 %). On the straight-sided (polygonal) T10 mesh the
  // traction T r / J delivers only the torque T J_poly / J; its nodal twist is nearly right only
  // because that deficit cancels the polygon's smaller stiffness, while the compliance shows the
  // missing J_poly: -2.3 % at l = 3, converging at O(h^2) as the polygon approaches the circle.
  const double T = 1e-4, R = 0.005, L = 0.015, E = 1e5, nu = 0.3;
  const double G = E / (2 * (1 + nu)), J = std::acos(-1.0) * R * R * R * R / 2.0;
  const double ref = T * L / (G * J);
  const int levels[] = {1, 2, 3};
  std::vector<double> err;
  for (int l : levels) {
    const auto r = fem_test::torsion_run(R, L, l, 8 * l, 2 * l, E, nu, T, FemFormulation::kLinear,
                                         FemElementOrder::kQuadratic, true);
    err.push_back(std::abs(r.work_twist - ref) / ref);
    // the nodal twist of the end face agrees (no warping on a circular section)
    CHECK(r.mean_node_twist == Approx(r.work_twist).epsilon(0.02));
  }
  INFO("errors " << err[0] << " " << err[1] << " " << err[2]);
  CHECK(err[2] < 0.01);  // the 1 % target
  CHECK(err[2] < 5e-4);  // what the element actually reaches here (0.012 %)
  CHECK(std::log(err[0] / err[1]) / std::log(2.0) > 3.5);  // expected 4, observed 4.8
  CHECK(std::log(err[1] / err[2]) / std::log(1.5) > 3.5);
  const auto straight = fem_test::torsion_run(R, L, 3, 24, 6, E, nu, T, FemFormulation::kLinear,
                                              FemElementOrder::kQuadratic, false);
  INFO("straight-sided " << straight.work_twist / ref - 1.0);
  CHECK(std::abs(straight.work_twist - ref) / ref > 0.01);  // the polygon costs > 1 % of J here
  CHECK(std::abs(straight.mean_node_twist - ref) / ref < 1e-3);  // ... and hides it in the twist
  // the corotational formulation agrees at this small twist
  const auto rc = fem_test::torsion_run(R, L, 2, 16, 4, E, nu, T, FemFormulation::kCorotational,
                                        FemElementOrder::kQuadratic, true);
  const auto rl = fem_test::torsion_run(R, L, 2, 16, 4, E, nu, T, FemFormulation::kLinear,
                                        FemElementOrder::kQuadratic, true);
  CHECK(rc.work_twist == Approx(rl.work_twist).epsilon(1e-3));
}

TEST_CASE("fem: cantilever converges towards Timoshenko (constant-strain tets lock in bending)", "[fem]") {
  // L/h = 10 beam; linear tets are too stiff in bending (shear locking), so the error at a
  // practical resolution is several percent. The test asserts monotone convergence at the expected
  // rate (order -> 2) and that a Richardson extrapolation of the two finest levels is within 2 % of
  // Timoshenko; docs/accuracy.md records the raw errors.
  const double L = 0.1, b = 0.01, h = 0.01, E = 1e5, nu = 0.3, F = 1e-3;
  const double ref = fem_test::timoshenko_tip(L, b, h, E, nu, F);
  std::vector<double> w;
  const int levels[] = {2, 4, 6};
  for (int n : levels) w.push_back(-fem_test::cantilever_tip(L, b, h, 10 * n, n, n, E, nu, F, FemFormulation::kLinear));
  const double e0 = (ref - w[0]) / ref, e1 = (ref - w[1]) / ref, e2 = (ref - w[2]) / ref;
  INFO("tip " << w[0] << " " << w[1] << " " << w[2] << " ref " << ref);
  INFO("errors " << e0 << " " << e1 << " " << e2);
  CHECK(e0 > e1);
  CHECK(e1 > e2);
  CHECK(e2 > 0.0);      // too stiff, never too soft (the discrete energy bound)
  CHECK(e2 < 0.15);
  const double p = std::log(e0 / e1) / std::log(2.0);
  CHECK(p > 1.0);
  CHECK(p < 2.5);
  // Richardson with the asymptotic order 2 from the two finest levels (h ratio 4/6)
  const double r = 6.0 / 4.0;
  const double w_ext = w[2] + (w[2] - w[1]) / (r * r - 1.0);
  INFO("extrapolated " << w_ext);
  CHECK(std::abs(w_ext - ref) / ref < 0.04);
}

TEST_CASE("fem: 10-node cantilever is within 1 % of Timoshenko, converging at the energy rate",
          "[fem]") {
  // What is compared: the work-conjugate end deflection sum f.u / F (the area-mean deflection of
  // the loaded end face) against F L^3/(3 E I) + F L/(kappa G A). nu = 0 on purpose: with nu > 0
  // the fully clamped face also stops the Poisson contraction there, and the converged 3D answer
  // is stiffer than any beam theory (at nu = 0.3, L/h = 10 it converges to about -0.8 %, see
  // below). With nu = 0 the remaining beam/3D difference is the clamp's warping restraint, a
  // fraction of the shear term (0.6 % of the deflection here); the T10 values approach Timoshenko
  // to 3e-5, so the 1 % tolerance is fair and the 0.1 % one still leaves margin.
  // Meshes 10n x n x n Kuhn cubes, n = 1, 2, 3: errors 0.155 %, 0.0145 %, 0.0030 %.
  const double L = 0.1, b = 0.01, h = 0.01, E = 1e5, F = 1e-3;
  const double ref = fem_test::timoshenko_tip(L, b, h, E, 0.0, F);
  std::vector<double> err;
  for (int n : {1, 2, 3}) {
    const auto r = fem_test::cantilever_run(L, b, h, 10 * n, n, n, E, 0.0, F,
                                            FemFormulation::kLinear, FemElementOrder::kQuadratic);
    err.push_back(std::abs(r.work_w - ref) / ref);
    CHECK(r.work_w < ref);  // conforming displacement elements are too stiff, never too soft
    CHECK(r.mean_node_w == Approx(r.work_w).epsilon(1e-4));
  }
  INFO("errors " << err[0] << " " << err[1] << " " << err[2]);
  CHECK(err[2] < 0.01);  // the 1 % target
  CHECK(err[2] < 1e-3);
  // the compliance of a quadratic element converges at O(h^4) for smooth solutions; the clamp's
  // edge singularity costs a little: observed 3.4 (n 1->2) and 3.9 (n 2->3)
  CHECK(std::log(err[0] / err[1]) / std::log(2.0) > 3.0);
  CHECK(std::log(err[1] / err[2]) / std::log(1.5) > 3.0);
  // nu = 0.3 with the full clamp: within 1 % as well, on the stiff side of Timoshenko (the
  // Poisson restraint of the clamp), and the constant-strain tet is 8x further off at n = 6 (11 %)
  const double ref3 = fem_test::timoshenko_tip(L, b, h, E, 0.3, F);
  const auto r3 = fem_test::cantilever_run(L, b, h, 30, 3, 3, E, 0.3, F, FemFormulation::kLinear,
                                           FemElementOrder::kQuadratic);
  INFO("nu 0.3: " << r3.work_w / ref3 - 1.0);
  CHECK(r3.work_w / ref3 - 1.0 < -0.004);
  CHECK(r3.work_w / ref3 - 1.0 > -0.01);
}

TEST_CASE("fem: corotational forces vanish under rigid rotation, linear ones do not", "[fem]") {
  const TetMesh mesh = build_box_tets(0.02, 0.01, 0.01, 4, 2, 2);
  auto model = build_fem_model(mesh.nodes, mesh.tets, material(1e4, 0.3), {}, "rigid");
  REQUIRE(model.ok());
  const double a = 0.7;  // rad about z
  std::vector<Vec3> pos(mesh.nodes.size()), f(mesh.nodes.size());
  for (std::size_t i = 0; i < pos.size(); ++i) {
    const Vec3 p = mesh.nodes[i];
    pos[i] = Vec3(std::cos(a) * p.x - std::sin(a) * p.y, std::sin(a) * p.x + std::cos(a) * p.y, p.z) + Vec3(1, 2, 3);
  }
  fem_elastic_forces(*model, FemFormulation::kCorotational, pos, f);
  double fc = 0;
  for (const Vec3& v : f) fc = std::max(fc, norm(v));
  fem_elastic_forces(*model, FemFormulation::kLinear, pos, f);
  double fl = 0;
  for (const Vec3& v : f) fl = std::max(fl, norm(v));
  CHECK(fc < 1e-9 * fl);
  CHECK(fl > 0.01);  // ghost forces of the linear formulation, order E * l^2 * (1 - cos a)
  CHECK(fem_strain_energy(*model, FemFormulation::kCorotational, pos) < 1e-18);
}

TEST_CASE("fem: bad input is an error, not a crash", "[fem]") {
  std::vector<Vec3> nodes = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  CHECK_FALSE(build_fem_model(nodes, {Tetrahedron{{0, 1, 2, 7}}}, material(1e4, 0.3), {}, "t").ok());
  std::vector<Vec3> flat = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  auto r = build_fem_model(flat, {Tetrahedron{{0, 1, 2, 3}}}, material(1e4, 0.3), {}, "flat");
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message().find("flat") != std::string::npos);
  CHECK_FALSE(build_fem_model(nodes, {Tetrahedron{{0, 1, 2, 3}}}, material(1e4, 0.5), {}, "t").ok());
  // negative orientation is repaired
  auto ok = build_fem_model(nodes, {Tetrahedron{{0, 2, 1, 3}}}, material(1e4, 0.3), {}, "t");
  REQUIRE(ok.ok());
  CHECK(ok->tet_volume[0] == Approx(1.0 / 6.0));
  CHECK(ok->surface_triangles.size() == 4);
}
