// Closedness, orientation, volume and unit guess of a triangle surface (surface_check.h). The
// self-intersection search is in self_intersection.cpp.
#include "trocar/surface_check.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "mesh_common.h"

namespace trocar {

namespace mesh_detail {
// self_intersection.cpp
void find_self_intersections(const SurfaceMesh& mesh, std::int64_t max_pairs,
                             SurfaceReport& report);
}  // namespace mesh_detail

const char* unit_name(UnitGuess unit) {
  switch (unit) {
    case UnitGuess::kMetres:
      return "m";
    case UnitGuess::kMillimetres:
      return "mm";
    case UnitGuess::kUnknown:
      break;
  }
  return "unknown";
}

UnitGuess guess_units(double largest_extent) {
  if (!std::isfinite(largest_extent) || largest_extent < 0.0) return UnitGuess::kUnknown;
  if (largest_extent <= kUnitGuessMetresMax) return UnitGuess::kMetres;
  if (largest_extent <= kUnitGuessMetresMax * 1000.0) return UnitGuess::kMillimetres;
  return UnitGuess::kUnknown;
}

double surface_volume(const std::vector<Vec3>& nodes, const std::vector<Triangle>& triangles) {
  double six_v = 0.0;  // sum of a . (b x c): six times the signed volume
  for (const Triangle& t : triangles) {
    const Vec3& a = nodes[static_cast<std::size_t>(t.v[0])];
    const Vec3& b = nodes[static_cast<std::size_t>(t.v[1])];
    const Vec3& c = nodes[static_cast<std::size_t>(t.v[2])];
    six_v += dot(a, cross(b, c));
  }
  return std::abs(six_v) / 6.0;
}

SurfaceReport check_surface(const SurfaceMesh& mesh, const SurfaceCheckOptions& options) {
  SurfaceReport r;
  r.vertices = static_cast<std::int64_t>(mesh.nodes.size());
  r.triangles = static_cast<std::int64_t>(mesh.triangles.size());
  if (!mesh.nodes.empty()) {
    r.lo = r.hi = mesh.nodes[0];
    for (const Vec3& p : mesh.nodes) {
      for (int k = 0; k < 3; ++k) {
        r.lo[k] = std::min(r.lo[k], p[k]);
        r.hi[k] = std::max(r.hi[k], p[k]);
      }
    }
  }
  const double extent = std::max({r.hi.x - r.lo.x, r.hi.y - r.lo.y, r.hi.z - r.lo.z});
  r.units = guess_units(extent);

  // Each undirected edge: how many triangles use it, and the balance of its two directions
  // (+1 for a->b with a < b, -1 for b->a); an oriented closed surface has count 2, balance 0.
  struct Use {
    int count = 0;
    int balance = 0;
  };
  std::unordered_map<std::uint64_t, Use> edges;
  edges.reserve(mesh.triangles.size() * 2);
  for (const Triangle& t : mesh.triangles) {
    const Vec3& a = mesh.nodes[static_cast<std::size_t>(t.v[0])];
    r.area += 0.5 * norm(cross(mesh.nodes[static_cast<std::size_t>(t.v[1])] - a,
                               mesh.nodes[static_cast<std::size_t>(t.v[2])] - a));
    for (int k = 0; k < 3; ++k) {
      const std::int32_t u = t.v[k], w = t.v[(k + 1) % 3];
      Use& e = edges[mesh_detail::edge_key(u, w)];
      ++e.count;
      e.balance += u < w ? 1 : -1;
    }
  }
  r.oriented = true;
  for (const auto& [key, e] : edges) {
    if (e.count == 1) ++r.boundary_edges;
    if (e.count > 2) ++r.nonmanifold_edges;
    if (e.count == 2 && e.balance != 0) r.oriented = false;
  }
  r.closed = r.boundary_edges == 0 && r.nonmanifold_edges == 0 && !mesh.triangles.empty();
  if (r.closed) r.volume = surface_volume(mesh.nodes, mesh.triangles);
  mesh_detail::find_self_intersections(mesh, options.max_pairs, r);
  return r;
}

std::string solid_problem(const SurfaceReport& r) {
  if (r.triangles == 0) return "no triangles";
  if (r.boundary_edges > 0) {
    return "open surface: " + std::to_string(r.boundary_edges) +
           " boundary edges (edges with one triangle); a solid needs a closed surface";
  }
  if (r.nonmanifold_edges > 0) {
    return "non-manifold surface: " + std::to_string(r.nonmanifold_edges) +
           " edges shared by three or more triangles";
  }
  if (!r.oriented) return "inconsistently oriented triangles (some face inward, some outward)";
  if (r.self_intersections > 0) {
    return "self-intersecting surface: " + std::to_string(r.self_intersections) +
           " crossing triangle pairs (first: triangles " +
           std::to_string(r.first_intersection.first) + " and " +
           std::to_string(r.first_intersection.second) + ")";
  }
  return {};
}

}  // namespace trocar
