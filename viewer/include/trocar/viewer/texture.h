// Procedural tissue textures: deterministic (an integer hash, no random state) and tileable (the
// noise is periodic over the image), so they repeat seamlessly along a tissue's texture
// coordinates and give the same pixels on every run.
#pragma once

#include <cstdint>

#include "trocar/viewer/view_renderer.h"

namespace trocar::viewer {

/// The default surface detail: a nearly white map (0.80..1.0) of soft mottling with a fine network
/// of faint red capillaries, which multiplies a tissue's colour. `size` in pixels (16..4096).
Image serosa_texture(int size, std::uint32_t seed);

/// Muscle-like fibres: streaks along u (the image's x axis) in `rgb` (0..1), darker between the
/// fibres. For tests and examples of an author's texture file.
Image fibre_texture(int size, std::uint32_t seed, const double rgb[3]);

}  // namespace trocar::viewer
