// Surface meshes through assimp: OBJ, STL, PLY and glTF load as closed, merged surfaces; each
// broken file produces an error naming the file and the problem.
#include <catch2/catch.hpp>

#include <cmath>

#include "mesh_test_util.h"
#include "trocar/mesh_io.h"

using namespace trocar;
using namespace trocar::test;

namespace {

std::string surface_error(const std::string& path) {
  auto r = load_surface_mesh(path);
  return r.ok() ? std::string("(loaded without error)") : r.error().message();
}

}  // namespace

TEST_CASE("surface: this build imports surfaces (TROCAR_WITH_ASSIMP=ON)", "[mesh][surface]") {
  CHECK(trocar::surface_import_available());
}

TEST_CASE("surface: instrument jaw OBJ (quads triangulated, closed wedge)", "[mesh][surface][assets]") {
  auto m = load_surface_mesh(mesh_path("instrument_jaw.obj"));
  REQUIRE(m.ok());
  CHECK(m->nodes.size() == 8);
  CHECK(m->triangles.size() == 12);
  CHECK(is_closed_manifold(m->triangles));
  const Box b = bounds(m->nodes);
  CHECK(b.hi.x == Approx(0.02));
  CHECK(b.hi.z == Approx(0.003));
  // Trapezoidal prism: length x width x mean height.
  CHECK(enclosed_volume(m->nodes, m->triangles) == Approx(0.02 * 0.004 * 0.002).epsilon(1e-6));
}

TEST_CASE("surface: organ ellipsoid STL merges its per-facet corners", "[mesh][surface][assets]") {
  auto m = load_surface_mesh(mesh_path("organ_ellipsoid.stl"));
  REQUIRE(m.ok());
  // A closed genus-0 surface after merging: V = F/2 + 2.
  CHECK(is_closed_manifold(m->triangles));
  CHECK(m->nodes.size() == m->triangles.size() / 2 + 2);
  const Box b = bounds(m->nodes);
  // The vertices sit on the ellipsoid, so the box is within it and close to its extent.
  CHECK(b.hi.x == Approx(0.06).epsilon(0.02));
  CHECK(b.lo.y == Approx(-0.04).epsilon(0.02));
  CHECK(b.hi.z == Approx(0.025).epsilon(0.02));
  // Nodes lie on the ellipsoid (STL stores float32).
  for (const Vec3& p : m->nodes) {
    const double r = p.x * p.x / 0.0036 + p.y * p.y / 0.0016 + p.z * p.z / 0.000625;
    CHECK(r == Approx(1.0).epsilon(1e-5));
  }
  // Inscribed polyhedron: a little below 4/3 pi a b c; gmsh writes outward normals.
  const double exact = 4.0 / 3.0 * M_PI * 0.06 * 0.04 * 0.025;
  const double vol = enclosed_volume(m->nodes, m->triangles);
  CHECK(vol < exact);
  CHECK(vol == Approx(exact).epsilon(0.05));
}

TEST_CASE("surface: PLY and glTF (with a node transform and load scale)", "[mesh][surface]") {
  auto ply = load_surface_mesh(bad_path("tetra.ply"));
  REQUIRE(ply.ok());
  CHECK(ply->nodes.size() == 4);
  CHECK(enclosed_volume(ply->nodes, ply->triangles) == Approx(1.0 / 6.0));

  // The glTF node scales the unit tetrahedron by 2; loading with scale 0.5 gives it back.
  auto gltf = load_surface_mesh(bad_path("tetra_scaled2.gltf"));
  REQUIRE(gltf.ok());
  CHECK(gltf->nodes.size() == 4);
  CHECK(enclosed_volume(gltf->nodes, gltf->triangles) == Approx(8.0 / 6.0));
  auto half = load_surface_mesh(bad_path("tetra_scaled2.gltf"), 0.5);
  REQUIRE(half.ok());
  CHECK(bounds(half->nodes).hi.x == Approx(1.0));
}

TEST_CASE("surface error: missing file", "[mesh][surface][errors]") {
  CHECK_THAT(surface_error(bad_path("does_not_exist.obj")),
             Catch::Contains("does_not_exist.obj") && Catch::Contains("cannot open"));
}
TEST_CASE("surface error: unreadable format", "[mesh][surface][errors]") {
  CHECK_THAT(surface_error(bad_path("unreadable.xyz")),
             Catch::Contains("unreadable.xyz") && Catch::Contains("assimp cannot read"));
}
TEST_CASE("surface error: no triangles", "[mesh][surface][errors]") {
  CHECK_THAT(surface_error(bad_path("no_triangles.obj")),
             Catch::Contains("no_triangles.obj") && Catch::Contains("no triangles"));
}
TEST_CASE("surface error: NaN coordinate", "[mesh][surface][errors]") {
  CHECK_THAT(surface_error(bad_path("nan_vertex.obj")), Catch::Contains("nan_vertex.obj") && Catch::Contains("NaN"));
}
TEST_CASE("surface error: degenerate triangle", "[mesh][surface][errors]") {
  CHECK_THAT(surface_error(bad_path("degenerate_triangle.obj")),
             Catch::Contains("degenerate_triangle.obj: ") && Catch::Contains("triangle 1") &&
                 Catch::Contains("degenerate (zero area)"));
}
TEST_CASE("surface error: non-manifold edge", "[mesh][surface][errors]") {
  CHECK_THAT(surface_error(bad_path("nonmanifold_edge.obj")),
             Catch::Contains("nonmanifold_edge.obj: ") && Catch::Contains("shared by 3 triangles") &&
                 Catch::Contains("non-manifold edge"));
}

TEST_CASE("surface: texture coordinates are kept per node, and files without them have none",
          "[mesh][surface]") {
  auto m = load_surface_mesh(bad_path("textured_square.obj"));
  REQUIRE(m.ok());
  REQUIRE(m->nodes.size() == 4);
  REQUIRE(m->uv.size() == 8);
  for (std::size_t i = 0; i < m->nodes.size(); ++i) {
    INFO("node " << i);
    // the file's u runs 0..2 along x (0.02 m), v 0..1 along y (0.01 m)
    CHECK(m->uv[2 * i] == Approx(m->nodes[i].x / 0.01).margin(1e-6));
    CHECK(m->uv[2 * i + 1] == Approx(m->nodes[i].y / 0.01).margin(1e-6));
  }
  auto stl = load_surface_mesh(mesh_path("organ_ellipsoid.stl"));
  REQUIRE(stl.ok());
  CHECK(stl->uv.empty());
}
