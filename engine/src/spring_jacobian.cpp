#include "trocar/spring_jacobian.h"

#include <algorithm>

namespace trocar {

Vec3 spring_force_on_a(const Vec3& xa, const Vec3& xb, double rest_length, double stiffness,
                       double preload) {
  const Vec3 d = xb - xa;
  const double l = norm(d);
  if (l <= 0.0) return {};
  const double tension = preload + stiffness * (l - rest_length);
  return d * (tension / l);
}

Mat3 spring_stiffness_block(const Vec3& xa, const Vec3& xb, double rest_length, double stiffness,
                            double preload, bool clamp_compression) {
  Mat3 j;
  const Vec3 d = xb - xa;
  const double l = norm(d);
  if (l <= 0.0) {
    // coincident ends: direction undefined; keep the isotropic part so the system stays regular
    for (int i = 0; i < 3; ++i) j(i, i) = stiffness;
    return j;
  }
  const Vec3 n = d / l;
  double geometric = (preload + stiffness * (l - rest_length)) / l;  // T / l, N/m
  if (clamp_compression) geometric = std::max(0.0, geometric);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      j(r, c) = (stiffness - geometric) * n[r] * n[c] + (r == c ? geometric : 0.0);
  return j;
}

}  // namespace trocar
