// Shared by `trocar mesh info` (cmd_mesh.cpp) and `trocar mesh tet` (cmd_mesh_tet.cpp, compiled
// only with the asset tooling, TROCAR_WITH_VTK): loading any mesh file and the unit warning.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "trocar/mesh_io.h"
#include "trocar/result.h"
#include "trocar/surface_check.h"

namespace trocar::app {

struct LoadedMesh {
  SurfaceMesh surface;  // a .msh volume's boundary triangles, or the surface
  std::int64_t tetrahedra = 0;
  bool volume_file = false;
};

/// A .msh through the Gmsh reader, anything else through assimp; coordinates times `scale`.
Result<LoadedMesh> load_any_mesh(const std::string& path, double scale);

/// "FILE: warning: ... (guessed unit: mm) ..." when the size does not look like metres, else "".
std::string unit_warning(const std::string& path, const SurfaceReport& report);

using MeshTetFn = int (*)(const std::vector<std::string>& args);
/// set by cmd_mesh_tet.cpp when this build has the asset tooling
MeshTetFn& mesh_tet();

}  // namespace trocar::app
