// PNG decoding for textures and golden images with libpng's simplified API (the system libpng VTK
// itself uses), which reports every decoding error as a return value. vtkPNGReader is not used for
// files a user supplies: VTK 9.1 crashes in libpng's clean-up after a read error (a truncated
// file).
#pragma once

#include <string>

#include "trocar/result.h"
#include "trocar/viewer/view_renderer.h"

namespace trocar::viewer::detail {

/// Largest side in pixels (the scenario loader's limit, scripting/src/png_check.h).
inline constexpr int kMaxPngSide = 4096;

/// Decodes `path` (a regular file of at most kMaxTextureBytes) to 8-bit RGB; any bit depth and
/// colour type libpng reads, alpha dropped. Errors name the file: missing, too large, more than
/// kMaxPngSide pixels a side (checked before the pixels are allocated), or libpng's message.
Result<Image> decode_png(const std::string& path);

}  // namespace trocar::viewer::detail
