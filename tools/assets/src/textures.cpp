// Procedural textures (textures.h). Every pattern is a base colour modulated by periodic value
// noise, so the image tiles seamlessly; the fibre directions run along u (image x).
#include "trocar/assets/textures.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "trocar/assets/label_table.h"
#include "vtk_errors.h"

namespace trocar::assets {

namespace {

constexpr double kPi = 3.14159265358979323846;

// integer hash -> [0, 1): deterministic across platforms
double hash01(std::uint32_t x, std::uint32_t y, std::uint32_t seed) {
  std::uint32_t h = x * 374761393u + y * 668265263u + seed * 2246822519u;
  h = (h ^ (h >> 13)) * 1274126177u;
  h ^= h >> 16;
  return static_cast<double>(h & 0xffffffu) / 16777216.0;
}

// value noise on a period x period lattice over the unit square (tileable), smooth-step blended
double noise(double u, double v, int period, std::uint32_t seed) {
  const double x = u * period, y = v * period;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  auto at = [&](int i, int j) {
    return hash01(static_cast<std::uint32_t>(((i % period) + period) % period),
                  static_cast<std::uint32_t>(((j % period) + period) % period), seed);
  };
  const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
  const double a = at(x0, y0) + sx * (at(x0 + 1, y0) - at(x0, y0));
  const double b = at(x0, y0 + 1) + sx * (at(x0 + 1, y0 + 1) - at(x0, y0 + 1));
  return a + sy * (b - a);
}

// fractal sum of octaves 4, 8, 16, 32: 0..1
double fbm(double u, double v, std::uint32_t seed) {
  double s = 0.0, w = 0.5, total = 0.0;
  for (int period = 4; period <= 32; period *= 2) {
    s += w * noise(u, v, period, seed++);
    total += w;
    w *= 0.5;
  }
  return s / total;
}

struct Colour {
  double r, g, b;
};

Colour shade(const std::string& name, double u, double v) {
  const double n = fbm(u, v, 7);
  if (name == "muscle") {  // red with fibres along u, slightly wavy
    const double fibre = 0.5 + 0.5 * std::sin(2 * kPi * (24 * v + 0.6 * fbm(u, v, 11)));
    const double k = 0.72 + 0.18 * fibre + 0.10 * n;
    return {0.66 * k, 0.20 * k, 0.17 * k};
  }
  if (name == "fascia") {  // white-grey fibrous sheet, streaks along u
    const double streak = noise(u * 0.25, v, 64, 3);
    const double k = 0.80 + 0.12 * streak + 0.08 * n;
    return {0.86 * k, 0.83 * k, 0.77 * k};
  }
  if (name == "artery") {  // red wall, faint longitudinal vasa vasorum
    const double line = std::pow(0.5 + 0.5 * std::sin(2 * kPi * (6 * v + 0.8 * fbm(u, v, 5))), 8.0);
    const double k = 0.82 + 0.10 * n;
    return {0.78 * k, (0.18 + 0.10 * line) * k, (0.17 + 0.05 * line) * k};
  }
  if (name == "vein") {  // blue-violet, darker, mottled
    const double k = 0.70 + 0.22 * n;
    return {0.30 * k, 0.30 * k, 0.58 * k};
  }
  if (name == "bone") {  // ivory with pores
    const double pores = noise(u, v, 32, 13) > 0.82 ? 0.85 : 1.0;
    const double k = (0.86 + 0.10 * n) * pores;
    return {0.91 * k, 0.86 * k, 0.72 * k};
  }
  if (name == "fat") {  // yellow lobules: bright cells with darker septa
    const double cell = noise(u, v, 16, 17);
    const double septa = std::abs(cell - 0.5) < 0.04 ? 0.8 : 1.0;
    const double k = (0.84 + 0.14 * n) * septa;
    return {0.93 * k, 0.80 * k, 0.45 * k};
  }
  if (name == "cord") {  // the vas: smooth, white, a faint sheen along it
    const double k = 0.88 + 0.08 * n + 0.04 * std::sin(2 * kPi * 4 * v);
    return {0.95 * k, 0.93 * k, 0.88 * k};
  }
  // peritoneum: thin pink-grey membrane with a wet sheen (bright blotches) and fine capillaries
  const double sheen = std::pow(noise(u, v, 8, 23), 6.0);
  const double capillary = std::pow(1.0 - std::abs(2 * noise(u, v, 16, 29) - 1), 24.0);
  const double k = 0.86 + 0.08 * n;
  return {std::min(1.0, (0.90 + 0.05 * capillary) * k + 0.25 * sheen),
          std::min(1.0, (0.76 - 0.20 * capillary) * k + 0.25 * sheen),
          std::min(1.0, (0.72 - 0.20 * capillary) * k + 0.25 * sheen)};
}

std::uint8_t byte(double c) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
}

}  // namespace

Result<Rgb8Image> make_texture(const std::string& name, int size) {
  const auto& names = texture_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    return make_error("texture", "unknown texture '" + name.substr(0, 32) + "'");
  }
  if (size < 16 || size > 1024) {
    return make_error("texture",
                      "texture size must be 16..1024 pixels, got " + std::to_string(size));
  }
  Rgb8Image img;
  img.width = img.height = size;
  img.pixels.resize(static_cast<std::size_t>(size) * static_cast<std::size_t>(size) * 3);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const Colour c = shade(name, (x + 0.5) / size, (y + 0.5) / size);
      std::uint8_t* p = &img.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(size) +
                                     static_cast<std::size_t>(x)) *
                                    3];
      p[0] = byte(c.r);
      p[1] = byte(c.g);
      p[2] = byte(c.b);
    }
  }
  return img;
}

Result<void> write_png(const Rgb8Image& img, const std::string& path) {
  vtkNew<vtkImageData> image;
  image->SetDimensions(img.width, img.height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  // VTK images start at the bottom row; ours at the top
  auto* dst = static_cast<std::uint8_t*>(image->GetScalarPointer());
  const std::size_t row = static_cast<std::size_t>(img.width) * 3;
  for (int y = 0; y < img.height; ++y) {
    std::memcpy(dst + static_cast<std::size_t>(img.height - 1 - y) * row,
                img.pixels.data() + static_cast<std::size_t>(y) * row, row);
  }
  vtkNew<vtkPNGWriter> writer;
  VtkErrors errors(writer);
  writer->SetFileName(path.c_str());
  writer->SetInputData(image);
  writer->Write();
  if (errors.any()) return make_error(path, "cannot write the PNG: " + errors.text());
  return {};
}

}  // namespace trocar::assets
