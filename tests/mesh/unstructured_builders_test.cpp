// Unstructured builders: springs per unique edge, Wang Ch. 6 flexion springs, boundary extraction,
// orientation, and one test per content error (message names the source and the problem).
#include <catch2/catch.hpp>

#include <cmath>

#include "mesh_test_util.h"
#include "trocar/mesh_builders.h"

using namespace trocar;
using namespace trocar::test;

namespace {

/// Regular hexagon of unit circumradius around a centre node 0; six CCW triangles.
void hexagon(std::vector<Vec3>& nodes, std::vector<Triangle>& tris) {
  nodes = {{0, 0, 0}};
  for (int i = 0; i < 6; ++i) nodes.push_back({std::cos(i * M_PI / 3), std::sin(i * M_PI / 3), 0});
  tris.clear();
  for (int i = 0; i < 6; ++i) tris.push_back({{0, 1 + i, 1 + (i + 1) % 6}});
}

/// Unit cube split into six tets around the main diagonal (Kuhn triangulation).
void kuhn_cube(std::vector<Vec3>& nodes, std::vector<Tetrahedron>& tets) {
  nodes.clear();
  for (int k = 0; k < 2; ++k) {
    for (int j = 0; j < 2; ++j) {
      for (int i = 0; i < 2; ++i) nodes.push_back({double(i), double(j), double(k)});
    }
  }
  // Paths 0 -> 7 through the cube's corners: x, y, z steps are +1, +2, +4.
  const int steps[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
  tets.clear();
  for (const auto& s : steps) {
    Tetrahedron t{{0, s[0], s[0] + s[1], 7}};
    if (tet_signed_volume(nodes[0], nodes[static_cast<std::size_t>(t.v[1])],
                          nodes[static_cast<std::size_t>(t.v[2])], nodes[7]) < 0) {
      std::swap(t.v[1], t.v[2]);
    }
    tets.push_back(t);
  }
}

}  // namespace

TEST_CASE("triangle mesh: one spring per edge, CCW triangles, flexion across interior edges", "[mesh][trimesh]") {
  std::vector<Vec3> nodes;
  std::vector<Triangle> tris;
  hexagon(nodes, tris);
  auto m = build_triangle_mesh(nodes, tris, "hexagon");
  REQUIRE(m.ok());
  CHECK(m->name == "hexagon");
  CHECK(m->spring_count() == 12);  // 6 spokes + 6 rim edges
  CHECK(role_lengths_are(*m, SpringRole::kStructural, 1.0, 1e-12));
  CHECK(neutral_parameters(*m));

  TriangleMeshOptions flex;
  flex.flexion_springs = true;
  auto f = build_triangle_mesh(nodes, tris, "hexagon", flex);
  REQUIRE(f.ok());
  // Each spoke is an interior edge; its striding spring joins the two rim neighbours.
  CHECK(count_role(*f, SpringRole::kFlexion) == 6);
  CHECK(role_lengths_are(*f, SpringRole::kFlexion, std::sqrt(3.0), 1e-12));
  CHECK(rest_lengths_match_geometry(*f));
}

TEST_CASE("triangle mesh: valence-4 flexion springs are added once, valence-3 not at all", "[mesh][trimesh]") {
  TriangleMeshOptions flex;
  flex.flexion_springs = true;
  // Square with a centre node: four spokes stride to only two distinct diagonals.
  const std::vector<Vec3> sq = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0}};
  const std::vector<Triangle> sq_tris = {{{4, 0, 1}}, {{4, 1, 2}}, {{4, 2, 3}}, {{4, 3, 0}}};
  auto m4 = build_triangle_mesh(sq, sq_tris, "valence4", flex);
  REQUIRE(m4.ok());
  CHECK(count_role(*m4, SpringRole::kFlexion) == 2);
  CHECK(role_lengths_are(*m4, SpringRole::kFlexion, std::sqrt(2.0), 1e-12));
  // Triangle with a centre node: every striding pair is already a mesh edge.
  const std::vector<Vec3> tr = {{0, 0, 0}, {1, 0, 0}, {0.5, 0.9, 0}, {0.5, 0.3, 0}};
  const std::vector<Triangle> tr_tris = {{{3, 0, 1}}, {{3, 1, 2}}, {{3, 2, 0}}};
  auto m3 = build_triangle_mesh(tr, tr_tris, "valence3", flex);
  REQUIRE(m3.ok());
  CHECK(count_role(*m3, SpringRole::kFlexion) == 0);
  CHECK(m3->spring_count() == 6);
}

TEST_CASE("triangle mesh: clockwise input is stored counter-clockwise seen from +z", "[mesh][trimesh]") {
  const std::vector<Vec3> nodes = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<Triangle> cw = {{{0, 2, 1}}, {{0, 3, 2}}};
  auto m = build_triangle_mesh(nodes, cw, "cw square");
  REQUIRE(m.ok());
  double min_nz = 0.0;
  CHECK(total_area(m->node_rest_pos, m->surface_triangles, &min_nz) == Approx(1.0));
  CHECK(min_nz == Approx(1.0));
}

TEST_CASE("triangle mesh errors name the source and the problem", "[mesh][trimesh][errors]") {
  const std::vector<Vec3> sq = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  auto msg = [](const Result<TissueModel>& r) { return r.ok() ? std::string("(no error)") : r.error().message(); };

  SECTION("degenerate triangle") {
    const std::vector<Vec3> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}};
    auto r = build_triangle_mesh(line, {{{0, 1, 3}}, {{0, 1, 2}}}, "flat.msh");
    CHECK_THAT(msg(r), Catch::StartsWith("flat.msh: ") && Catch::Contains("triangle 1") &&
                           Catch::Contains("degenerate (zero area)"));
  }
  SECTION("a triangle using a node twice") {
    auto r = build_triangle_mesh(sq, {{{0, 1, 2}}, {{0, 2, 2}}}, "twice.msh");
    CHECK_THAT(msg(r), Catch::StartsWith("twice.msh: ") && Catch::Contains("uses a node twice"));
  }
  SECTION("coincident nodes") {
    const std::vector<Vec3> dup = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {1, 0, 0}};
    auto r = build_triangle_mesh(dup, {{{0, 1, 2}}, {{0, 3, 2}}}, "dup.msh");
    CHECK_THAT(msg(r), Catch::StartsWith("dup.msh: ") && Catch::Contains("nodes 1, 3 are coincident"));
  }
  SECTION("non-manifold edge") {
    const std::vector<Vec3> book = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0.5, 0.5, 0.0}};
    auto r = build_triangle_mesh(book, {{{0, 1, 2}}, {{1, 0, 3}}, {{0, 1, 4}}}, "book.msh");
    CHECK_THAT(msg(r), Catch::StartsWith("book.msh: ") && Catch::Contains("edge (nodes 0, 1)") &&
                           Catch::Contains("non-manifold"));
  }
  SECTION("NaN coordinate") {
    std::vector<Vec3> bad = sq;
    bad[2].y = std::nan("");
    auto r = build_triangle_mesh(bad, {{{0, 1, 2}}}, "nan.msh");
    CHECK_THAT(msg(r), Catch::StartsWith("nan.msh: ") && Catch::Contains("node 2 has a NaN"));
  }
  SECTION("unused node") {
    auto r = build_triangle_mesh(sq, {{{0, 1, 2}}}, "loose.msh");
    CHECK_THAT(msg(r), Catch::StartsWith("loose.msh: ") && Catch::Contains("node 3 is used by no triangle"));
  }
  SECTION("index out of range") {
    auto r = build_triangle_mesh(sq, {{{0, 1, 2}}, {{0, 2, 7}}}, "range.msh");
    CHECK_THAT(msg(r), Catch::Contains("range.msh") && Catch::Contains("does not exist"));
  }
  SECTION("no triangles") {
    auto r = build_triangle_mesh(sq, {}, "empty.msh");
    CHECK_THAT(msg(r), Catch::Contains("empty.msh") && Catch::Contains("no triangles"));
  }
  SECTION("inconsistent orientation on a non-planar surface") {
    const std::vector<Vec3> bent = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0.5}};
    auto r = build_triangle_mesh(bent, {{{0, 1, 2}}, {{1, 2, 3}}}, "bent.obj");
    CHECK_THAT(msg(r), Catch::StartsWith("bent.obj: ") && Catch::Contains("disagree in orientation"));
  }
}

TEST_CASE("tet mesh: unique edges, outward boundary, volumes", "[mesh][tetmesh]") {
  std::vector<Vec3> nodes;
  std::vector<Tetrahedron> tets;
  kuhn_cube(nodes, tets);
  auto m = build_tet_mesh(nodes, tets, "kuhn");
  REQUIRE(m.ok());
  CHECK(m->spring_count() == 12 + 6 + 1);  // cube edges + face diagonals + main diagonal
  CHECK(count_role(*m, SpringRole::kStructural) == 19);
  CHECK(rest_lengths_match_geometry(*m));
  CHECK(neutral_parameters(*m));
  CHECK(tet_volume_sum(m->node_rest_pos, m->tetrahedra) == Approx(1.0).epsilon(1e-14));
  CHECK(m->surface_triangles.size() == 12);
  CHECK(is_closed_manifold(m->surface_triangles));
  CHECK(enclosed_volume(m->node_rest_pos, m->surface_triangles) == Approx(1.0).epsilon(1e-14));
}

TEST_CASE("tet mesh errors name the source and the problem", "[mesh][tetmesh][errors]") {
  std::vector<Vec3> nodes;
  std::vector<Tetrahedron> tets;
  kuhn_cube(nodes, tets);
  auto msg = [](const Result<TissueModel>& r) { return r.ok() ? std::string("(no error)") : r.error().message(); };

  SECTION("inverted tet") {
    std::swap(tets[3].v[0], tets[3].v[1]);
    CHECK_THAT(msg(build_tet_mesh(nodes, tets, "cube.msh")),
               Catch::StartsWith("cube.msh: ") && Catch::Contains("tetrahedron 3") && Catch::Contains("inverted"));
  }
  SECTION("zero-volume tet") {
    nodes.push_back({0.5, 0.5, 0.0});  // on the bottom face's diagonal plane
    tets.push_back({{0, 1, 2, 8}});
    CHECK_THAT(msg(build_tet_mesh(nodes, tets, "flat.msh")),
               Catch::StartsWith("flat.msh: ") && Catch::Contains("tetrahedron 6") && Catch::Contains("zero volume"));
  }
  SECTION("repeated node in a tet") {
    tets[0].v[3] = tets[0].v[0];
    CHECK_THAT(msg(build_tet_mesh(nodes, tets, "rep.msh")), Catch::Contains("uses a node twice"));
  }
  SECTION("NaN coordinate") {
    nodes[5].z = std::nan("");
    CHECK_THAT(msg(build_tet_mesh(nodes, tets, "nan.msh")),
               Catch::StartsWith("nan.msh: ") && Catch::Contains("node 5 has a NaN"));
  }
  SECTION("face shared by three tets") {
    tets.push_back(tets[0]);
    CHECK_THAT(msg(build_tet_mesh(nodes, tets, "overlap.msh")),
               Catch::StartsWith("overlap.msh: ") && Catch::Contains("shared by 3 tetrahedra"));
  }
  SECTION("unused node") {
    nodes.push_back({3, 3, 3});
    CHECK_THAT(msg(build_tet_mesh(nodes, tets, "loose.msh")), Catch::Contains("node 8 is used by no tetrahedron"));
  }
  SECTION("coincident nodes") {
    nodes.push_back(nodes[7]);
    tets[0].v[3] = 8;  // a tet uses the duplicate
    CHECK_THAT(msg(build_tet_mesh(nodes, tets, "dup.msh")), Catch::Contains("nodes 7, 8 are coincident"));
  }
  SECTION("no tets") {
    CHECK_THAT(msg(build_tet_mesh(nodes, {}, "none.msh")), Catch::Contains("no tetrahedra"));
  }
}

TEST_CASE("check_triangle_surface accepts a closed surface and names bad ones", "[mesh][surface]") {
  const std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::vector<Triangle> t = {{{1, 2, 3}}, {{0, 3, 2}}, {{0, 1, 3}}, {{0, 2, 1}}};
  CHECK(check_triangle_surface(p, t, "tetra").ok());
  CHECK(enclosed_volume(p, t) == Approx(1.0 / 6.0));
  auto bad = check_triangle_surface(p, {{{0, 1, 1}}}, "bad.stl");
  REQUIRE_FALSE(bad.ok());
  CHECK_THAT(bad.error().message(), Catch::StartsWith("bad.stl: ") && Catch::Contains("uses a node twice"));
}
