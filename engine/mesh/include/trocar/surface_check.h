// Checks of a triangle surface before it is used as a tissue boundary or tetrahedralized:
// closedness (boundary and non-manifold edges), consistent orientation, self-intersection, the
// enclosed volume and a guess of the file's length unit from its size. Pure geometry on the
// engine's types; `trocar mesh info`, `trocar mesh tet` and the asset pipeline share it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "trocar/mesh_io.h"
#include "trocar/vec3.h"

namespace trocar {

/// What a surface's size says about its length unit. Trocar works in metres; a body part that
/// measures more than kUnitGuessMetresMax across is almost certainly in millimetres (a groin region
/// is ~0.15 m, i.e. 150 in mm). Centimetres cannot be told apart from this alone (15 cm reads as
/// "m"), which the documentation says.
enum class UnitGuess { kMetres, kMillimetres, kUnknown };
inline constexpr double kUnitGuessMetresMax = 5.0;  // largest extent (file units) still read as m

/// "m", "mm" or "unknown".
const char* unit_name(UnitGuess unit);
/// The guess from the largest bounding-box extent, in file units: <= 5 m, <= 5000 mm, else unknown.
UnitGuess guess_units(double largest_extent);

struct SelfIntersection {
  std::int32_t first = -1;  // triangle indices
  std::int32_t second = -1;
};

struct SurfaceReport {
  std::int64_t vertices = 0;
  std::int64_t triangles = 0;
  Vec3 lo, hi;                         // bounding box, file units (m after a loader's scale)
  std::int64_t boundary_edges = 0;     // edges with one triangle: the surface has holes
  std::int64_t nonmanifold_edges = 0;  // edges with three or more triangles
  bool oriented = false;               // every interior edge is used once in each direction
  bool closed = false;                 // no boundary or non-manifold edge
  std::int64_t self_intersections =
      0;  // triangle pairs that cross (pairs sharing a vertex skipped)
  SelfIntersection first_intersection;  // the first such pair, for messages
  bool intersection_complete = true;    // false when max_pairs stopped the search early
  double volume = 0.0;                  // |enclosed volume| (file units^3), only when closed
  double area = 0.0;                    // file units^2
  UnitGuess units = UnitGuess::kMetres;
};

/// Runs every check. Self-intersection uses a uniform grid over the triangles' boxes and an exact
/// segment-triangle crossing test on each candidate pair; pairs of triangles that share a vertex
/// are not tested (neighbours always touch), nor are coplanar overlaps (a crossing surface also
/// crosses somewhere non-coplanarly). Cost ~O(n) for a well-spread surface; at most
/// `max_pairs` candidate pairs are tested (then the count is a lower bound and `complete` false).
struct SurfaceCheckOptions {
  std::int64_t max_pairs = 50'000'000;
};
SurfaceReport check_surface(const SurfaceMesh& mesh, const SurfaceCheckOptions& options = {});

/// The first problem that stops `mesh` from bounding a solid, as "open surface: 12 boundary edges"
/// and the like, or an empty string when it is closed, oriented and free of self-intersections.
std::string solid_problem(const SurfaceReport& report);

/// |volume| enclosed by a closed triangle surface (divergence theorem), file units^3.
double surface_volume(const std::vector<Vec3>& nodes, const std::vector<Triangle>& triangles);

}  // namespace trocar
