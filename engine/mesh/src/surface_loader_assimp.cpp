// Surface meshes through assimp (OBJ, STL, PLY, glTF, ...): all meshes of the scene with their node
// transforms applied, triangulated, vertices merged by position, then checked.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <string>
#include <tuple>

#include "trocar/mesh_builders.h"
#include "trocar/mesh_io.h"

namespace trocar {

bool surface_import_available() { return true; }

Result<SurfaceMesh> load_surface_mesh(const std::string& path, double scale) {
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    return make_error(path, "scale must be a finite positive factor, got " + std::to_string(scale));
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return make_error(path, "cannot open file (missing or not a regular file)");
  }
  Assimp::Importer importer;
  // Only positions and the first texture-coordinate channel are used: drop the rest early. Vertices are merged below by exact position
  // across all meshes; assimp's JoinIdenticalVertices is not used because it compares normals
  // (STL corners would stay separate) and silently merges NaN vertices with real ones.
  importer.SetPropertyInteger(
      AI_CONFIG_PP_RVC_FLAGS,
      aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS | aiComponent_COLORS |
          aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
          aiComponent_TEXTURES | aiComponent_LIGHTS | aiComponent_CAMERAS | aiComponent_MATERIALS);
  // No FindDegenerates/FindInvalidData: broken input must be reported, not silently repaired.
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_RemoveComponent | aiProcess_Triangulate | aiProcess_PreTransformVertices);
  if (scene == nullptr) {
    return make_error(path, std::string("assimp cannot read the file: ") + importer.GetErrorString());
  }

  // Gather all triangles of all meshes as corner positions.
  // Texture coordinates count only if every mesh has them (a partly textured file has none).
  std::vector<Vec3> corners;
  std::vector<float> corner_uv;  // 2 per corner
  bool textured = scene->mNumMeshes > 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) textured = textured && scene->mMeshes[m]->HasTextureCoords(0);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      for (unsigned k = 0; k < 3; ++k) {
        const aiVector3D& v = mesh->mVertices[face.mIndices[k]];
        corners.push_back({static_cast<double>(v.x) * scale, static_cast<double>(v.y) * scale,
                           static_cast<double>(v.z) * scale});
        if (textured) {
          const aiVector3D& t = mesh->mTextureCoords[0][face.mIndices[k]];
          corner_uv.push_back(std::isfinite(t.x) ? t.x : 0.0f);  // a NaN coordinate draws as 0
          corner_uv.push_back(std::isfinite(t.y) ? t.y : 0.0f);
        }
      }
    }
  }
  if (corners.empty()) return make_error(path, "the file contains no triangles");
  for (std::size_t i = 0; i < corners.size(); ++i) {
    if (!is_finite(corners[i])) {
      return make_error(path, "triangle " + std::to_string(i / 3) +
                                  " has a vertex with a NaN or infinite coordinate");
    }
  }
  // Merge corners with identical positions (across meshes as well), numbering nodes in order of
  // first appearance.
  std::vector<std::size_t> order(corners.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto key = [&corners](std::size_t i) {
    return std::make_tuple(corners[i].x, corners[i].y, corners[i].z);
  };
  std::stable_sort(order.begin(), order.end(),
                   [&key](std::size_t x, std::size_t y) { return key(x) < key(y); });
  std::vector<std::size_t> rep(corners.size());  // first corner with the same position
  for (std::size_t i = 0; i < order.size(); ++i) {
    rep[order[i]] = (i > 0 && corners[order[i]] == corners[order[i - 1]]) ? rep[order[i - 1]] : order[i];
  }
  SurfaceMesh out;
  std::vector<std::int32_t> node_of_corner(corners.size(), -1);
  out.triangles.resize(corners.size() / 3);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    std::int32_t& node = node_of_corner[rep[i]];
    if (node < 0) {
      node = static_cast<std::int32_t>(out.nodes.size());
      out.nodes.push_back(corners[i]);
      if (textured) out.uv.insert(out.uv.end(), {corner_uv[2 * i], corner_uv[2 * i + 1]});
    }
    out.triangles[i / 3].v[i % 3] = node;
  }
  if (auto r = check_triangle_surface(out.nodes, out.triangles, path); !r) return r.error();
  return out;
}

}  // namespace trocar
