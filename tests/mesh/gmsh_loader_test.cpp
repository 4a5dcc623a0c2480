// Gmsh .msh 4.1 reader: every shipped asset loads with its expected extent and volume, and each
// broken file in tests/data/meshes produces an error naming the file, the line and the problem.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "mesh_test_util.h"
#include "trocar/mesh_io.h"
#include "trocar/mesh_reorder.h"

using namespace trocar;
using namespace trocar::test;

namespace {

std::string gmsh_error(const std::string& file) {
  auto r = load_gmsh(bad_path(file));
  return r.ok() ? std::string("(loaded without error)") : r.error().message();
}

}  // namespace

TEST_CASE("gmsh: the 0.32 x 0.24 m plate", "[mesh][gmsh][assets]") {
  auto mesh = load_gmsh(mesh_path("plate_32x24.msh"));
  REQUIRE(mesh.ok());
  CHECK(mesh->tetrahedra.empty());
  CHECK(mesh->nodes.size() >= 300);
  CHECK(mesh->nodes.size() <= 800);
  CHECK(mesh->node_tags.size() == mesh->nodes.size());
  const Box b = bounds(mesh->nodes);
  CHECK(b.lo.x == Approx(0.0).margin(1e-12));
  CHECK(b.lo.y == Approx(0.0).margin(1e-12));
  CHECK(b.hi.x == Approx(0.32).epsilon(1e-12));
  CHECK(b.hi.y == Approx(0.24).epsilon(1e-12));
  CHECK(b.lo.z == 0.0);
  CHECK(b.hi.z == 0.0);
  CHECK(total_area(mesh->nodes, mesh->triangles) == Approx(0.32 * 0.24).epsilon(1e-10));

  TriangleMeshOptions flex;
  flex.flexion_springs = true;
  auto model = load_gmsh_model(mesh_path("plate_32x24.msh"), 1.0, flex);
  REQUIRE(model.ok());
  double min_nz = 0.0;
  CHECK(total_area(model->node_rest_pos, model->surface_triangles, &min_nz) == Approx(0.0768).epsilon(1e-10));
  CHECK(min_nz == Approx(1.0));
  // Euler for a disc-like planar mesh: V - E + F = 1, so E = V + F - 1 structural springs.
  CHECK(count_role(*model, SpringRole::kStructural) ==
        model->node_count() + static_cast<std::int32_t>(model->surface_triangles.size()) - 1);
  CHECK(count_role(*model, SpringRole::kFlexion) > model->node_count());
}

TEST_CASE("gmsh: the plate with a 0.06 m hole", "[mesh][gmsh][assets]") {
  auto mesh = load_gmsh(mesh_path("plate_32x24_hole.msh"));
  REQUIRE(mesh.ok());
  CHECK(mesh->nodes.size() >= 300);
  CHECK(mesh->nodes.size() <= 800);
  // The hole's rim is a polygon inscribed in the circle: the area is a little above the exact one.
  const double exact = 0.32 * 0.24 - M_PI * 0.06 * 0.06;
  const double area = total_area(mesh->nodes, mesh->triangles);
  CHECK(area > exact);
  CHECK(area == Approx(exact).epsilon(3e-3));
  // No node inside the hole.
  for (const Vec3& p : mesh->nodes) CHECK(std::hypot(p.x - 0.16, p.y - 0.12) >= 0.06 - 1e-9);
  auto model = load_gmsh_model(mesh_path("plate_32x24_hole.msh"));
  REQUIRE(model.ok());
  // Annulus-like: V - E + F = 0.
  CHECK(count_role(*model, SpringRole::kStructural) ==
        model->node_count() + static_cast<std::int32_t>(model->surface_triangles.size()));
}

TEST_CASE("gmsh: the R 0.05 m x L 0.15 m shaft", "[mesh][gmsh][assets]") {
  auto model = load_gmsh_model(mesh_path("shaft_r5_l15.msh"));
  REQUIRE(model.ok());
  CHECK(model->node_count() >= 500);
  CHECK(model->node_count() <= 2000);
  const Box b = bounds(model->node_rest_pos);
  CHECK(b.lo.z == Approx(0.0).margin(1e-12));
  CHECK(b.hi.z == Approx(0.15).epsilon(1e-12));
  // Nodes on the mantle lie on the circle R = 0.05 m, none outside it.
  double rmax = 0.0;
  for (const Vec3& p : model->node_rest_pos) rmax = std::max(rmax, std::hypot(p.x, p.y));
  CHECK(rmax == Approx(0.05).epsilon(1e-9));
  CHECK(b.lo.x >= -0.05 * (1 + 1e-9));
  CHECK(b.lo.y == Approx(-0.05).epsilon(0.01));
  double min_vol = 0.0;
  const double vol = tet_volume_sum(model->node_rest_pos, model->tetrahedra, &min_vol);
  CHECK(min_vol > 0.0);
  // Inscribed polygonal cross-section: slightly below pi R^2 L.
  CHECK(vol < M_PI * 0.05 * 0.05 * 0.15);
  CHECK(vol == Approx(M_PI * 0.05 * 0.05 * 0.15).epsilon(0.02));
  CHECK(is_closed_manifold(model->surface_triangles));
  CHECK(enclosed_volume(model->node_rest_pos, model->surface_triangles) == Approx(vol).epsilon(1e-10));
  CHECK(rest_lengths_match_geometry(*model));

  // Renumbering keeps it valid and does not widen the bandwidth.
  const std::int32_t bw = spring_bandwidth(*model);
  reorder_nodes_rcm(*model);
  CHECK(spring_bandwidth(*model) <= bw);
  CHECK(tet_volume_sum(model->node_rest_pos, model->tetrahedra) == Approx(vol).epsilon(1e-12));
}

TEST_CASE("gmsh: the 0.1 m cube and the 0.12 x 0.10 x 0.03 m tissue block", "[mesh][gmsh][assets]") {
  struct Case {
    const char* file;
    Vec3 size;
    int min_nodes, max_nodes;
  };
  for (const Case& c : {Case{"cube_10.msh", {0.1, 0.1, 0.1}, 50, 1000},
                        Case{"tissue_block.msh", {0.12, 0.10, 0.03}, 1000, 3000}}) {
    INFO(c.file);
    auto model = load_gmsh_model(mesh_path(c.file));
    REQUIRE(model.ok());
    CHECK(model->node_count() >= c.min_nodes);
    CHECK(model->node_count() <= c.max_nodes);
    const Box b = bounds(model->node_rest_pos);
    for (int k = 0; k < 3; ++k) {
      CHECK(b.lo[k] == Approx(0.0).margin(1e-12));
      CHECK(b.hi[k] == Approx(c.size[k]).epsilon(1e-12));
    }
    double min_vol = 0.0;
    const double box = c.size.x * c.size.y * c.size.z;
    CHECK(tet_volume_sum(model->node_rest_pos, model->tetrahedra, &min_vol) == Approx(box).epsilon(1e-10));
    CHECK(min_vol > 0.0);
    CHECK(enclosed_volume(model->node_rest_pos, model->surface_triangles) == Approx(box).epsilon(1e-10));
  }
}

TEST_CASE("gmsh: sparse node tags, other element types and unknown sections are handled", "[mesh][gmsh]") {
  // two_triangles.msh: node tags 10..40, a point (type 15) and a line (type 1) element, and a
  // $PhysicalNames section, none of which may disturb the two triangles.
  auto mesh = load_gmsh(bad_path("two_triangles.msh"));
  REQUIRE(mesh.ok());
  CHECK(mesh->nodes.size() == 4);
  CHECK(mesh->node_tags == std::vector<std::int64_t>{10, 20, 30, 40});
  REQUIRE(mesh->triangles.size() == 2);
  CHECK(mesh->tetrahedra.empty());
  CHECK(mesh->triangles[1].v[0] == 0);
  CHECK(mesh->triangles[1].v[1] == 2);
  CHECK(mesh->triangles[1].v[2] == 3);
  CHECK(total_area(mesh->nodes, mesh->triangles) == Approx(1.0));
}

TEST_CASE("gmsh: scale converts file units to metres", "[mesh][gmsh]") {
  auto mm = load_gmsh(bad_path("one_tet.msh"), 1e-3);
  REQUIRE(mm.ok());
  REQUIRE(mm->tetrahedra.size() == 1);
  const auto& p = mm->nodes;
  CHECK(tet_signed_volume(p[0], p[1], p[2], p[3]) == Approx(1e-9 / 6.0));
  auto bad = load_gmsh(bad_path("one_tet.msh"), -1.0);
  REQUIRE_FALSE(bad.ok());
  CHECK_THAT(bad.error().message(), Catch::Contains("scale"));
}

TEST_CASE("gmsh error: missing file", "[mesh][gmsh][errors]") {
  CHECK_THAT(gmsh_error("does_not_exist.msh"), Catch::Contains("does_not_exist.msh") && Catch::Contains("not found"));
}
TEST_CASE("gmsh error: not a .msh file", "[mesh][gmsh][errors]") {
  CHECK_THAT(gmsh_error("not_msh.msh"), Catch::Contains("not_msh.msh:1: ") && Catch::Contains("not a Gmsh .msh file"));
}
TEST_CASE("gmsh error: wrong version", "[mesh][gmsh][errors]") {
  CHECK_THAT(gmsh_error("wrong_version.msh"),
             Catch::Contains("wrong_version.msh:2: ") && Catch::Contains("unsupported .msh version 2.2"));
}
TEST_CASE("gmsh error: binary file", "[mesh][gmsh][errors]") {
  CHECK_THAT(gmsh_error("binary_flag.msh"), Catch::Contains("binary_flag.msh:2: ") && Catch::Contains("binary"));
}
TEST_CASE("gmsh error: missing $Nodes section", "[mesh][gmsh][errors]") {
  CHECK_THAT(gmsh_error("missing_nodes.msh"), Catch::Contains("missing_nodes.msh") && Catch::Contains("no $Nodes section"));
}
TEST_CASE("gmsh error: missing $Elements section", "[mesh][gmsh][errors]") {
  CHECK_THAT(gmsh_error("missing_elements.msh"),
             Catch::Contains("missing_elements.msh") && Catch::Contains("no $Elements section"));
}
TEST_CASE("gmsh error: truncated file", "[mesh][gmsh][errors]") {
  CHECK_THAT(gmsh_error("truncated.msh"), Catch::Contains("truncated.msh:12: ") &&
                                              Catch::Contains("unexpected end of file") &&
                                              Catch::Contains("node coordinates"));
}
TEST_CASE("gmsh error: NaN coordinate", "[mesh][gmsh][errors]") {
  CHECK_THAT(gmsh_error("nan_coordinate.msh"),
             Catch::Contains("nan_coordinate.msh:13: ") && Catch::Contains("node tag 3 has a NaN"));
}
TEST_CASE("gmsh error: malformed number", "[mesh][gmsh][errors]") {
  CHECK_THAT(gmsh_error("bad_number.msh"),
             Catch::Contains("bad_number.msh:13: ") && Catch::Contains("expected a number") &&
                 !Catch::Contains("'1x'"));
}
TEST_CASE("gmsh error: inverted tetrahedron", "[mesh][gmsh][errors]") {
  CHECK_THAT(gmsh_error("inverted_tet.msh"),
             Catch::Contains("inverted_tet.msh:19: ") && Catch::Contains("tetrahedron element 1 is inverted"));
}
TEST_CASE("gmsh error: zero-volume tetrahedron", "[mesh][gmsh][errors]") {
  CHECK_THAT(gmsh_error("zero_volume_tet.msh"),
             Catch::Contains("zero_volume_tet.msh:19: ") && Catch::Contains("zero volume"));
}
TEST_CASE("gmsh error: dangling node tag", "[mesh][gmsh][errors]") {
  CHECK_THAT(gmsh_error("dangling_node_tag.msh"),
             Catch::Contains("dangling_node_tag.msh:19: ") && Catch::Contains("node tag 9") &&
                 Catch::Contains("dangling node tag"));
}
TEST_CASE("gmsh error: duplicate node tag", "[mesh][gmsh][errors]") {
  CHECK_THAT(gmsh_error("duplicate_node_tag.msh"),
             Catch::Contains("duplicate_node_tag.msh:10: ") && Catch::Contains("duplicate node tag 2"));
}
TEST_CASE("gmsh error: degenerate triangle", "[mesh][gmsh][errors]") {
  CHECK_THAT(gmsh_error("degenerate_triangle.msh"),
             Catch::Contains("degenerate_triangle.msh:17: ") && Catch::Contains("triangle element 7 is degenerate"));
}
