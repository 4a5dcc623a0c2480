// The asset pipeline on a small synthetic label volume, with real VTK and the real gmsh: every
// extracted surface is closed, oriented, free of self-intersections and encloses the voxel
// volume within 2 %; the tet volumes fill their surfaces; the build writes what the manifest lists.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "assets_test_util.h"
#include "trocar/assets/asset_build.h"
#include "trocar/assets/gmsh_tet.h"
#include "trocar/assets/label_volume.h"
#include "trocar/assets/peritoneum_drape.h"
#include "trocar/assets/surface_extract.h"
#include "trocar/mesh_io.h"
#include "trocar/surface_check.h"

using namespace trocar;
using namespace trocar::assets;
using namespace trocar::test;

TEST_CASE("pipeline: each label's surface is closed, not self-intersecting, volume within 2 %",
          "[assets][pipeline]") {
  const LabelVolume v = small_volume();
  for (std::uint8_t id = 1; id <= 4; ++id) {
    ExtractOptions o;
    o.target_triangles = 800;
    o.uv = id == 3 ? UvMapping::kCylindrical : UvMapping::kPlanar;
    auto s = extract_label_surface(v, id, o, "small");
    REQUIRE(s.ok());
    const SurfaceReport r = check_surface(s->mesh);
    INFO("label " << int(id) << ": " << r.boundary_edges << " boundary, " << r.nonmanifold_edges
                  << " non-manifold edges, " << r.triangles << " triangles, decimator "
                  << s->decimator);
    CHECK(r.closed);
    CHECK(r.oriented);
    CHECK(r.self_intersections == 0);
    // the target, or up to 4x it when quadric decimation is retried, or undecimated if all fail
    CHECK((s->decimator == "none" || r.triangles <= 4 * 800));
    CHECK(r.volume == Approx(s->voxel_volume).epsilon(0.02));
    // texture coordinates: one per node, finite
    REQUIRE(s->uv.size() == s->mesh.nodes.size());
    for (const auto& t : s->uv) CHECK((std::isfinite(t[0]) && std::isfinite(t[1])));
  }
}

TEST_CASE("pipeline: gmsh fills a closed surface with tets of the same volume",
          "[assets][pipeline][gmsh]") {
  ScratchDir dir;
  auto s = extract_label_surface(small_volume(), 1, ExtractOptions{}, "small");
  REQUIRE(s.ok());
  const double surface_volume = check_surface(s->mesh).volume;
  auto tets = tetrahedralize(s->mesh, dir.file("ball.msh"), TetOptions{}, "ball");
  REQUIRE(tets.ok());
  CHECK(tets->mesh.tetrahedra.size() > 100);
  // the tets fill exactly the surface gmsh was given (it does not remesh the boundary)
  CHECK(tets->volume == Approx(surface_volume).epsilon(1e-6));
  auto back = load_gmsh(dir.file("ball.msh"));
  REQUIRE(back.ok());
  CHECK(back->tetrahedra.size() == tets->mesh.tetrahedra.size());
}

TEST_CASE("pipeline: tet refuses an open and a self-intersecting surface",
          "[assets][pipeline][bad]") {
  ScratchDir dir;
  auto s = extract_label_surface(small_volume(), 2, ExtractOptions{}, "small");
  REQUIRE(s.ok());
  SurfaceMesh open = s->mesh;
  open.triangles.pop_back();
  auto r1 = tetrahedralize(open, dir.file("open.msh"), TetOptions{}, "open.obj");
  REQUIRE_FALSE(r1.ok());
  CHECK(r1.error().message().find("open.obj: open surface: 3 boundary edges") == 0);
  CHECK_FALSE(std::filesystem::exists(dir.file("open.msh")));

  SurfaceMesh crossing = s->mesh;  // the block and a shifted copy of itself
  const auto n = static_cast<std::int32_t>(crossing.nodes.size());
  for (std::size_t i = 0; i < s->mesh.nodes.size(); ++i)
    crossing.nodes.push_back(s->mesh.nodes[i] + Vec3{0.004, 0.003, 0.002});
  for (const Triangle& t : s->mesh.triangles)
    crossing.triangles.push_back({{t.v[0] + n, t.v[1] + n, t.v[2] + n}});
  auto r2 = tetrahedralize(crossing, dir.file("x.msh"), TetOptions{}, "crossing.stl");
  REQUIRE_FALSE(r2.ok());
  CHECK(r2.error().message().find("crossing.stl: self-intersecting surface") == 0);
}

TEST_CASE("pipeline: build writes surfaces, tets, textures and a manifest listing them",
          "[assets][pipeline][build]") {
  ScratchDir dir;
  REQUIRE(write_label_volume(small_volume(), dir.file("volume.vti")).ok());
  write_file(dir.file("labels.csv"), small_labels_csv());
  BuildOptions o;
  o.dir = dir.path();
  o.regions = false;  // the synthetic volume has none of the phantom's structures
  o.target_triangles = 600;
  auto r = build_assets(o);
  REQUIRE(r.ok());
  REQUIRE(r->structures.size() == 5);  // the four labels and the draped peritoneum
  CHECK(r->structures.back().name == "peritoneum");
  CHECK(std::filesystem::exists(dir.file("surfaces/peritoneum.obj")));
  for (const StructureReport& s : r->structures) {
    INFO(s.name);
    if (s.name == "peritoneum") continue;  // an open sheet: the drape test checks it
    CHECK(std::filesystem::exists(dir.file("surfaces/" + s.name + ".obj")));
    CHECK(std::filesystem::exists(dir.file("volumes/" + s.name + ".msh")) ==
          (s.kind == "deformable"));
    CHECK((s.kind == "deformable") == (s.tetrahedra > 0));
    CHECK(s.surface_volume == Approx(s.voxel_volume).epsilon(0.02));
    // the OBJ reads back through the engine's importer (assimp) as the same closed surface
    if (surface_import_available()) {
      auto back = load_surface_mesh(dir.file("surfaces/" + s.name + ".obj"));
      REQUIRE(back.ok());
      CHECK(static_cast<std::int64_t>(back->triangles.size()) == s.triangles);
      CHECK(check_surface(*back).closed);
    }
  }
  for (const char* t : {"muscle", "bone", "artery", "fascia"}) {
    CHECK(std::filesystem::file_size(dir.file(std::string("textures/") + t + ".png")) > 1000);
  }
  std::ifstream json(dir.file("manifest.json"));
  std::stringstream text;
  text << json.rdbuf();
  CHECK(text.str().find("\"surface\": \"surfaces/vessel.obj\"") != std::string::npos);
  CHECK(text.str().find("\"volume_mesh\": \"volumes/ball.msh\"") != std::string::npos);
  CHECK(std::filesystem::exists(dir.file("manifest.lua")));
}

TEST_CASE("pipeline: the peritoneum drapes over the highest tissue, never into it", "[assets][pipeline][drape]") {
  // a 40 x 30 mm floor at z in [0, 2) mm with a 10 x 10 x 8 mm block on it (1 mm voxels)
  LabelVolume v;
  v.nx = 41;
  v.ny = 31;
  v.nz = 12;
  v.spacing = {0.001, 0.001, 0.001};
  v.labels.assign(static_cast<std::size_t>(v.nx * v.ny * v.nz), 0);
  for (int k = 0; k < v.nz; ++k)
    for (int j = 0; j < v.ny; ++j)
      for (int i = 0; i < v.nx; ++i)
        if (k < 2 || (i >= 15 && i < 25 && j >= 10 && j < 20 && k < 10)) v.labels[v.index(i, j, k)] = 1;
  DrapeOptions o;  // 5 mm grid, 3 mm reach, 1 mm lift
  auto s = drape_peritoneum(v, o, "test");
  REQUIRE(s.ok());
  REQUIRE(s->mesh.nodes.size() == 9u * 7u);  // 40 / 5 + 1 by 30 / 5 + 1
  CHECK(s->mesh.triangles.size() == 2u * 8u * 6u);
  CHECK(s->uv.size() == s->mesh.nodes.size());
  const double floor_top = 0.0015, block_top = 0.0095;  // upper faces of the top voxels, m
  for (const Vec3& p : s->mesh.nodes) {
    const bool over_block = p.x >= 0.015 - 0.003 && p.x <= 0.024 + 0.003 && p.y >= 0.010 - 0.003 && p.y <= 0.019 + 0.003;
    INFO(p.x << " " << p.y << " " << p.z);
    CHECK(p.z >= (over_block ? block_top : floor_top) + 0.001 - 1e-12);  // never into the tissue
  }
  // the node over the block's centre (20, 15) mm lies 1 mm above it; a corner 1 mm above the floor
  CHECK(s->mesh.nodes[4 + 9 * 3].z == Approx(block_top + 0.001).margin(1e-9));
  // far from the block the sheet lies on the floor (a little above: the tent and the smoothing)
  CHECK(s->mesh.nodes[0].z >= floor_top + 0.001 - 1e-12);
  CHECK(s->mesh.nodes[0].z <= floor_top + 0.001 + 0.0015);
  // the tent: no slope between neighbours exceeds max_slope
  for (std::size_t j = 0; j < 7; ++j)
    for (std::size_t i = 0; i + 1 < 9; ++i) {
      CHECK(std::fabs(s->mesh.nodes[j * 9 + i + 1].z - s->mesh.nodes[j * 9 + i].z) <= o.max_slope * o.spacing + 1e-12);
      if (j + 1 < 7) CHECK(std::fabs(s->mesh.nodes[(j + 1) * 9 + i].z - s->mesh.nodes[j * 9 + i].z) <= o.max_slope * o.spacing + 1e-12);
    }
  // hostile options
  o.spacing = 0.0;
  CHECK_FALSE(drape_peritoneum(v, o, "test").ok());
  o.spacing = 0.0001;
  CHECK_FALSE(drape_peritoneum(v, o, "test").ok());
}
