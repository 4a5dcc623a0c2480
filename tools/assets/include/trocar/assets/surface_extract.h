// One label's surface from a label volume, the seed's VHD path with VTK: discrete flying edges
// on the label's voxels, windowed-sinc smoothing, quadric decimation to a target size, and
// per-vertex texture coordinates (planar for sheets and solids, cylindrical for tubes).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "trocar/assets/label_volume.h"
#include "trocar/mesh_io.h"
#include "trocar/result.h"

namespace trocar::assets {

enum class UvMapping { kPlanar, kCylindrical };

struct ExtractOptions {
  int smoothing_iterations = 20;  // windowed sinc; 20 with pass band 0.1 keeps the volume
  double pass_band = 0.1;
  std::int64_t target_triangles = 3000;  // decimate to about this many (never up)
  UvMapping uv = UvMapping::kPlanar;
  double texture_tile = 0.02;  // m of surface per texture repeat
};

struct LabelSurface {
  SurfaceMesh mesh;                       // m, outward counter-clockwise triangles
  std::vector<std::array<double, 2>> uv;  // one per node
  std::int64_t voxels = 0;                // voxels carrying the label
  double voxel_volume = 0.0;              // voxels * voxel volume, m^3
  std::string decimator;                  // "quadric", or "none" where decimating broke closedness
};

/// Extracts label `id`. The label's voxels are copied into a zero-padded box first, so the
/// surface is closed even where the structure touches the volume's edge. Errors: the label has
/// no voxels; VTK produced no triangles.
Result<LabelSurface> extract_label_surface(const LabelVolume& volume, std::uint8_t id,
                                           const ExtractOptions& options, const std::string& where);

/// Writes a Wavefront OBJ (positions in m with 7 decimals, i.e. 0.1 um; texture coordinates),
/// with a comment header naming the structure.
Result<void> write_obj(const LabelSurface& surface, const std::string& path,
                       const std::string& name);

}  // namespace trocar::assets
