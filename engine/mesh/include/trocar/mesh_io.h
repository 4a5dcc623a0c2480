// Mesh files: surface meshes through assimp (OBJ, STL, PLY, glTF) and volume meshes from Gmsh
// .msh version 4 ASCII. Loaders return geometry and topology; a builder in mesh_builders.h turns
// them into a TissueModel. Every error names the file and the problem.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "trocar/mesh_builders.h"
#include "trocar/result.h"
#include "trocar/tissue_model.h"

namespace trocar {

struct SurfaceMesh {
  std::vector<Vec3> nodes;          // m (after `scale`)
  std::vector<Triangle> triangles;
  /// (2 x nodes) texture coordinates u, v from the file's first channel, or empty if the file has
  /// none. Where merged corners disagree (a texture seam) the node keeps its first corner's.
  std::vector<float> uv;
};

struct VolumeMesh {
  std::vector<Vec3> nodes;                // m (after `scale`); only nodes some kept element uses
  std::vector<Tetrahedron> tetrahedra;    // empty for a 2D (triangle-only) .msh
  std::vector<Triangle> triangles;        // 2D elements of the file (boundary or plate mesh)
  std::vector<std::int64_t> node_tags;    // (nodes) the Gmsh tag of each node, for messages
};

/// Loads a surface mesh with assimp, merging coincident vertices. `scale` converts file units to m.
/// Errors: missing file, unreadable format, no triangles, NaN coordinates, degenerate triangles,
/// non-manifold edges; in a build without assimp (TROCAR_WITH_ASSIMP=OFF), always an error saying so.
Result<SurfaceMesh> load_surface_mesh(const std::string& path, double scale = 1.0);

/// True when this build can load surface meshes (it was built with assimp).
bool surface_import_available();

/// Loads a Gmsh .msh version 4.1 ASCII file (`gmsh ... -format msh41`): nodes, 4-node tetrahedra
/// (type 4) and 3-node triangles (type 2); other element types (points, lines, higher order) are
/// skipped, as are sections other than $MeshFormat, $Nodes and $Elements. Node tags may be sparse.
/// Errors name the file and line ("file.msh:42: ..."): missing file, not a .msh file, a version
/// other than 4.1 or a binary file, missing or malformed sections, wrong counts, NaN coordinates,
/// duplicate or dangling node tags, zero-volume or inverted tets, degenerate triangles.
/// The file must be a regular file of at most 256 MiB; messages never quote the file's contents.
Result<VolumeMesh> load_gmsh(const std::string& path, double scale = 1.0);

/// The same decoder on text in memory (`name` is what messages print as the file); the fuzz target
/// tests/fuzz/fuzz_gmsh.cpp drives it.
Result<VolumeMesh> parse_gmsh(const std::string& text, const std::string& name, double scale = 1.0);

/// Loads a Gmsh file and builds the TissueModel: build_tet_mesh if it has tetrahedra, otherwise
/// build_triangle_mesh on its triangles (a plate). The model is named after the file.
Result<TissueModel> load_gmsh_model(const std::string& path, double scale = 1.0,
                                    const TriangleMeshOptions& plate_options = {});

}  // namespace trocar
