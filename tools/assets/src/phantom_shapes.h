// Solid primitives the phantom is painted from: each answers "is this point inside" and gives a
// bounding box so painting visits only the voxels near it. Units: metres.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <vector>

#include "trocar/vec3.h"

namespace trocar::assets::phantom {

struct Box3 {
  Vec3 lo, hi;
};

struct Shape {
  Box3 box;
  std::function<bool(const Vec3&)> inside;
};

inline double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b, double* t_out) {
  const Vec3 ab = b - a;
  const double len2 = norm2(ab);
  const double t = len2 > 0.0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  if (t_out != nullptr) *t_out = t;
  return norm(p - (a + t * ab));
}

/// A tube of radius r along a polyline (a vessel, the vas, a ligament band).
inline Shape tube(std::vector<Vec3> points, double r) {
  Box3 b{points[0], points[0]};
  for (const Vec3& p : points) {
    for (int d = 0; d < 3; ++d) {
      b.lo[d] = std::min(b.lo[d], p[d] - r);
      b.hi[d] = std::max(b.hi[d], p[d] + r);
    }
  }
  return {b, [points = std::move(points), r](const Vec3& p) {
            for (std::size_t s = 0; s + 1 < points.size(); ++s) {
              if (segment_distance(p, points[s], points[s + 1], nullptr) <= r) return true;
            }
            return false;
          }};
}

/// A cone-capped capsule whose radius goes from r0 at a to r1 at b (a hernia sac, a canal).
inline Shape tapered(const Vec3& a, const Vec3& b, double r0, double r1) {
  const double r = std::max(r0, r1);
  Box3 box{a, a};
  for (const Vec3& p : {a, b}) {
    for (int d = 0; d < 3; ++d) {
      box.lo[d] = std::min(box.lo[d], p[d] - r);
      box.hi[d] = std::max(box.hi[d], p[d] + r);
    }
  }
  return {box, [a, b, r0, r1](const Vec3& p) {
            double t = 0.0;
            const double d = segment_distance(p, a, b, &t);
            return d <= r0 + t * (r1 - r0);
          }};
}

/// An axis-aligned box cut by a predicate (the wall layers: a slab above a sloping edge).
inline Shape slab(const Box3& box, std::function<bool(const Vec3&)> keep) {
  return {box, [box, keep = std::move(keep)](const Vec3& p) {
            return p.x >= box.lo.x && p.x <= box.hi.x && p.y >= box.lo.y && p.y <= box.hi.y &&
                   p.z >= box.lo.z && p.z <= box.hi.z && keep(p);
          }};
}

/// A ring of tube radius r around an ellipse (semi-axes a along x, b along y) in the plane
/// z = c.z: the fascial margin of the deep inguinal ring.
inline Shape elliptic_ring(const Vec3& c, double a, double b, double r) {
  Box3 box{{c.x - a - r, c.y - b - r, c.z - r}, {c.x + a + r, c.y + b + r, c.z + r}};
  return {box, [c, a, b, r](const Vec3& p) {
            const double dx = p.x - c.x, dy = p.y - c.y, dz = p.z - c.z;
            const double q = std::hypot(dx / a, dy / b);
            if (q == 0.0) return false;
            // the ellipse point in the direction of p (close to the nearest for a mild ellipse)
            const double ex = dx / q, ey = dy / q;
            return std::hypot(std::hypot(dx - ex, dy - ey), dz) <= r;
          }};
}

inline bool in_ellipse(const Vec3& p, const Vec3& c, double a, double b) {
  const double dx = (p.x - c.x) / a, dy = (p.y - c.y) / b;
  return dx * dx + dy * dy <= 1.0;
}

}  // namespace trocar::assets::phantom
