// drape_peritoneum(): see peritoneum_drape.h.
#include "trocar/assets/peritoneum_drape.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace trocar::assets {

Result<LabelSurface> drape_peritoneum(const LabelVolume& v, const DrapeOptions& o,
                                      const std::string& where) {
  if (!(o.spacing >= 0.0005 && o.spacing <= 0.02))
    return make_error(where, "drape spacing must be in [0.0005, 0.02] m");
  if (!(o.reach >= 0.0 && o.reach <= 0.02) || !(o.lift >= 0.0 && o.lift <= 0.01))
    return make_error(where, "drape reach must be in [0, 0.02] m and lift in [0, 0.01] m");
  if (v.nx < 2 || v.ny < 2 || v.nz < 1) return make_error(where, "the volume is empty");
  // the footprint of the volume in x-y, m
  const double x0 = v.origin.x, y0 = v.origin.y;
  const double wx = (v.nx - 1) * v.spacing.x, wy = (v.ny - 1) * v.spacing.y;
  const std::int64_t gx = static_cast<std::int64_t>(std::floor(wx / o.spacing)) + 1;
  const std::int64_t gy = static_cast<std::int64_t>(std::floor(wy / o.spacing)) + 1;
  // the tent envelope is all-pairs (n^2): 20k nodes is 4e8 distance evaluations, a few seconds
  if (gx < 2 || gy < 2 || gx * gy > 20000)
    return make_error(where, "the drape would have " + std::to_string(gx * gy) + " nodes (2x2 to 20000)");
  if (!(o.max_slope > 0.0 && o.max_slope <= 1.0)) return make_error(where, "drape max_slope must be in (0, 1]");

  // column tops: the highest labelled voxel per (i, j), or -inf where the column is empty
  std::vector<double> top(static_cast<std::size_t>(v.nx) * static_cast<std::size_t>(v.ny), -HUGE_VAL);
  for (int j = 0; j < v.ny; ++j)
    for (int i = 0; i < v.nx; ++i)
      for (int k = v.nz - 1; k >= 0; --k)
        if (v.labels[v.index(i, j, k)] != 0) {
          top[static_cast<std::size_t>(i) + static_cast<std::size_t>(v.nx) * static_cast<std::size_t>(j)] =
              v.point(i, j, k).z + 0.5 * v.spacing.z;  // the voxel's upper face
          break;
        }

  // raw heights: the highest column top within `reach`; the wall plane (z = 0) where nothing is
  const int ri = static_cast<int>(std::ceil(o.reach / v.spacing.x));
  const int rj = static_cast<int>(std::ceil(o.reach / v.spacing.y));
  std::vector<double> floor_z(static_cast<std::size_t>(gx * gy));
  for (std::int64_t b = 0; b < gy; ++b)
    for (std::int64_t a = 0; a < gx; ++a) {
      const double x = x0 + a * o.spacing, y = y0 + b * o.spacing;
      const int ci = static_cast<int>(std::lround((x - x0) / v.spacing.x));
      const int cj = static_cast<int>(std::lround((y - y0) / v.spacing.y));
      double h = 0.0;
      for (int j = std::max(0, cj - rj); j <= std::min(v.ny - 1, cj + rj); ++j)
        for (int i = std::max(0, ci - ri); i <= std::min(v.nx - 1, ci + ri); ++i) {
          const double dx = (i - ci) * v.spacing.x, dy = (j - cj) * v.spacing.y;
          if (dx * dx + dy * dy > o.reach * o.reach) continue;
          h = std::max(h, top[static_cast<std::size_t>(i) + static_cast<std::size_t>(v.nx) * static_cast<std::size_t>(j)]);
        }
      floor_z[static_cast<std::size_t>(a + gx * b)] = h + o.lift;
    }
  // a sheet under tension tents over a high structure instead of hugging it: the heights are the
  // upper envelope of cones of slope o.max_slope standing on the floor heights, so no slope exceeds
  // it (structures rise up to 6 cm over a few mm; the sheet spans them like a tent)
  auto tent = [&](const std::vector<double>& h) {
    std::vector<double> out(h.size());
    for (std::int64_t b = 0; b < gy; ++b)
      for (std::int64_t a = 0; a < gx; ++a) {
        double best = -HUGE_VAL;
        for (std::int64_t bb = 0; bb < gy; ++bb)
          for (std::int64_t aa = 0; aa < gx; ++aa) {
            const double d = o.spacing * std::hypot(static_cast<double>(a - aa), static_cast<double>(b - bb));
            best = std::max(best, h[static_cast<std::size_t>(aa + gx * bb)] - o.max_slope * d);
          }
        out[static_cast<std::size_t>(a + gx * b)] = best;
      }
    return out;
  };
  std::vector<double> z = tent(floor_z);
  // then smooth a little, never into the tissue it covers
  std::vector<double> next(z.size());
  for (int pass = 0; pass < o.smoothing_passes; ++pass) {
    for (std::int64_t b = 0; b < gy; ++b)
      for (std::int64_t a = 0; a < gx; ++a) {
        double sum = 0.0;
        int n = 0;
        for (const auto& [da, db] : {std::pair{-1, 0}, std::pair{1, 0}, std::pair{0, -1}, std::pair{0, 1}}) {
          const std::int64_t aa = a + da, bb = b + db;
          if (aa < 0 || bb < 0 || aa >= gx || bb >= gy) continue;
          sum += z[static_cast<std::size_t>(aa + gx * bb)];
          ++n;
        }
        const std::size_t at = static_cast<std::size_t>(a + gx * b);
        next[at] = std::max(floor_z[at], 0.5 * z[at] + 0.5 * sum / n);
      }
    z.swap(next);
  }
  // the smoothing keeps the floor where it peaks and may steepen the slope next to it: tent again
  // (the envelope of heights at or above the floor stays at or above it)
  z = tent(z);

  LabelSurface s;
  s.mesh.nodes.reserve(z.size());
  s.uv.reserve(z.size());
  for (std::int64_t b = 0; b < gy; ++b)
    for (std::int64_t a = 0; a < gx; ++a) {
      const double x = x0 + a * o.spacing, y = y0 + b * o.spacing;
      s.mesh.nodes.push_back({x, y, z[static_cast<std::size_t>(a + gx * b)]});
      s.uv.push_back({(x - x0) / o.texture_tile, (y - y0) / o.texture_tile});
    }
  // two triangles per cell, counter-clockwise seen from +z (from the scope)
  for (std::int64_t b = 0; b + 1 < gy; ++b)
    for (std::int64_t a = 0; a + 1 < gx; ++a) {
      const auto n00 = static_cast<std::int32_t>(a + gx * b), n10 = n00 + 1;
      const auto n01 = static_cast<std::int32_t>(a + gx * (b + 1)), n11 = n01 + 1;
      s.mesh.triangles.push_back({n00, n10, n11});
      s.mesh.triangles.push_back({n00, n11, n01});
    }
  s.decimator = "none";
  return s;
}

}  // namespace trocar::assets
