// TissueAppearance: display-only data the world carries to the render snapshot. Planar texture
// coordinates follow the documented projection (the two longest bounding-box axes, in repeats of
// texture_scale from the box's minimum corner); explicit coordinates are checked and kept.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "trocar/mesh_builders.h"
#include "trocar/tissue_appearance.h"
#include "trocar/world.h"

using namespace trocar;

namespace {

WorldDef sheet_world() {
  GridDef g;
  g.nx = 5;  // 4 cm along x
  g.ny = 3;  // 2 cm along y
  g.dx = g.dy = 0.01;
  WorldDef w;
  TissueDef t;
  t.name = "sheet";
  t.model = build_grid(g).value();
  for (Vec3& p : t.model.node_rest_pos) p += Vec3{-0.02, 0.05, 0.003};
  for (double& m : t.model.node_mass) m = 1e-4;        // kg; the physics is not the subject here
  for (double& k : t.model.spring_stiffness) k = 1.0;  // N/m
  w.tissues.push_back(std::move(t));
  return w;
}

std::string error_of(WorldDef w) {
  auto r = create_world(std::move(w));
  return r.ok() ? std::string("(created)") : r.error().message();
}

}  // namespace

TEST_CASE("appearance: planar texture coordinates project onto the two longest axes",
          "[world][appearance]") {
  // a 3 x 1 x 2 box of corners: u along x (longest), v along z (second), y dropped
  const std::vector<Vec3> box = {{1, 5, 2}, {4, 5, 2}, {1, 6, 4}, {4, 6, 4}};
  const std::vector<float> uv = planar_texture_coords(box, 0.5);
  REQUIRE(uv.size() == 8);
  CHECK(uv[0] == 0.0f);
  CHECK(uv[1] == 0.0f);
  CHECK(uv[2] == Approx(6.0));  // 3 m / 0.5 m per repeat
  CHECK(uv[3] == 0.0f);
  CHECK(uv[6] == Approx(6.0));
  CHECK(uv[7] == Approx(4.0));  // 2 m along z
  // ties keep x before y: a square sheet in the xy plane
  const std::vector<float> sq = planar_texture_coords({{0, 0, 0}, {1, 1, 0}}, 1.0);
  CHECK(sq[2] == 1.0f);
  CHECK(sq[3] == 1.0f);
}

TEST_CASE("appearance: the snapshot carries texture, coordinates, opacity and specular",
          "[world][appearance]") {
  WorldDef w = sheet_world();
  w.tissues[0].appearance.texture = "some/texture.png";
  w.tissues[0].appearance.texture_scale = 0.02;
  w.tissues[0].appearance.opacity = 0.55;
  w.tissues[0].appearance.specular = 0.9;
  auto world = create_world(w);
  INFO(error_of(w));
  REQUIRE(world.ok());
  RenderSnapshot s;
  world->fill_render_snapshot(s);
  const TissueAppearance& a = s.tissues.at(0).appearance;
  CHECK(a.texture == "some/texture.png");
  CHECK(a.opacity == 0.55);
  CHECK(a.specular == 0.9);
  REQUIRE(a.uv.size() == 2 * 15);
  // the far corner (node 14: x = 2 cm, y = 7 cm) is 4 cm and 2 cm from the minimum corner
  CHECK(a.uv[28] == Approx(2.0));
  CHECK(a.uv[29] == Approx(1.0));
  // def() keeps what the host gave (no coordinates: the world made them)
  CHECK(world->def().tissues[0].appearance.uv.empty());
}

TEST_CASE("appearance: explicit texture coordinates are kept, and wrong ones are rejected",
          "[world][appearance]") {
  WorldDef w = sheet_world();
  w.tissues[0].appearance.uv.assign(30, 0.25f);
  auto world = create_world(w);
  REQUIRE(world.ok());
  RenderSnapshot s;
  world->fill_render_snapshot(s);
  CHECK(s.tissues[0].appearance.uv == std::vector<float>(30, 0.25f));

  w.tissues[0].appearance.uv.assign(28, 0.0f);
  CHECK(error_of(w) == "tissue 'sheet': appearance.uv has 28 values, expected 2 per node (30)");
  w.tissues[0].appearance.uv.assign(30, 0.0f);
  w.tissues[0].appearance.uv[7] = std::numeric_limits<float>::quiet_NaN();
  CHECK(error_of(w) == "tissue 'sheet': appearance.uv has a NaN or infinite value");
  w.tissues[0].appearance.uv.clear();
  w.tissues[0].appearance.opacity = 1.5;
  CHECK(error_of(w) == "tissue 'sheet': opacity 1.5 is out of range [0, 1]");
}
