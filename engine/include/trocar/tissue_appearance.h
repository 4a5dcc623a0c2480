// TissueAppearance: how a viewer draws a tissue (texture, texture coordinates, translucency,
// gloss). Display-only data that the world carries from TissueDef to the render snapshot; the
// physics never reads it. The engine does not open the texture file: the scenario loader checks
// it, a viewer decodes it.
#pragma once

#include <string>
#include <vector>

#include "trocar/vec3.h"

namespace trocar {

struct TissueAppearance {
  /// PNG file of the surface texture as the host resolved it ("" = the viewer's own procedural
  /// texture). The texture multiplies the tissue's display colour.
  std::string texture;
  /// (2 x nnode) texture coordinates u, v per node, in texture repeats (the texture tiles), e.g.
  /// from a mesh file. Empty: create_world() projects the rest shape with planar_texture_coords()
  /// at texture_scale, so the world's copy is never empty for a tissue with nodes.
  std::vector<float> uv;
  /// m, the length of tissue one texture repeat covers (planar coordinates only).
  double texture_scale = 0.03;
  /// 1 = opaque; below 1 the tissue is translucent (a peritoneum over the landmarks, 0.5..0.7).
  double opacity = 1.0;
  /// Strength of the specular highlight, 0 (matt) .. 1 (wet, glistening).
  double specular = 0.5;
};

/// Planar texture coordinates of `nodes`: each node is projected onto the two longest axes of the
/// nodes' bounding box (the first of them u, the second v; ties keep x before y before z), measured
/// from the box's minimum corner, in repeats of `metres_per_repeat` (m, > 0). A sheet gets its own
/// plane; a block the plane of its two largest extents, so its thin sides show the texture
/// stretched along one axis. Returns 2 x nodes.size() values.
std::vector<float> planar_texture_coords(const std::vector<Vec3>& nodes, double metres_per_repeat);

}  // namespace trocar
