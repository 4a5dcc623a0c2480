// Textures of tissues as VTK objects: the author's PNG (TissueAppearance::texture) or the shared
// procedural serosa texture (trocar/viewer/texture.h). Both repeat and are mipmapped, so a tissue
// seen at a grazing angle does not shimmer.
#pragma once

#include <vtkSmartPointer.h>
#include <vtkTexture.h>

#include <string>

#include "trocar/viewer/view_renderer.h"

namespace trocar::viewer::detail {

/// Size in pixels of the procedural default texture.
inline constexpr int kDefaultTextureSize = 256;

/// A repeating, mipmapped texture of `image`.
vtkSmartPointer<vtkTexture> make_texture(const Image& image);

/// The author's PNG (png_decode.h: the file is checked again, as it may have been replaced after
/// the scenario was loaded). On failure returns nullptr and sets `error` to a line naming the file.
vtkSmartPointer<vtkTexture> load_texture(const std::string& path, std::string* error);

}  // namespace trocar::viewer::detail
