// Tool paths drawn over a rendered still of the scene (report.h SceneStill): the PNG embedded as a
// base64 data URI (the page stays one file), the paths projected with the still's own
// world-to-pixel matrix, and a scale bar when the projection is orthographic.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "trocar/metrics/report.h"

namespace trocar::metrics::detail {

struct OverlayPath {
  std::string name, color;
  std::vector<std::array<double, 3>> points;  // world, m
};

/// Base64 (RFC 4648, with padding) of bytes.
std::string base64(const std::string& bytes);

/// Projects a world point (m) with a still's matrix; false if it is behind the camera (w <= 0).
bool project(const std::array<double, 12>& m, const std::array<double, 3>& p, double* px, double* py);

/// Metres per pixel of an orthographic still (last row 0 0 0 w), 0 for a perspective one.
double metres_per_pixel(const std::array<double, 12>& m);

/// An <svg> with the still, the projected paths (class "series"), a legend, the caption and, for
/// an orthographic still, a scale bar. `id` is unique on the page (it names the clip path).
std::string render_overlay_svg(const std::string& id, const std::string& title, const SceneStill& still,
                               const std::vector<OverlayPath>& paths);

}  // namespace trocar::metrics::detail
