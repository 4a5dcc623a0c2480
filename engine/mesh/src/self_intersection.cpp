// Self-intersection of a triangle surface: a uniform grid over the triangles' bounding boxes finds
// candidate pairs, and two triangles cross when an edge of one passes through the interior of the
// other (exact sign tests in double precision; touching counts as not crossing).
#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "trocar/surface_check.h"

namespace trocar::mesh_detail {

namespace {

// six times the signed volume of (a, b, c, d): > 0 when d is on the side of abc's normal
double orient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return dot(cross(b - a, c - a), d - a);
}

// segment pq strictly crosses the interior of triangle abc
bool segment_crosses(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const double sp = orient(a, b, c, p), sq = orient(a, b, c, q);
  if (!((sp > 0.0 && sq < 0.0) || (sp < 0.0 && sq > 0.0))) return false;
  const double s1 = orient(p, q, a, b), s2 = orient(p, q, b, c), s3 = orient(p, q, c, a);
  return (s1 > 0.0 && s2 > 0.0 && s3 > 0.0) || (s1 < 0.0 && s2 < 0.0 && s3 < 0.0);
}

bool triangles_cross(const std::array<Vec3, 3>& s, const std::array<Vec3, 3>& t) {
  for (int k = 0; k < 3; ++k) {
    if (segment_crosses(s[k], s[(k + 1) % 3], t[0], t[1], t[2])) return true;
    if (segment_crosses(t[k], t[(k + 1) % 3], s[0], s[1], s[2])) return true;
  }
  return false;
}

}  // namespace

void find_self_intersections(const SurfaceMesh& mesh, std::int64_t max_pairs,
                             SurfaceReport& report) {
  const std::size_t n = mesh.triangles.size();
  if (n < 2) return;
  auto corner = [&mesh](std::size_t t, int k) -> const Vec3& {
    return mesh.nodes[static_cast<std::size_t>(mesh.triangles[t].v[k])];
  };
  // Cell size: twice the mean triangle box extent, so a triangle spans a few cells.
  std::vector<Vec3> lo(n), hi(n);
  double mean_extent = 0.0;
  Vec3 glo = corner(0, 0);
  for (std::size_t t = 0; t < n; ++t) {
    lo[t] = hi[t] = corner(t, 0);
    for (int k = 1; k < 3; ++k) {
      for (int d = 0; d < 3; ++d) {
        lo[t][d] = std::min(lo[t][d], corner(t, k)[d]);
        hi[t][d] = std::max(hi[t][d], corner(t, k)[d]);
      }
    }
    for (int d = 0; d < 3; ++d) glo[d] = std::min(glo[d], lo[t][d]);
    mean_extent += std::max({hi[t].x - lo[t].x, hi[t].y - lo[t].y, hi[t].z - lo[t].z});
  }
  mean_extent /= static_cast<double>(n);
  if (!(mean_extent > 0.0) || !std::isfinite(mean_extent)) return;
  const double cell = 2.0 * mean_extent;
  // Cell coordinates stay far below 2^21 per axis for any surface whose triangles are not
  // absurdly small relative to its size; clamp so the packed key cannot overflow.
  auto cell_of = [&](double v, int d) {
    const double c = std::floor((v - glo[d]) / cell);
    return static_cast<std::int64_t>(std::clamp(c, 0.0, 2097151.0));
  };
  auto key = [](std::int64_t i, std::int64_t j, std::int64_t k) {
    return static_cast<std::uint64_t>((i << 42) | (j << 21) | k);
  };
  std::unordered_map<std::uint64_t, std::vector<std::int32_t>> grid;
  grid.reserve(n * 2);
  for (std::size_t t = 0; t < n; ++t) {
    for (std::int64_t i = cell_of(lo[t].x, 0); i <= cell_of(hi[t].x, 0); ++i) {
      for (std::int64_t j = cell_of(lo[t].y, 1); j <= cell_of(hi[t].y, 1); ++j) {
        for (std::int64_t k = cell_of(lo[t].z, 2); k <= cell_of(hi[t].z, 2); ++k) {
          grid[key(i, j, k)].push_back(static_cast<std::int32_t>(t));
        }
      }
    }
  }
  std::int64_t tested = 0;
  // Iterate cells in a fixed order (sorted keys) so the first reported pair is deterministic.
  std::vector<std::uint64_t> keys;
  keys.reserve(grid.size());
  for (const auto& [k, list] : grid) keys.push_back(k);
  std::sort(keys.begin(), keys.end());
  for (std::uint64_t ck : keys) {
    const std::vector<std::int32_t>& list = grid[ck];
    for (std::size_t x = 0; x < list.size(); ++x) {
      for (std::size_t y = x + 1; y < list.size(); ++y) {
        const auto a = static_cast<std::size_t>(list[x]), b = static_cast<std::size_t>(list[y]);
        // test the pair once: in the cell holding the low corner of the boxes' overlap
        const Vec3 olo{std::max(lo[a].x, lo[b].x), std::max(lo[a].y, lo[b].y),
                       std::max(lo[a].z, lo[b].z)};
        if (olo.x > std::min(hi[a].x, hi[b].x) || olo.y > std::min(hi[a].y, hi[b].y) ||
            olo.z > std::min(hi[a].z, hi[b].z)) {
          continue;  // boxes apart
        }
        if (key(cell_of(olo.x, 0), cell_of(olo.y, 1), cell_of(olo.z, 2)) != ck) continue;
        const Triangle& ta = mesh.triangles[a];
        const Triangle& tb = mesh.triangles[b];
        bool shared = false;
        for (std::int32_t u : ta.v) {
          for (std::int32_t w : tb.v) shared = shared || u == w;
        }
        if (shared) continue;
        if (++tested > max_pairs) {
          report.intersection_complete = false;
          return;
        }
        if (triangles_cross({corner(a, 0), corner(a, 1), corner(a, 2)},
                            {corner(b, 0), corner(b, 1), corner(b, 2)})) {
          if (report.self_intersections == 0) {
            report.first_intersection = {static_cast<std::int32_t>(std::min(a, b)),
                                         static_cast<std::int32_t>(std::max(a, b))};
          }
          ++report.self_intersections;
        }
      }
    }
  }
}

}  // namespace trocar::mesh_detail
