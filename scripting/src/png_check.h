// Checks a texture PNG before a scenario is accepted (docs/security.md): the loader has no image
// decoder (the viewer decodes with VTK), so it checks the file's structure, which is what a
// truncated, corrupted or mislabelled file breaks.
#pragma once

#include <string>

#include "trocar/result.h"

namespace trocar::lua::detail {

/// Largest texture side in pixels: 4096 x 4096 RGBA is 64 MiB decoded, and no scope resolves more.
inline constexpr int kMaxTextureSide = 4096;

struct PngInfo {
  int width = 0, height = 0;  // pixels
  int bit_depth = 0;          // 8
  int colour_type = 0;        // 0 grey, 2 RGB, 3 palette, 4 grey + alpha, 6 RGBA
};

/// Reads `path` (a regular file of at most kMaxTextureBytes) and checks: the PNG signature; a
/// first IHDR chunk with a size of 1..kMaxTextureSide on both sides, 8 bits per sample, a known
/// colour type and the standard compression and filter methods; every chunk's length within the
/// file and its CRC; at least one IDAT; an IEND. Errors name the file and say what is wrong, never
/// quoting its contents.
Result<PngInfo> check_texture_png(const std::string& path);

}  // namespace trocar::lua::detail
