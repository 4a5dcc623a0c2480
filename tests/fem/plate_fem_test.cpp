// Morley Kirchhoff plate against closed forms: the cantilever strip and square plates under
// uniform pressure (Timoshenko & Woinowsky-Krieger coefficients).
#include <catch2/catch.hpp>
#include <cmath>

#include "trocar/plate_fem.h"

using namespace trocar;

namespace {

Material plate_material(double nu) {
  Material m;
  m.name = "plate";
  m.young_modulus = 1e11;  // Pa (= 1e7 N/cm^2, the dissertation's §6.4.1 plate)
  m.poisson_ratio = nu;
  m.density = 1000.0;
  m.thickness = 0.001;     // m
  return m;
}

// Strip L x b clamped at x = 0, total force F (N, downward) at the free edge x = L, split over the
// edge nodes by the trapezoid rule. Returns the mean tip deflection (m, positive = down).
double strip_tip(int nx, int ny, double nu, double F) {
  const double L = 0.32, b = 0.04;
  PlateProblem p;
  build_plate_rect_mesh(L, b, nx, ny, &p.nodes, &p.triangles);
  p.material = plate_material(nu);
  for (int j = 0; j <= ny; ++j) {
    p.clamped_nodes.push_back(j * (nx + 1));
    const double share = (j == 0 || j == ny) ? 0.5 / ny : 1.0 / ny;
    p.point_loads.push_back({j * (nx + 1) + nx, -F * share});
  }
  auto s = solve_plate(p);
  REQUIRE(s.ok());
  double sum = 0.0;
  for (int j = 0; j <= ny; ++j) sum += s->deflection[j * (nx + 1) + nx];
  return -sum / (ny + 1);
}

// Square plate of side a under uniform downward pressure q; clamped or simply supported on all
// four edges. Returns the centre deflection (m, positive = down).
double square_centre(int n, bool clamped, double q) {
  const double a = 0.2;
  PlateProblem p;
  build_plate_rect_mesh(a, a, n, n, &p.nodes, &p.triangles);
  p.material = plate_material(0.3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      if (i == 0 || j == 0 || i == n || j == n) {
        (clamped ? p.clamped_nodes : p.supported_nodes).push_back(i + j * (n + 1));
      }
    }
  p.pressure = -q;
  auto s = solve_plate(p);
  REQUIRE(s.ok());
  return -s->deflection[n / 2 + (n / 2) * (n + 1)];
}

}  // namespace

TEST_CASE("plate: cantilever strip with nu = 0 matches F L^3 / (3 D b)", "[plate]") {
  // With nu = 0 a w(x)-only cubic satisfies every Kirchhoff equation and free-edge condition, so
  // w_tip = F L^3 / (3 D b) is the exact plate answer (D = E h^3 / 12 then equals E I / b).
  const double F = 0.01, L = 0.32, b = 0.04;
  const double D = plate_bending_stiffness(plate_material(0.0));
  const double ref = F * L * L * L / (3.0 * D * b);
  std::vector<double> err;
  for (int n : {4, 8, 16}) {
    const double w = strip_tip(2 * n, n / 4 + 1, 0.0, F);
    err.push_back(std::abs(w - ref) / ref);
  }
  INFO("errors " << err[0] << " " << err[1] << " " << err[2]);
  CHECK(err[2] <= err[0]);
  CHECK(err[2] < 0.01);
}

TEST_CASE("plate: cantilever strip with nu = 0.3 lies between beam and cylindrical bending", "[plate]") {
  // With nu != 0 the clamp suppresses anticlastic curvature locally: the answer lies between the
  // cylindrical-bending value F L^3 / (3 D b) (D = E h^3 / (12 (1 - nu^2))) and the narrow-beam
  // value F L^3 / (3 E I), closer to the beam for a strip 8x longer than wide.
  const double F = 0.01, L = 0.32, b = 0.04, h = 0.001, E = 1e11;
  const double w_plate = F * L * L * L / (3.0 * plate_bending_stiffness(plate_material(0.3)) * b);
  const double w_beam = F * L * L * L / (3.0 * E * b * h * h * h / 12.0);
  const double w = strip_tip(32, 5, 0.3, F);
  INFO("w " << w << " cylindrical " << w_plate << " beam " << w_beam);
  CHECK(w > w_plate);
  CHECK(w < w_beam * 1.001);
}

TEST_CASE("plate: square plates under pressure converge to Timoshenko's coefficients", "[plate]") {
  // w_centre = alpha q a^4 / D with alpha = 0.00406235 (simply supported) and 0.00126532 (clamped),
  // Timoshenko & Woinowsky-Krieger, Theory of Plates and Shells, tables 8 and 35.
  const double q = 10.0, a = 0.2;
  const double D = plate_bending_stiffness(plate_material(0.3));
  for (bool clamped : {false, true}) {
    const double alpha = clamped ? 0.00126532 : 0.00406235;
    const double ref = alpha * q * a * a * a * a / D;
    std::vector<double> err;
    for (int n : {16, 32, 64}) err.push_back(std::abs(square_centre(n, clamped, q) - ref) / ref);
    INFO((clamped ? "clamped" : "simply supported") << " errors " << err[0] << " " << err[1] << " " << err[2]);
    CHECK(err[1] < err[0]);
    CHECK(err[2] < err[1]);
    CHECK(std::log2(err[1] / err[2]) > 1.5);  // Morley: O(h^2) in deflection
    CHECK(err[2] < 0.01);
  }
}

TEST_CASE("plate: bad input gives errors", "[plate]") {
  PlateProblem p;
  build_plate_rect_mesh(1, 1, 2, 2, &p.nodes, &p.triangles);
  p.material = plate_material(0.3);
  CHECK_FALSE(solve_plate(p).ok());  // no supports: singular
  p.material.thickness = 0.0;
  CHECK_FALSE(solve_plate(p).ok());
  p.material.thickness = 0.001;
  p.clamped_nodes = {99};
  CHECK_FALSE(solve_plate(p).ok());
}
