// A labelled voxel volume: one uint8 label per voxel (0 = background), sampled at the points
// origin + (i, j, k) * spacing. Units are metres. Stored as VTK XML image data (.vti, zlib
// compressed) with the labels as the point-data array "labels".
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "trocar/assets/label_table.h"
#include "trocar/result.h"
#include "trocar/vec3.h"

namespace trocar::assets {

/// Largest volume the tools accept, checked before anything is allocated: 2048 voxels per axis
/// and 256 Mi voxels in all (256 MiB of labels).
inline constexpr std::int64_t kMaxVoxelsPerAxis = 2048;
inline constexpr std::int64_t kMaxVoxels = std::int64_t{256} * 1024 * 1024;
/// Largest spacing read as metres (1 cm); a larger one is almost certainly millimetres.
inline constexpr double kMaxSpacingMetres = 0.01;

struct LabelVolume {
  int nx = 0, ny = 0, nz = 0;
  Vec3 origin;                        // m, the centre of voxel (0, 0, 0)
  Vec3 spacing{0.001, 0.001, 0.001};  // m
  std::vector<std::uint8_t> labels;   // nx * ny * nz, x fastest

  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(nx) *
               (static_cast<std::size_t>(j) +
                static_cast<std::size_t>(ny) * static_cast<std::size_t>(k));
  }
  Vec3 point(int i, int j, int k) const {
    return {origin.x + i * spacing.x, origin.y + j * spacing.y, origin.z + k * spacing.z};
  }
  double voxel_volume() const { return spacing.x * spacing.y * spacing.z; }
};

/// Checks dimensions against the caps and that the spacing is metres; `where` names the source.
Result<void> check_volume_shape(const std::string& where, std::int64_t nx, std::int64_t ny,
                                std::int64_t nz, const Vec3& spacing);

/// Every label value in the volume is in the table; otherwise an error naming the file, the value,
/// how many voxels carry it and the first voxel's index.
Result<void> check_labels_known(const LabelVolume& volume, const LabelTable& table,
                                const std::string& where);

/// The same volume reflected across the plane x = 0 (the patient's midline): the left side from
/// the right one. Voxel i becomes voxel nx-1-i, and the origin moves so the point positions are
/// exactly negated in x.
LabelVolume mirror_x(const LabelVolume& volume);

/// Writes `path` (.vti, zlib-compressed appended data). Errors name the file.
Result<void> write_label_volume(const LabelVolume& volume, const std::string& path);

/// Reads a .vti written by write_label_volume or by any tool that stores one unsigned-char
/// point-data array (named "labels", or the only/active scalars). The header is read first and
/// the caps checked before the data is. Errors name the file: missing, not VTK XML image data,
/// no or wrong-typed label array, dimensions over the caps, spacing that is not metres.
Result<LabelVolume> read_label_volume(const std::string& path);

}  // namespace trocar::assets
