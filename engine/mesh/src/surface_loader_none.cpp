// load_surface_mesh() in a build without assimp (TROCAR_WITH_ASSIMP=OFF): the declaration stays,
// so callers compile unchanged, and a call says why it cannot load the file. Gmsh volumes
// (load_gmsh) need no assimp and still load.
#include <string>

#include "trocar/mesh_io.h"

namespace trocar {

Result<SurfaceMesh> load_surface_mesh(const std::string& path, double /*scale*/) {
  return make_error(path, "surface meshes (OBJ, STL, PLY, glTF) need assimp, and this build has none "
                          "(configured with TROCAR_WITH_ASSIMP=OFF); use a Gmsh .msh volume or rebuild "
                          "with TROCAR_WITH_ASSIMP=ON");
}

bool surface_import_available() { return false; }

}  // namespace trocar
