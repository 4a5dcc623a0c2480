// Quat: a unit quaternion (w, x, y, z) for instrument orientation, with the few operations the
// device layer needs (product, rotation, slerp, the angular velocity between two orientations).
#pragma once

#include <cmath>

#include "trocar/vec3.h"

namespace trocar::haptics {

struct Quat {
  double w = 1.0, x = 0.0, y = 0.0, z = 0.0;  // identity by default
};

constexpr Quat operator*(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
          a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
constexpr Quat conjugate(const Quat& q) { return {q.w, -q.x, -q.y, -q.z}; }
constexpr double dot(const Quat& a, const Quat& b) {
  return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}
inline double norm(const Quat& q) { return std::sqrt(dot(q, q)); }
inline bool is_finite(const Quat& q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}
/// q / |q|; the identity if |q| is zero or not finite.
inline Quat normalized(const Quat& q) {
  const double n = norm(q);
  if (!(n > 0.0) || !std::isfinite(n)) return {};
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

/// Rotation of `v` by the unit quaternion `q` (q v q*).
inline Vec3 rotate(const Quat& q, const Vec3& v) {
  const Vec3 u{q.x, q.y, q.z};
  const Vec3 t = 2.0 * cross(u, v);
  return v + q.w * t + cross(u, t);
}

/// Unit quaternion of a rotation by `angle` (rad) about the unit `axis`.
inline Quat from_axis_angle(const Vec3& axis, double angle) {
  const double s = std::sin(0.5 * angle);
  return {std::cos(0.5 * angle), axis.x * s, axis.y * s, axis.z * s};
}

/// Rotation vector (axis * angle, rad) of a unit quaternion, angle in [0, pi].
inline Vec3 log_map(const Quat& q_in) {
  Quat q = q_in.w < 0.0 ? Quat{-q_in.w, -q_in.x, -q_in.y, -q_in.z} : q_in;  // shortest arc
  const double s = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
  if (s < 1e-12) return {2.0 * q.x, 2.0 * q.y, 2.0 * q.z};  // small-angle limit
  const double angle = 2.0 * std::atan2(s, q.w);
  return Vec3{q.x, q.y, q.z} * (angle / s);
}

/// Spherical linear interpolation from a (u = 0) to b (u = 1) along the shortest arc.
inline Quat slerp(const Quat& a, Quat b, double u) {
  double c = dot(a, b);
  if (c < 0.0) {  // q and -q are the same rotation: take the short way
    b = {-b.w, -b.x, -b.y, -b.z};
    c = -c;
  }
  if (c > 0.9995) {  // nearly parallel: normalised lerp avoids dividing by sin(~0)
    return normalized({a.w + u * (b.w - a.w), a.x + u * (b.x - a.x), a.y + u * (b.y - a.y),
                       a.z + u * (b.z - a.z)});
  }
  const double theta = std::acos(c);
  const double s = std::sin(theta);
  const double wa = std::sin((1.0 - u) * theta) / s;
  const double wb = std::sin(u * theta) / s;
  return {wa * a.w + wb * b.w, wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z};
}

/// World-frame angular velocity (rad/s) of the constant-rate rotation that takes a to b in dt s.
inline Vec3 angular_velocity(const Quat& a, const Quat& b, double dt) {
  if (!(dt > 0.0)) return {};
  return log_map(b * conjugate(a)) / dt;
}

}  // namespace trocar::haptics
