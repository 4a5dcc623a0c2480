// Time out of the camera view: the tip outside the camera's view volume (a symmetric frustum).
#include <cmath>

#include "trocar/metrics/metrics.h"

namespace trocar::metrics {

bool in_view(const CameraFrustum& c, const Vec3& p) {
  const double fn = norm(c.forward);
  if (fn <= 0) return false;
  const Vec3 f = c.forward / fn;
  Vec3 r = cross(f, c.up);
  const double rn = norm(r);
  if (rn <= 0) return false;
  r /= rn;
  const Vec3 u = cross(r, f);
  const Vec3 d = p - c.eye;
  const double z = dot(d, f);  // m along the view axis
  if (z < c.near_m || z > c.far_m) return false;
  const double half_h = z * std::tan(0.5 * c.vertical_fov);
  return std::fabs(dot(d, u)) <= half_h && std::fabs(dot(d, r)) <= half_h * c.aspect;
}

double time_out_of_view(std::span<const ToolSample> s, const CameraFrustum& c) {
  double out = 0.0;
  for (std::size_t i = 0; i + 1 < s.size(); ++i)
    if (!in_view(c, to_vec3(s[i].pos))) out += s[i + 1].t - s[i].t;
  return out;
}

}  // namespace trocar::metrics
