// Tetrahedralizes a closed triangle surface with Gmsh (Debian's `gmsh` command, run offline as a
// child process): the surface is written as STL into a private temporary folder, meshed with
// `gmsh -3 -format msh41 -nt 1` (single-threaded, so repeatable), and the result read back with
// the engine's Gmsh reader before it is moved to the output path.
#pragma once

#include <string>

#include "trocar/mesh_io.h"
#include "trocar/result.h"

namespace trocar::assets {

struct TetOptions {
  double max_size = 0.0;      // m, largest tet edge Gmsh aims for; 0: from the surface
  std::string gmsh = "gmsh";  // the program, looked up in PATH
  int optimize = 1;           // Mesh.Optimize
};

struct TetResult {
  VolumeMesh mesh;      // as read back from the written file
  double volume = 0.0;  // sum of tet volumes, m^3
};

/// Fails, naming `where`, for a surface that cannot bound a solid (open, non-manifold,
/// inconsistently oriented, self-intersecting: solid_problem()), when gmsh is missing or fails
/// (its last error line is quoted), or when its output does not read back.
Result<TetResult> tetrahedralize(const SurfaceMesh& surface, const std::string& out_path,
                                 const TetOptions& options, const std::string& where);

}  // namespace trocar::assets
