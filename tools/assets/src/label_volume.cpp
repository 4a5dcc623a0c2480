// Label volume checks and the mirror (label_volume.h); the .vti reading and writing is in
// label_volume_vti.cpp.
#include <array>
#include <cmath>

#include "trocar/assets/label_volume.h"

namespace trocar::assets {

Result<void> check_volume_shape(const std::string& where, std::int64_t nx, std::int64_t ny,
                                std::int64_t nz, const Vec3& spacing) {
  for (std::int64_t n : {nx, ny, nz}) {
    if (n < 1 || n > kMaxVoxelsPerAxis) {
      return make_error(where, "volume dimensions " + std::to_string(nx) + " x " +
                                   std::to_string(ny) + " x " + std::to_string(nz) +
                                   " outside 1.." + std::to_string(kMaxVoxelsPerAxis) +
                                   " per axis");
    }
  }
  if (nx * ny * nz > kMaxVoxels) {
    return make_error(where, "volume of " + std::to_string(nx * ny * nz) +
                                 " voxels is over the cap of " + std::to_string(kMaxVoxels));
  }
  for (int d = 0; d < 3; ++d) {
    const double s = spacing[d];
    if (!(s > 0.0) || !std::isfinite(s)) {
      return make_error(where,
                        "voxel spacing must be finite and positive, got " + std::to_string(s));
    }
    if (s > kMaxSpacingMetres) {
      return make_error(where,
                        "voxel spacing " + std::to_string(s) +
                            " is over 0.01 m: the volume looks like millimetres (guessed unit: "
                            "mm); Trocar expects metres, rescale the file's origin and spacing "
                            "by 0.001");
    }
  }
  return {};
}

Result<void> check_labels_known(const LabelVolume& volume, const LabelTable& table,
                                const std::string& where) {
  std::array<std::int64_t, 256> count{};
  std::array<std::size_t, 256> first{};
  for (std::size_t n = volume.labels.size(); n-- > 0;) {
    const std::uint8_t v = volume.labels[n];
    ++count[v];
    first[v] = n;
  }
  for (int v = 1; v < 256; ++v) {
    if (count[static_cast<std::size_t>(v)] == 0 ||
        table.find(static_cast<std::uint8_t>(v)) != nullptr) {
      continue;
    }
    const std::size_t n = first[static_cast<std::size_t>(v)];
    const std::size_t nx = static_cast<std::size_t>(volume.nx),
                      ny = static_cast<std::size_t>(volume.ny);
    return make_error(where, "label value " + std::to_string(v) + " is not in the label table (" +
                                 std::to_string(count[static_cast<std::size_t>(v)]) +
                                 " voxels, first at voxel (" + std::to_string(n % nx) + ", " +
                                 std::to_string((n / nx) % ny) + ", " +
                                 std::to_string(n / (nx * ny)) + "))");
  }
  return {};
}

LabelVolume mirror_x(const LabelVolume& v) {
  LabelVolume m = v;
  m.origin.x = -(v.origin.x + (v.nx - 1) * v.spacing.x);
  for (int k = 0; k < v.nz; ++k) {
    for (int j = 0; j < v.ny; ++j) {
      for (int i = 0; i < v.nx; ++i)
        m.labels[m.index(v.nx - 1 - i, j, k)] = v.labels[v.index(i, j, k)];
    }
  }
  return m;
}

}  // namespace trocar::assets
