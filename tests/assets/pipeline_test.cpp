// The asset pipeline on a small synthetic label volume, with real VTK and the real gmsh: every
// extracted surface is closed, oriented, free of self-intersections and encloses the voxel
// volume within 2 %; the tet volumes fill their surfaces; the build writes what the manifest lists.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "assets_test_util.h"
#include "trocar/assets/asset_build.h"
#include "trocar/assets/gmsh_tet.h"
#include "trocar/assets/label_volume.h"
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
  REQUIRE(r->structures.size() == 4);
  for (const StructureReport& s : r->structures) {
    INFO(s.name);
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
