// Helpers for the asset tests: a scratch folder and a small synthetic label volume.
#pragma once

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "trocar/assets/label_volume.h"

namespace trocar::test {

class ScratchDir {
 public:
  ScratchDir() {
    std::string t = (std::filesystem::temp_directory_path() / "trocar-assets-test-XXXXXX").string();
    path_ = mkdtemp(t.data()) ? t : std::string();
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// 48 x 40 x 36 voxels of 1 mm: label 1 a sphere of radius 10 mm, label 2 a 16 x 12 x 8 mm box,
/// label 3 a bent tube of radius 6 mm (two straight legs), label 4 a 6 mm thick slab (a sheet).
inline assets::LabelVolume small_volume() {
  assets::LabelVolume v;
  v.nx = 48;
  v.ny = 40;
  v.nz = 36;
  v.spacing = {0.001, 0.001, 0.001};
  v.origin = {0.0, 0.0, 0.0};
  v.labels.assign(static_cast<std::size_t>(v.nx * v.ny * v.nz), 0);
  auto seg = [](double px, double py, double ax, double ay, double bx, double by) {
    const double dx = bx - ax, dy = by - ay;
    double t = ((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy);
    t = std::fmax(0.0, std::fmin(1.0, t));
    return std::hypot(px - ax - t * dx, py - ay - t * dy);
  };
  for (int k = 0; k < v.nz; ++k) {
    for (int j = 0; j < v.ny; ++j) {
      for (int i = 0; i < v.nx; ++i) {
        std::uint8_t& l = v.labels[v.index(i, j, k)];
        if (std::hypot(i - 13.0, j - 13.0, k - 13.0) <= 10.0) l = 1;
        if (i >= 28 && i < 44 && j >= 4 && j < 16 && k >= 4 && k < 12) l = 2;
        const double d = std::fmin(seg(i, j, 30, 22, 40, 34), seg(i, j, 40, 34, 31, 35));
        if (std::hypot(d, k - 24.0) <= 6.0) l = 3;
        if (i >= 4 && i < 24 && j >= 26 && j < 38 && k >= 26 && k < 32) l = 4;
      }
    }
  }
  return v;
}

inline const char* small_labels_csv() {
  return "id,name,kind,color,texture,variant\n"
         "1,ball,deformable,#c04040,muscle,\n"
         "2,block,rigid,#e0e0c0,bone,\n"
         "3,vessel,deformable,#c02020,artery,\n"
         "4,sheet,deformable,#d0d0c0,fascia,\n";
}

}  // namespace trocar::test
