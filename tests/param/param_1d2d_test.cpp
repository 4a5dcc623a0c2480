// Tests of the 1D/2D parameterization (trocar/param_1d2d.h, parameterize.h): closed forms against
// the worked numbers of the shared notes (thesis-ch4-ch5.md Sec. 4), identities, the Ch. 6 hard
// conditions, masses, flexion-spring topology, warnings and errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "trocar/mesh_builders.h"
#include "trocar/param_1d2d.h"
#include "trocar/parameterize.h"

using namespace trocar;

namespace {

Material plate_material(double nu = 0.3) {
  Material m;
  m.name = "test-plate";
  m.young_modulus = 1.0e6;
  m.poisson_ratio = nu;
  m.density = 1000.0;
  m.thickness = 1e-3;
  return m;
}

double preload_of(const TissueModel& m, SpringRole role) {
  for (std::int32_t s = 0; s < m.spring_count(); ++s)
    if (m.spring_role[static_cast<size_t>(s)] == role) return m.spring_preload[static_cast<size_t>(s)];
  return NAN;
}
double stiffness_of(const TissueModel& m, SpringRole role) {
  for (std::int32_t s = 0; s < m.spring_count(); ++s)
    if (m.spring_role[static_cast<size_t>(s)] == role) return m.spring_stiffness[static_cast<size_t>(s)];
  return NAN;
}

// nx x ny grid of 1 cm cells with its inner nodes jittered by up to 2 mm (deterministic), split
// into triangles with alternating diagonals or all the same way.
Result<TissueModel> jittered_grid(int nx, int ny, bool alternate_diagonals, const char* name) {
  std::vector<Vec3> nodes;
  std::vector<Triangle> tris;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const bool inner = i > 0 && j > 0 && i < nx - 1 && j < ny - 1;
      const double jx = inner ? 0.002 * std::sin(3.1 * i + 1.7 * j) : 0.0;
      const double jy = inner ? 0.002 * std::cos(2.3 * i - 0.7 * j) : 0.0;
      nodes.push_back(Vec3{0.01 * i + jx, 0.01 * j + jy, 0.0});
    }
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = j * nx + i, b = a + 1, c = a + nx + 1, d = a + nx;
      if (!alternate_diagonals || (i + j) % 2 == 0) {
        tris.push_back(Triangle{{a, b, c}});
        tris.push_back(Triangle{{a, c, d}});
      } else {
        tris.push_back(Triangle{{a, b, d}});
        tris.push_back(Triangle{{b, c, d}});
      }
    }
  return build_triangle_mesh(nodes, tris, name);
}

}  // namespace

TEST_CASE("scheme names round-trip", "[thesis][param]") {
  for (Scheme s : {Scheme::kNaive, Scheme::kVanGelder, Scheme::kWangCh4, Scheme::kWangCh5,
                   Scheme::kWangCh5Printed, Scheme::kWangCh6, Scheme::kWangCh7,
                   Scheme::kWangCh7Printed, Scheme::kBccUniform}) {
    Scheme back = Scheme::kNaive;
    REQUIRE(parse_scheme(scheme_name(s), &back));
    CHECK(back == s);
  }
  Scheme x;
  CHECK_FALSE(parse_scheme("wang-ch8", &x));
  CHECK(std::string(scheme_name(Scheme::kWangCh5Printed)) == "wang-ch5-printed");
}

TEST_CASE("1D wang-ch5 and wang-ch4 closed forms on a uniform chain", "[thesis][param]") {
  // worked numbers (notes Sec. 4): E = 1e6, b = h = 1e-3, U = 1e-2: EI = 8.3333e-8, EA = 1.
  Material m = plate_material();
  ChainDef def;
  def.node_count = 11;
  def.length = 0.1;
  auto chain = build_chain(def);
  REQUIRE(chain);
  TissueModel c5 = *chain;
  auto r5 = parameterize(c5, m, Scheme::kWangCh5);
  REQUIRE(r5);
  CHECK(preload_of(c5, SpringRole::kStructural) == Approx(3.3333333e-3).epsilon(1e-7));
  CHECK(preload_of(c5, SpringRole::kFlexion) == Approx(-1.6666667e-3).epsilon(1e-7));
  CHECK(stiffness_of(c5, SpringRole::kStructural) == Approx(100.0).epsilon(1e-12));
  CHECK(stiffness_of(c5, SpringRole::kFlexion) == 0.0);
  // masses: density * A * influence length; total rho A L
  CHECK(total_mass(c5) == Approx(1000.0 * 1e-6 * 0.1).epsilon(1e-12));
  // interior nodes balanced (P1 + 2 P2 = 0), ends not (the Ch. 5 boundary effect)
  const auto f = rest_preload_imbalance(c5);
  for (int i = 2; i < 9; ++i) CHECK(std::abs(f[static_cast<size_t>(i)].x) < 1e-15);
  CHECK(std::abs(f[0].x) == Approx(3.3333333e-3 - 1.6666667e-3).epsilon(1e-6));
  TissueModel c4 = *chain;
  REQUIRE(parameterize(c4, m, Scheme::kWangCh4));
  CHECK(stiffness_of(c4, SpringRole::kStructural) == Approx(0.33333333).epsilon(1e-7));
  CHECK(stiffness_of(c4, SpringRole::kFlexion) == Approx(0.041666667).epsilon(1e-7));
  // zero-force lengths L1 = U - P/k = 0 and L2 = 2U - P2/k2 = 6U
  CHECK(0.01 - preload_of(c4, SpringRole::kStructural) / stiffness_of(c4, SpringRole::kStructural) ==
        Approx(0.0).margin(1e-15));
  CHECK(0.02 - preload_of(c4, SpringRole::kFlexion) / stiffness_of(c4, SpringRole::kFlexion) ==
        Approx(0.06).epsilon(1e-12));
}

TEST_CASE("1D ideal characteristic tends to the Ch. 4 linearisation", "[thesis][param]") {
  const double ei = 2.0, u = 0.5;
  // F(rho -> 0) = preloads (error O((U rho)^2) = 1e-6 at U rho = 1e-3); the secant slope between
  // U rho = 0.01 and 0.02 gives the Ch. 4 Hooke constants to O((U rho)^2) ~ 1e-3
  const auto a = ideal_characteristic_1d(ei, u, 1e-3 / u);
  CHECK(a.f1 == Approx(4 * ei / (u * u)).epsilon(1e-6));
  CHECK(a.f2 == Approx(-2 * ei / (u * u)).epsilon(1e-6));
  const auto p = ideal_characteristic_1d(ei, u, 0.01 / u), q = ideal_characteristic_1d(ei, u, 0.02 / u);
  CHECK((q.f1 - p.f1) / (q.du - p.du) == Approx(4 * ei / (u * u * u)).epsilon(1e-3));
  CHECK((q.f2 - p.f2) / (q.dv - p.dv) == Approx(ei / (2 * u * u * u)).epsilon(1e-3));
}

TEST_CASE("1D wang-ch6 on a non-uniform chain meets the hard conditions", "[thesis][param]") {
  Material m = plate_material();
  ChainDef def;
  for (int i = 0; i < 15; ++i) def.positions.push_back(0.01 * i + 0.002 * std::sin(1.3 * i));
  auto chain = build_chain(def);
  REQUIRE(chain);
  auto rep = parameterize(*chain, m, Scheme::kWangCh6);
  REQUIRE(rep);
  // (6.23) hard: every node in equilibrium at rest (relative to the preload scale EI/U^2)
  const double scale = 4.0 * 8.3333e-8 / 1e-4;
  CHECK(rep->rest_imbalance < 1e-10 * scale);
  for (double k : chain->spring_stiffness) CHECK(k >= 0.0);
  // preloads carry the bending: structural in tension, flexion in compression in the interior
  CHECK(chain->spring_preload[static_cast<size_t>(chain->spring_count() / 2)] != 0.0);
  // wang-ch5 refuses a non-uniform chain, wang-ch7 refuses any chain
  TissueModel again = *build_chain(def);
  CHECK_FALSE(parameterize(again, m, Scheme::kWangCh5));
  CHECK_FALSE(parameterize(again, m, Scheme::kWangCh7));
}

TEST_CASE("2D wang-ch5 / wang-ch4 triangle lattice closed forms", "[thesis][param]") {
  Material m = plate_material();
  EquilateralDef def;
  def.cols = 6;
  def.rows = 6;
  def.spacing = 0.01;
  def.flexion = true;
  auto lat = build_equilateral(def);
  REQUIRE(lat);
  TissueModel t5 = *lat;
  auto r5 = parameterize(t5, m, Scheme::kWangCh5);
  REQUIRE(r5);
  CHECK(preload_of(t5, SpringRole::kStructural) == Approx(2.749287e-2).epsilon(1e-6));
  CHECK(preload_of(t5, SpringRole::kFlexion) == Approx(-1.374643e-2).epsilon(1e-6));
  CHECK(stiffness_of(t5, SpringRole::kStructural) == Approx(824.7861).epsilon(1e-6));  // (5.152)
  CHECK(stiffness_of(t5, SpringRole::kFlexion) == 0.0);
  TissueModel t4 = *lat;
  REQUIRE(parameterize(t4, m, Scheme::kWangCh4));
  CHECK(stiffness_of(t4, SpringRole::kStructural) == Approx(2.749287).epsilon(1e-6));
  CHECK(stiffness_of(t4, SpringRole::kFlexion) == Approx(0.3436609).epsilon(1e-6));
  // Poisson lock reported for nu = 0.3, not for nu = 1/3
  bool warned = false;
  for (const auto& w : r5->warnings) warned |= w.find("nu = 1/3") != std::string::npos;
  CHECK(warned);
  TissueModel t3 = *lat;
  auto r3 = parameterize(t3, plate_material(1.0 / 3.0), Scheme::kWangCh5);
  REQUIRE(r3);
  for (const auto& w : r3->warnings) CHECK(w.find("locked") == std::string::npos);
  // the printed (5.151) variant only exists for rectangular grids
  TissueModel tp = *lat;
  CHECK_FALSE(parameterize(tp, m, Scheme::kWangCh5Printed));
}

TEST_CASE("2D wang-ch5 rectangular grid: corrected and printed (5.151)", "[thesis][param]") {
  Material m = plate_material();
  GridDef def;
  def.nx = 5;
  def.ny = 5;
  def.dx = def.dy = 0.01;
  def.shear = true;
  def.flexion = true;
  auto grid = build_grid(def);
  REQUIRE(grid);
  TissueModel g = *grid;
  REQUIRE(parameterize(g, m, Scheme::kWangCh5));
  const double p1 = preload_of(g, SpringRole::kStructural), p2 = preload_of(g, SpringRole::kFlexion);
  const double p3 = preload_of(g, SpringRole::kShear);
  CHECK(p1 == Approx(7.142857e-2).epsilon(1e-6));
  CHECK(p2 == Approx(-1.785714e-2).epsilon(1e-6));
  CHECK(p3 == Approx(-2.525381e-2).epsilon(1e-6));
  const double k1 = stiffness_of(g, SpringRole::kStructural), k3 = stiffness_of(g, SpringRole::kShear);
  CHECK(k3 == Approx(355.3571).epsilon(1e-6));
  CHECK(k1 == Approx(717.8571).epsilon(1e-6));
  // identities (notes T1): balance, isotropy (5.68), stretch (5.86), (5.100)
  const double u = 0.01, h = 1e-3, e = 1e6, nu = 0.3, s2 = std::sqrt(2.0);
  CHECK(p1 + 2 * p2 + s2 * p3 == Approx(0.0).margin(1e-15));
  CHECK(p1 + 8 * p2 - 2 * s2 * p3 == Approx(0.0).margin(1e-15));
  CHECK(k1 + 2 * k3 == Approx(e * h / (1 - nu)).epsilon(1e-12));
  CHECK(k1 - 2 * k3 == Approx(e * h * h * h / (2 * u * u * (1 - nu))).epsilon(1e-9));
  TissueModel gp = *grid;
  REQUIRE(parameterize(gp, m, Scheme::kWangCh5Printed));
  CHECK(stiffness_of(gp, SpringRole::kStructural) == Approx(358.9286).epsilon(1e-6));
  // printed form violates (5.86): k1 + 2k3 = E h (6U^2 - h^2)/(8(1-nu)U^2)
  CHECK(stiffness_of(gp, SpringRole::kStructural) + 2 * k3 ==
        Approx(e * h * (6 * u * u - h * h) / (8 * (1 - nu) * u * u)).epsilon(1e-12));
}

TEST_CASE("2D baselines: naive aggregate stiffness and Van Gelder on the lattice", "[thesis][param]") {
  Material m = plate_material();
  EquilateralDef def;
  def.cols = 7;
  def.rows = 7;
  def.spacing = 0.01;
  auto lat = build_equilateral(def);
  REQUIRE(lat);
  TissueModel vg = *lat;
  REQUIRE(parameterize(vg, m, Scheme::kVanGelder));
  // an interior edge has two triangles of area sqrt3 a^2/4: k = E h sqrt3/2
  double kmax = 0.0;
  for (double k : vg.spring_stiffness) kmax = std::max(kmax, k);
  CHECK(kmax == Approx(1e6 * 1e-3 * std::sqrt(3.0) / 2).epsilon(1e-9));
  for (double p : vg.spring_preload) CHECK(p == 0.0);
  TissueModel nv = *lat;
  REQUIRE(parameterize(nv, m, Scheme::kNaive));
  double sum = 0.0;
  for (std::int32_t s = 0; s < nv.spring_count(); ++s)
    sum += nv.spring_stiffness[static_cast<size_t>(s)] * std::pow(nv.spring_rest_length[static_cast<size_t>(s)], 2);
  double area = 0.0;
  for (double a : node_areas_2d(nv)) area += a;
  CHECK(2 * sum == Approx(6 * 1e6 * 1e-3 * area).epsilon(1e-12));  // aggregate (6.81)
  CHECK(total_mass(nv) == Approx(1000.0 * 1e-3 * area).epsilon(1e-12));
}

TEST_CASE("Ch. 6 flexion springs: one per interior edge, valence-3 rule", "[thesis][param]") {
  // two triangles sharing one edge: one flexion spring across it
  std::vector<Vec3> sq = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  auto two = build_triangle_mesh(sq, {Triangle{{0, 1, 2}}, Triangle{{0, 2, 3}}}, "square");
  REQUIRE(two);
  CHECK(add_flexion_springs_2d(*two) == 1);
  // a triangle split at its centre: the three stride pairs are mesh edges (valence 3): none
  std::vector<Vec3> tri = {{0, 0, 0}, {1, 0, 0}, {0.5, 0.9, 0}, {0.5, 0.3, 0}};
  auto star = build_triangle_mesh(
      tri, {Triangle{{0, 1, 3}}, Triangle{{1, 2, 3}}, Triangle{{2, 0, 3}}}, "valence3");
  REQUIRE(star);
  CHECK(add_flexion_springs_2d(*star) == 0);
}

TEST_CASE("2D wang-ch6 on an irregular mesh: hard equilibrium, k >= 0, bending target",
          "[thesis][param]") {
  // jittered 9 x 7 grid, alternating diagonals
  const int nx = 9, ny = 7;
  auto model = jittered_grid(nx, ny, true, "jittered");
  REQUIRE(model);
  Material m = plate_material();
  auto rep = parameterize(*model, m, Scheme::kWangCh6);
  REQUIRE(rep);
  double pmax = 0.0;
  for (double p : model->spring_preload) pmax = std::max(pmax, std::abs(p));
  CHECK(pmax > 0.0);
  CHECK(rep->rest_imbalance <= 1e-10 * pmax);  // (6.67)-(6.68) hard
  for (double k : model->spring_stiffness) CHECK(k >= 0.0);
  // (6.66) over the inner nodes: sum PU^3 must be negative (first-order bending resistance) at
  // every one. Its magnitude is a soft row traded against eight others: with the default weights
  // the mean on this mesh is 0.98 of -64 D A_m (0.28 with the former prestress 3 / isotropy 1,
  // docs/thesis-validation.md); the bound guards against a regression to that.
  const double d = 1e6 * 1e-9 / (12 * (1 - 0.09));
  const auto area = node_areas_2d(*model);
  double ratio = 0.0;
  int count = 0;
  for (int j = 2; j < ny - 2; ++j)
    for (int i = 2; i < nx - 2; ++i) {
      const std::int32_t node = j * nx + i;
      const auto r = preload_conditions_2d(*model, node, d, area[static_cast<size_t>(node)]);
      ratio += 1.0 - r[7];  // r7 = (sum PU^3 + 64 D A)/(64 D A)  ->  sum PU^3/(-64DA) = 1 - r7
      CHECK(1.0 - r[7] > 0.0);
      ++count;
    }
  ratio /= count;
  std::printf("jittered mesh: mean sum PU^3 / (-64 D A_m) over inner nodes = %.3f\n", ratio);
  INFO("mean sum PU^3 / (-64 D A_m) over inner nodes = " << ratio);
  CHECK(ratio > 0.9);
  CHECK(ratio < 1.05);
  CHECK(rep->max_residual > 0.0);  // over-determined: boundary nodes cannot meet all conditions
}

TEST_CASE("out-of-plane stability of preloaded sheets", "[thesis][param]") {
  // Closed-form Ch. 6 preloads on the equilateral lattice: the flat sheet is stable (its only
  // zero modes are the rigid ones). Reversing every preload (compressed structural springs,
  // tensioned flexion springs) makes it unstable in many modes.
  EquilateralDef def;
  def.cols = 8;
  def.rows = 8;
  def.spacing = 0.01;
  def.flexion = true;
  auto lat = build_equilateral(def);
  REQUIRE(lat);
  TissueModel t = *lat;
  const Material m = plate_material();
  REQUIRE(parameterize(t, m, Scheme::kWangCh5));
  CHECK(transverse_negative_modes(t) == 0);
  TissueModel flipped = t;
  for (double& p : flipped.spring_preload) p = -p;
  CHECK(transverse_negative_modes(flipped) > 10);
  // no preload: neutral (K = 0), not unstable, and parameterize does not check it
  TissueModel naive = *lat;
  auto rn = parameterize(naive, m, Scheme::kNaive);
  REQUIRE(rn);
  CHECK(rn->transverse_negative_modes == -1);
  CHECK(transverse_negative_modes(naive) == 0);

  // wang-ch6 reports the check; weights from the unstable corner of the plate sweep (prestress
  // 0.3, isotropy 1) make this jittered sheet unstable and say so in a warning
  auto sheet = jittered_grid(13, 10, false, "jittered-sheet");
  REQUIRE(sheet);
  TissueModel good = *sheet;
  auto rg = parameterize(good, m, Scheme::kWangCh6);
  REQUIRE(rg);
  CHECK(rg->transverse_negative_modes == transverse_negative_modes(good));
  std::printf("jittered sheet, default weights: %d unstable modes\n", rg->transverse_negative_modes);
  ParameterizationOptions bad_weights;
  bad_weights.prestress_weight = 0.3;
  bad_weights.isotropy_weight = 1.0;
  TissueModel bad = *sheet;
  auto rb = parameterize(bad, m, Scheme::kWangCh6, bad_weights);
  REQUIRE(rb);
  std::printf("jittered sheet, prestress 0.3 / isotropy 1: %d unstable modes\n", rb->transverse_negative_modes);
  CHECK(rb->transverse_negative_modes == transverse_negative_modes(bad));
  REQUIRE(rb->transverse_negative_modes > 0);
  bool warned = false;
  for (const auto& w : rb->warnings) warned |= w.find("unstable out-of-plane") != std::string::npos;
  CHECK(warned == (rb->transverse_negative_modes > 0));

  // impossible weights are an error, not a silent clamp
  ParameterizationOptions nan_weight;
  nan_weight.isotropy_weight = NAN;
  TissueModel e = *sheet;
  auto re = parameterize(e, m, Scheme::kWangCh6, nan_weight);
  REQUIRE_FALSE(re);
  CHECK(re.error().message().find("isotropy_weight") != std::string::npos);
  ParameterizationOptions negative;
  negative.prestress_weight = -1.0;
  CHECK_FALSE(parameterize(e, m, Scheme::kWangCh6, negative));
}
