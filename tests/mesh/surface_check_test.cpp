// Surface checks (trocar/surface_check.h): closedness, orientation, self-intersection, volume and
// the unit guess, on hand-built boxes whose answers are known exactly.
#include <catch2/catch.hpp>

#include "trocar/surface_check.h"

using namespace trocar;

namespace {

// an axis-aligned box [lo, hi] as 12 outward counter-clockwise triangles, appended to `m`
void add_box(SurfaceMesh& m, const Vec3& lo, const Vec3& hi) {
  const auto base = static_cast<std::int32_t>(m.nodes.size());
  for (int k = 0; k < 8; ++k) {
    m.nodes.push_back({(k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z});
  }
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.push_back({{base + f[0], base + f[1], base + f[2]}});
    m.triangles.push_back({{base + f[0], base + f[2], base + f[3]}});
  }
}

}  // namespace

TEST_CASE("surface check: a closed box is closed, oriented, free of crossings, volume exact",
          "[mesh][check]") {
  SurfaceMesh m;
  add_box(m, {0, 0, 0}, {0.1, 0.05, 0.02});
  const SurfaceReport r = check_surface(m);
  CHECK(r.closed);
  CHECK(r.oriented);
  CHECK(r.boundary_edges == 0);
  CHECK(r.self_intersections == 0);
  CHECK(r.volume == Approx(0.1 * 0.05 * 0.02).epsilon(1e-12));
  CHECK(r.area == Approx(2 * (0.1 * 0.05 + 0.1 * 0.02 + 0.05 * 0.02)).epsilon(1e-12));
  CHECK(r.units == UnitGuess::kMetres);
  CHECK(solid_problem(r).empty());
}

TEST_CASE("surface check: a box missing a triangle is open, with 3 boundary edges",
          "[mesh][check]") {
  SurfaceMesh m;
  add_box(m, {0, 0, 0}, {1, 1, 1});
  m.triangles.pop_back();
  const SurfaceReport r = check_surface(m);
  CHECK_FALSE(r.closed);
  CHECK(r.boundary_edges == 3);
  CHECK(solid_problem(r).find("open surface: 3 boundary edges") != std::string::npos);
}

TEST_CASE("surface check: one flipped triangle breaks the orientation", "[mesh][check]") {
  SurfaceMesh m;
  add_box(m, {0, 0, 0}, {1, 1, 1});
  std::swap(m.triangles[0].v[1], m.triangles[0].v[2]);
  const SurfaceReport r = check_surface(m);
  CHECK(r.closed);
  CHECK_FALSE(r.oriented);
  CHECK(solid_problem(r).find("inconsistently oriented") != std::string::npos);
}

TEST_CASE("surface check: interpenetrating boxes cross, separate ones do not", "[mesh][check]") {
  SurfaceMesh crossing;
  add_box(crossing, {0, 0, 0}, {1, 1, 1});
  add_box(crossing, {0.5, 0.25, 0.25}, {1.5, 0.75, 0.75});  // pokes through the x = 1 face
  const SurfaceReport r = check_surface(crossing);
  CHECK(r.closed);
  // the second box's 4 long edges pierce the face x = 1 (2 triangles) and x = 0.5 face lies
  // inside: each piercing edge crosses one triangle of the first box's face
  CHECK(r.self_intersections >= 4);
  CHECK(solid_problem(r).find("self-intersecting surface") != std::string::npos);

  SurfaceMesh apart;
  add_box(apart, {0, 0, 0}, {1, 1, 1});
  add_box(apart, {1.5, 0, 0}, {2.5, 1, 1});
  CHECK(check_surface(apart).self_intersections == 0);
  // nested boxes do not cross either (a solid with a cavity is still a valid surface here)
  SurfaceMesh nested;
  add_box(nested, {0, 0, 0}, {1, 1, 1});
  add_box(nested, {0.25, 0.25, 0.25}, {0.75, 0.75, 0.75});
  CHECK(check_surface(nested).self_intersections == 0);
}

TEST_CASE("surface check: unit guess from the largest extent", "[mesh][check]") {
  CHECK(guess_units(0.15) == UnitGuess::kMetres);  // a groin region in m
  CHECK(guess_units(5.0) == UnitGuess::kMetres);
  CHECK(guess_units(150.0) == UnitGuess::kMillimetres);  // the same in mm
  CHECK(guess_units(1.0e5) == UnitGuess::kUnknown);
  CHECK(std::string(unit_name(UnitGuess::kMillimetres)) == "mm");
  SurfaceMesh m;
  add_box(m, {0, 0, 0}, {120, 80, 50});
  CHECK(check_surface(m).units == UnitGuess::kMillimetres);
}
