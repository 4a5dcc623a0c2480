// A tissue's display-only keys (texture, texture_scale, opacity, specular) into its
// TissueAppearance. The texture is confined like a mesh path (asset_paths.h) and its PNG structure
// checked (png_check.h), so a bad file is a load error here and never reaches the viewer.
#include "asset_paths.h"
#include "png_check.h"
#include "scene_readers.h"
#include "trocar/input_file.h"

namespace trocar::lua::detail {

void read_appearance(const DeclReader& r, const SceneContext& ctx, std::vector<float> mesh_uv,
                     std::size_t node_count, TissueAppearance* out) {
  const limits::TissueLimits& b = limits::tissue;
  out->opacity = r.bounded("opacity", out->opacity, b.opacity);
  out->specular = r.bounded("specular", out->specular, b.specular);
  out->texture_scale = r.bounded("texture_scale", out->texture_scale, b.texture_scale);
  // a mesh file's own texture coordinates win over the planar projection (create_world makes that)
  if (mesh_uv.size() == 2 * node_count) out->uv = std::move(mesh_uv);
  if (!r.has("texture")) return;
  const std::string rel = r.string("texture");
  auto resolved = resolve_asset_path(rel, ctx.data_root, ctx.scenario_dir, ctx.data_root,
                                     kMaxTextureBytes, "texture file");
  if (!resolved.ok()) {
    r.problem(r.what() + ": " + resolved.error().message() +
              " (paths are relative to the data folder)");
    return;
  }
  if (auto png = check_texture_png(resolved.value()); !png.ok()) {
    r.problem(r.what() + ": texture: " + png.error().message());
    return;
  }
  out->texture = resolved.value();
}

}  // namespace trocar::lua::detail
