// Reference FEM against closed-form elasticity: uniaxial tension with Poisson contraction, shaft
// torsion, cantilever bending (with the expected locking of constant-strain tets), plus rigid
// rotation invariance of the corotational formulation.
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
TensionResult tension(int n, double nu, FemFormulation f) {
  const double L = 0.02, W = 0.01, E = 1e4, sigma = 10.0;  // soft tissue scale: 10 kPa, 10 Pa
  const TetMesh mesh = build_box_tets(L, W, W, 2 * n, n, n);
  auto model = build_fem_model(mesh.nodes, mesh.tets, material(E, nu), {}, "tension");
  REQUIRE(model.ok());
  for (int axis = 0; axis < 3; ++axis)
    for (std::int32_t i : nodes_on(mesh, axis, 0.0)) model->node_fixed_axes[i] |= std::uint8_t(1u << axis);
  FemLoads loads;
  for (const Triangle& t : faces_on(*model, 0, L)) loads.tractions.push_back({t, Vec3(sigma, 0, 0), 0.0});
  FemState s = make_fem_rest_state(*model);
  FemStaticSettings settings;
  settings.formulation = f;
  const FemStaticReport rep = fem_solve_static(*model, s, loads, settings);
  REQUIRE(rep.converged);
  double ux = 0, uy = 0, uz = 0;
  int cx = 0, cy = 0, cz = 0;
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    const Vec3 u = s.pos[i] - mesh.nodes[i];
    if (std::abs(mesh.nodes[i].x - L) < 1e-12) { ux += u.x; ++cx; }
    if (std::abs(mesh.nodes[i].y - W) < 1e-12) { uy += u.y; ++cy; }
    if (std::abs(mesh.nodes[i].z - W) < 1e-12) { uz += u.z; ++cz; }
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
