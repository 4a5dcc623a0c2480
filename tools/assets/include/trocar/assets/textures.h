// Procedural tissue textures, written as PNG with VTK: tileable (they repeat along the texture
// coordinates the surfaces carry) and deterministic (a fixed-seed periodic value noise).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "trocar/result.h"

namespace trocar::assets {

/// An RGB image, row-major from the top, 3 bytes per pixel.
struct Rgb8Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;
};

/// The texture `name` (one of texture_names(): peritoneum sheen, muscle fibres, fascia, artery,
/// vein, bone, fat, cord) at size x size pixels (16..1024). Errors: unknown name or size.
Result<Rgb8Image> make_texture(const std::string& name, int size);

Result<void> write_png(const Rgb8Image& image, const std::string& path);

}  // namespace trocar::assets
