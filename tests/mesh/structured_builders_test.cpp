// Structured builders: node and spring counts per role against the closed-form counts, rest
// lengths against the lattice geometry, triangle orientation and volumes.
#include <catch2/catch.hpp>

#include <cmath>

#include "mesh_test_util.h"
#include "trocar/mesh_builders.h"

using namespace trocar;
using namespace trocar::test;

TEST_CASE("chain: uniform spacing gives n-1 structural and n-2 flexion springs", "[mesh][chain]") {
  ChainDef def;
  def.node_count = 11;
  def.length = 0.5;
  auto m = build_chain(def);
  REQUIRE(m.ok());
  CHECK(m->node_count() == 11);
  CHECK(count_role(*m, SpringRole::kStructural) == 10);
  CHECK(count_role(*m, SpringRole::kFlexion) == 9);
  CHECK(m->spring_count() == 2 * 11 - 3);  // Wang Ch. 6: 2n - 3 springs
  CHECK(role_lengths_are(*m, SpringRole::kStructural, 0.05));
  CHECK(role_lengths_are(*m, SpringRole::kFlexion, 0.10));
  CHECK(m->node_rest_pos.back().x == Approx(0.5).epsilon(1e-15));
  CHECK(neutral_parameters(*m));
  CHECK(m->surface_triangles.empty());

  def.flexion_springs = false;
  auto plain = build_chain(def);
  REQUIRE(plain.ok());
  CHECK(plain->spring_count() == 10);
}

TEST_CASE("chain: non-uniform positions set each rest length", "[mesh][chain]") {
  ChainDef def;
  def.positions = {0.0, 0.1, 0.3, 0.6};
  auto m = build_chain(def);
  REQUIRE(m.ok());
  REQUIRE(m->node_count() == 4);
  REQUIRE(m->spring_count() == 5);
  // Structural first (i, i+1), then flexion (i, i+2).
  const double expected[5] = {0.1, 0.2, 0.3, 0.3, 0.5};
  for (int s = 0; s < 5; ++s) CHECK(m->spring_rest_length[static_cast<std::size_t>(s)] == Approx(expected[s]).epsilon(1e-14));
  CHECK(rest_lengths_match_geometry(*m));
}

TEST_CASE("chain: bad definitions are errors naming the field", "[mesh][chain][errors]") {
  ChainDef repeated;
  repeated.positions = {0.0, 0.1, 0.1};
  auto r1 = build_chain(repeated);
  REQUIRE_FALSE(r1.ok());
  CHECK_THAT(r1.error().message(), Catch::Contains("positions[2]") && Catch::Contains("zero-length"));

  ChainDef nan_pos;
  nan_pos.positions = {0.0, std::nan(""), 1.0};
  auto r2 = build_chain(nan_pos);
  REQUIRE_FALSE(r2.ok());
  CHECK_THAT(r2.error().message(), Catch::Contains("positions[1]") && Catch::Contains("finite"));

  ChainDef one;
  one.node_count = 1;
  auto r3 = build_chain(one);
  REQUIRE_FALSE(r3.ok());
  CHECK_THAT(r3.error().message(), Catch::Contains("chain") && Catch::Contains("below 2"));

  ChainDef zero_length;
  zero_length.length = 0.0;
  auto r4 = build_chain(zero_length);
  REQUIRE_FALSE(r4.ok());
  CHECK_THAT(r4.error().message(), Catch::Contains("length"));
}

TEST_CASE("grid: structural, shear and flexion counts and lengths", "[mesh][grid]") {
  GridDef def;
  def.nx = 5;
  def.ny = 4;
  def.dx = 0.01;
  def.dy = 0.02;
  def.shear = true;
  def.flexion = true;
  auto m = build_grid(def);
  REQUIRE(m.ok());
  CHECK(m->node_count() == 20);
  CHECK(count_role(*m, SpringRole::kStructural) == 4 * 4 + 5 * 3);  // (nx-1)ny + nx(ny-1)
  CHECK(count_role(*m, SpringRole::kShear) == 2 * 4 * 3);           // two per cell
  CHECK(count_role(*m, SpringRole::kFlexion) == 3 * 4 + 5 * 2);     // (nx-2)ny + nx(ny-2)
  CHECK(role_lengths_are(*m, SpringRole::kShear, std::hypot(0.01, 0.02)));
  for (std::size_t s = 0; s < m->spring_nodes.size(); ++s) {
    const double len = m->spring_rest_length[s];
    if (m->spring_role[s] == SpringRole::kStructural) CHECK((len == Approx(0.01) || len == Approx(0.02)));
    if (m->spring_role[s] == SpringRole::kFlexion) CHECK((len == Approx(0.02) || len == Approx(0.04)));
  }
  CHECK(rest_lengths_match_geometry(*m));
  CHECK(neutral_parameters(*m));

  // Two counter-clockwise triangles per cell covering the rectangle.
  double min_nz = 0.0;
  CHECK(m->surface_triangles.size() == 24);
  CHECK(total_area(m->node_rest_pos, m->surface_triangles, &min_nz) == Approx(0.04 * 0.06).epsilon(1e-12));
  CHECK(min_nz == Approx(1.0));
  // An interior node of a large enough grid has the dissertation's 12 springs.
  def.nx = def.ny = 7;
  auto big = build_grid(def);
  REQUIRE(big.ok());
  CHECK(springs_at(*big, 3 * 7 + 3) == 12);
}

TEST_CASE("grid: options off leave only structural springs, bad counts fail", "[mesh][grid][errors]") {
  GridDef def;
  def.shear = false;
  auto m = build_grid(def);
  REQUIRE(m.ok());
  CHECK(m->spring_count() == count_role(*m, SpringRole::kStructural));
  CHECK(m->spring_count() == 2 * 4 * 5);

  GridDef bad;
  bad.nx = 1;
  auto r = build_grid(bad);
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error().message(), Catch::Contains("grid") && Catch::Contains("below 2"));
  GridDef bad_dx;
  bad_dx.dx = -0.01;
  auto r2 = build_grid(bad_dx);
  REQUIRE_FALSE(r2.ok());
  CHECK_THAT(r2.error().message(), Catch::Contains("dx"));
}

TEST_CASE("equilateral: edge counts, lengths and 12 springs per interior node", "[mesh][equilateral]") {
  EquilateralDef def;
  def.cols = 6;
  def.rows = 5;
  def.spacing = 0.01;
  def.flexion = true;
  auto m = build_equilateral(def);
  REQUIRE(m.ok());
  const int C = 6, R = 5;
  CHECK(m->node_count() == C * R);
  CHECK(count_role(*m, SpringRole::kStructural) == R * (C - 1) + (R - 1) * (2 * C - 1));
  CHECK(count_role(*m, SpringRole::kFlexion) == R * (C - 2) + 2 * (R - 2) * (C - 1));
  CHECK(role_lengths_are(*m, SpringRole::kStructural, 0.01, 1e-12));
  CHECK(role_lengths_are(*m, SpringRole::kFlexion, 0.02, 1e-12));
  CHECK(rest_lengths_match_geometry(*m));
  CHECK(neutral_parameters(*m));

  double min_nz = 0.0;
  CHECK(m->surface_triangles.size() == static_cast<std::size_t>(2 * (C - 1) * (R - 1)));
  CHECK(total_area(m->node_rest_pos, m->surface_triangles, &min_nz) ==
        Approx(2 * (C - 1) * (R - 1) * std::sqrt(3.0) / 4.0 * 1e-4).epsilon(1e-12));
  CHECK(min_nz == Approx(1.0));
  // Every triangle edge is a structural spring of length `spacing`.
  for (const Triangle& t : m->surface_triangles) {
    for (int e = 0; e < 3; ++e) {
      CHECK(norm(m->node_rest_pos[static_cast<std::size_t>(t.v[e])] -
                 m->node_rest_pos[static_cast<std::size_t>(t.v[(e + 1) % 3])]) == Approx(0.01));
    }
  }
  def.cols = def.rows = 7;
  auto big = build_equilateral(def);
  REQUIRE(big.ok());
  CHECK(springs_at(*big, 3 * 7 + 3) == 12);  // 6 structural + 6 flexion (Wang Ch. 4)
  CHECK(springs_at(*big, 2 * 7 + 3) == 12);  // even row as well
}

TEST_CASE("cubic lattice: edge, face and body diagonal counts, closed outward surface", "[mesh][cubic]") {
  CubicLatticeDef def;
  def.nx = 4;
  def.ny = 3;
  def.nz = 2;
  def.spacing = 0.01;
  auto m = build_cubic_lattice(def);
  REQUIRE(m.ok());
  const int nx = 4, ny = 3, nz = 2;
  CHECK(m->node_count() == nx * ny * nz);
  CHECK(count_role(*m, SpringRole::kStructural) ==
        (nx - 1) * ny * nz + nx * (ny - 1) * nz + nx * ny * (nz - 1));
  CHECK(count_role(*m, SpringRole::kShear) ==
        2 * ((nx - 1) * (ny - 1) * nz + (nx - 1) * ny * (nz - 1) + nx * (ny - 1) * (nz - 1)));
  CHECK(count_role(*m, SpringRole::kBodyDiagonal) == 4 * (nx - 1) * (ny - 1) * (nz - 1));
  CHECK(role_lengths_are(*m, SpringRole::kStructural, 0.01));
  CHECK(role_lengths_are(*m, SpringRole::kShear, 0.01 * std::sqrt(2.0)));
  CHECK(role_lengths_are(*m, SpringRole::kBodyDiagonal, 0.01 * std::sqrt(3.0)));
  CHECK(neutral_parameters(*m));

  const auto& tris = m->surface_triangles;
  CHECK(tris.size() == static_cast<std::size_t>(4 * ((nx - 1) * (ny - 1) + (nx - 1) * (nz - 1) + (ny - 1) * (nz - 1))));
  CHECK(is_closed_manifold(tris));
  CHECK(enclosed_volume(m->node_rest_pos, tris) == Approx(0.03 * 0.02 * 0.01).epsilon(1e-12));
  const Vec3 centre{0.015, 0.01, 0.005};
  for (const Triangle& t : tris) {
    const Vec3 c = (m->node_rest_pos[static_cast<std::size_t>(t.v[0])] + m->node_rest_pos[static_cast<std::size_t>(t.v[1])] +
                    m->node_rest_pos[static_cast<std::size_t>(t.v[2])]) / 3.0;
    CHECK(dot(tri_normal(m->node_rest_pos, t), c - centre) > 0.0);  // outward
  }

  CubicLatticeDef cube3;
  cube3.nx = cube3.ny = cube3.nz = 3;
  auto c3 = build_cubic_lattice(cube3);
  REQUIRE(c3.ok());
  CHECK(springs_at(*c3, 13) == 26);  // centre node: 6 + 12 + 8 (Wang Ch. 7)
  cube3.face_diagonals = false;
  cube3.body_diagonals = false;
  auto plain = build_cubic_lattice(cube3);
  REQUIRE(plain.ok());
  CHECK(springs_at(*plain, 13) == 6);
  CHECK(plain->spring_count() == count_role(*plain, SpringRole::kStructural));
}

TEST_CASE("bcc lattice: tets fill the block, roles by node kind", "[mesh][bcc]") {
  BccLatticeDef def;
  def.nx = def.ny = def.nz = 3;
  def.spacing = 0.02;
  const double h = 0.02;
  auto m = build_bcc_lattice(def);
  REQUIRE(m.ok());
  CHECK(m->node_count() == 27 + 8);
  // 12 interior faces x 4 tets + 24 boundary faces x 2 tets.
  CHECK(m->tetrahedra.size() == 96);
  double min_vol = 0.0;
  CHECK(tet_volume_sum(m->node_rest_pos, m->tetrahedra, &min_vol) == Approx(8 * h * h * h).epsilon(1e-12));
  CHECK(min_vol == Approx(h * h * h / 12.0).epsilon(1e-12));
  CHECK(count_role(*m, SpringRole::kStructural) == 54 + 12);  // cube edges + centre-centre
  CHECK(count_role(*m, SpringRole::kShear) == 24);            // one diagonal per boundary face
  CHECK(count_role(*m, SpringRole::kBodyDiagonal) == 64);     // 8 per centre
  CHECK(role_lengths_are(*m, SpringRole::kStructural, h));
  CHECK(role_lengths_are(*m, SpringRole::kShear, h * std::sqrt(2.0)));
  CHECK(role_lengths_are(*m, SpringRole::kBodyDiagonal, h * std::sqrt(3.0) / 2.0));
  CHECK(neutral_parameters(*m));
  CHECK(m->surface_triangles.size() == 48);
  CHECK(is_closed_manifold(m->surface_triangles));
  CHECK(enclosed_volume(m->node_rest_pos, m->surface_triangles) == Approx(8 * h * h * h).epsilon(1e-12));

  BccLatticeDef flat;
  flat.nz = 1;
  auto r = build_bcc_lattice(flat);
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error().message(), Catch::Contains("bcc lattice") && Catch::Contains("below 2"));
}

TEST_CASE("bcc lattice: one cell and an elongated block", "[mesh][bcc]") {
  BccLatticeDef one;
  one.nx = one.ny = one.nz = 2;
  one.spacing = 1.0;
  auto m = build_bcc_lattice(one);
  REQUIRE(m.ok());
  CHECK(m->tetrahedra.size() == 12);  // six half-octahedra of two tets
  CHECK(tet_volume_sum(m->node_rest_pos, m->tetrahedra) == Approx(1.0).epsilon(1e-14));

  BccLatticeDef long_block;
  long_block.nx = 6;
  long_block.ny = 2;
  long_block.nz = 3;
  long_block.spacing = 0.005;
  auto b = build_bcc_lattice(long_block);
  REQUIRE(b.ok());
  double min_vol = 0.0;
  CHECK(tet_volume_sum(b->node_rest_pos, b->tetrahedra, &min_vol) ==
        Approx(5 * 1 * 2 * 0.005 * 0.005 * 0.005).epsilon(1e-12));
  CHECK(min_vol > 0.0);
  CHECK(is_closed_manifold(b->surface_triangles));
}
