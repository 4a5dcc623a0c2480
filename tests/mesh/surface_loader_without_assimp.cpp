// Built instead of surface_loader_test.cpp when TROCAR_WITH_ASSIMP=OFF (module.cmake): surface
// import is not available and says so, while Gmsh volumes still load.
#include <catch2/catch.hpp>

#include "trocar/mesh_io.h"

TEST_CASE("surface import without assimp is an error that names the option") {
  REQUIRE_FALSE(trocar::surface_import_available());
  const auto r = trocar::load_surface_mesh(TROCAR_SOURCE_DIR "/assets/meshes/organ_ellipsoid.stl");
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message().find("TROCAR_WITH_ASSIMP") != std::string::npos);
  CHECK(r.error().message().find("organ_ellipsoid.stl") != std::string::npos);
}

TEST_CASE("Gmsh volumes load without assimp") {
  const auto r = trocar::load_gmsh(TROCAR_SOURCE_DIR "/assets/meshes/cube_10.msh");
  REQUIRE(r.ok());
  CHECK(r->tetrahedra.size() > 0);
}
