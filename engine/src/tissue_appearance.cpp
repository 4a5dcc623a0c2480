// planar_texture_coords(): see trocar/tissue_appearance.h.
#include "trocar/tissue_appearance.h"

#include <algorithm>
#include <array>

namespace trocar {

std::vector<float> planar_texture_coords(const std::vector<Vec3>& nodes, double metres_per_repeat) {
  std::vector<float> uv(2 * nodes.size(), 0.0f);
  if (nodes.empty() || !(metres_per_repeat > 0.0)) return uv;
  Vec3 lo = nodes[0], hi = nodes[0];
  for (const Vec3& p : nodes)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  // axes by extent, longest first; stable_sort keeps x before y before z on ties
  std::array<int, 3> axes = {0, 1, 2};
  std::stable_sort(axes.begin(), axes.end(),
                   [&](int a, int b) { return hi[a] - lo[a] > hi[b] - lo[b]; });
  const int u = axes[0], v = axes[1];
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    uv[2 * i] = static_cast<float>((nodes[i][u] - lo[u]) / metres_per_repeat);
    uv[2 * i + 1] = static_cast<float>((nodes[i][v] - lo[v]) / metres_per_repeat);
  }
  return uv;
}

}  // namespace trocar
