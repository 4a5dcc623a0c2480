// Geometry helpers for the mesh tests: counts by role, areas, enclosed volumes, bounding boxes.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "trocar/mesh_builders.h"
#include "trocar/tissue_model.h"

namespace trocar::test {

inline std::string mesh_path(const std::string& name) {
  return std::string(TROCAR_SOURCE_DIR) + "/assets/meshes/" + name;
}
inline std::string bad_path(const std::string& name) {
  return std::string(TROCAR_SOURCE_DIR) + "/tests/data/meshes/" + name;
}

inline std::int32_t count_role(const TissueModel& m, SpringRole role) {
  return static_cast<std::int32_t>(std::count(m.spring_role.begin(), m.spring_role.end(), role));
}

/// True if every spring of `role` has rest length within rel_tol of `length`.
inline bool role_lengths_are(const TissueModel& m, SpringRole role, double length, double rel_tol = 1e-12) {
  for (std::size_t s = 0; s < m.spring_nodes.size(); ++s) {
    if (m.spring_role[s] != role) continue;
    if (std::abs(m.spring_rest_length[s] - length) > rel_tol * length) return false;
  }
  return true;
}

/// Rest lengths equal the rest distance of the ends.
inline bool rest_lengths_match_geometry(const TissueModel& m) {
  for (std::size_t s = 0; s < m.spring_nodes.size(); ++s) {
    const auto [a, b] = m.spring_nodes[s];
    const double d = norm(m.node_rest_pos[static_cast<std::size_t>(a)] - m.node_rest_pos[static_cast<std::size_t>(b)]);
    if (std::abs(d - m.spring_rest_length[s]) > 1e-14 * (1.0 + d)) return false;
  }
  return true;
}

inline Vec3 tri_normal(const std::vector<Vec3>& p, const Triangle& t) {
  const Vec3& a = p[static_cast<std::size_t>(t.v[0])];
  return cross(p[static_cast<std::size_t>(t.v[1])] - a, p[static_cast<std::size_t>(t.v[2])] - a);
}

/// Sum of triangle areas; `min_nz` receives the smallest z-component of the unit normals.
inline double total_area(const std::vector<Vec3>& p, const std::vector<Triangle>& tris, double* min_nz = nullptr) {
  double area = 0.0, mn = 1.0;
  for (const Triangle& t : tris) {
    const Vec3 n = tri_normal(p, t);
    area += 0.5 * norm(n);
    mn = std::min(mn, n.z / norm(n));
  }
  if (min_nz) *min_nz = mn;
  return area;
}

/// Volume enclosed by a closed triangle surface (divergence theorem); positive for outward CCW.
inline double enclosed_volume(const std::vector<Vec3>& p, const std::vector<Triangle>& tris) {
  double v = 0.0;
  for (const Triangle& t : tris) {
    v += dot(p[static_cast<std::size_t>(t.v[0])],
             cross(p[static_cast<std::size_t>(t.v[1])], p[static_cast<std::size_t>(t.v[2])])) / 6.0;
  }
  return v;
}

inline double tet_volume_sum(const std::vector<Vec3>& p, const std::vector<Tetrahedron>& tets, double* min_vol = nullptr) {
  double v = 0.0, mn = 1e300;
  for (const Tetrahedron& t : tets) {
    const double tv = tet_signed_volume(p[static_cast<std::size_t>(t.v[0])], p[static_cast<std::size_t>(t.v[1])],
                                        p[static_cast<std::size_t>(t.v[2])], p[static_cast<std::size_t>(t.v[3])]);
    v += tv;
    mn = std::min(mn, tv);
  }
  if (min_vol) *min_vol = mn;
  return v;
}

/// Edge use counts of a triangle surface: closed 2-manifold iff every count is 2.
inline std::map<std::pair<std::int32_t, std::int32_t>, int> edge_uses(const std::vector<Triangle>& tris) {
  std::map<std::pair<std::int32_t, std::int32_t>, int> uses;
  for (const Triangle& t : tris) {
    for (int e = 0; e < 3; ++e) {
      const std::int32_t a = t.v[e], b = t.v[(e + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  return uses;
}
inline bool is_closed_manifold(const std::vector<Triangle>& tris) {
  for (const auto& [edge, n] : edge_uses(tris)) {
    if (n != 2) return false;
  }
  return !tris.empty();
}

struct Box {
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
};
inline Box bounds(const std::vector<Vec3>& p) {
  Box b;
  for (const Vec3& q : p) {
    for (int c = 0; c < 3; ++c) {
      b.lo[c] = std::min(b.lo[c], q[c]);
      b.hi[c] = std::max(b.hi[c], q[c]);
    }
  }
  return b;
}

/// Springs at node `n`.
inline int springs_at(const TissueModel& m, std::int32_t n) {
  int c = 0;
  for (const SpringEnds& s : m.spring_nodes) c += (s.a == n || s.b == n) ? 1 : 0;
  return c;
}

/// Builders leave masses, constants and preloads at zero and every node free.
inline bool neutral_parameters(const TissueModel& m) {
  const auto n = static_cast<std::size_t>(m.node_count());
  const auto s = static_cast<std::size_t>(m.spring_count());
  if (m.node_mass.size() != n || m.node_kind.size() != n || m.node_damping.size() != n) return false;
  if (m.spring_rest_length.size() != s || m.spring_stiffness.size() != s ||
      m.spring_preload.size() != s || m.spring_damping.size() != s || m.spring_role.size() != s) {
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (m.node_mass[i] != 0.0 || m.node_kind[i] != NodeKind::kFree || m.node_damping[i] != 0.0) return false;
  }
  for (std::size_t i = 0; i < s; ++i) {
    if (m.spring_stiffness[i] != 0.0 || m.spring_preload[i] != 0.0 || m.spring_damping[i] != 0.0) return false;
  }
  return true;
}

}  // namespace trocar::test
