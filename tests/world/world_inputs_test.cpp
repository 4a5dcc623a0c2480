// Host inputs on tissue nodes: external nodal forces (analytic static deflection) and kinematic
// node targets (followed exactly, neighbours dragged along).
#include <catch2/catch.hpp>

#include <cmath>
#include <utility>
#include <vector>

#include "misuse_capture.h"
#include "world_fixtures.h"

using namespace trocar;

namespace {

constexpr double kSpacing = 0.01;  // m
constexpr double kK = 10.0;        // N/m per spring
constexpr double kMass = 1e-3;     // kg per node
constexpr double kDamping = 0.05;  // N*s/m per node: every mode decays at c / 2m = 25 1/s

// A sheet of (nx + 1) x ny nodes in the z = 0 plane with only axis springs: rows along x joined by
// springs along y. Column 0 is `first_column` (pinned or kinematic); the rest is free.
TissueModel ladder_sheet(int nx, int ny, NodeKind first_column) {
  TissueModel m;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i <= nx; ++i)
      m.add_node(Vec3{i * kSpacing, j * kSpacing, 0.0}, kMass, i == 0 ? first_column : NodeKind::kFree, kDamping);
  auto id = [nx](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) m.add_spring(id(i, j), id(i + 1, j), kK);
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i <= nx; ++i) m.add_spring(id(i, j), id(i, j + 1), kK);
  return m;
}

World ladder_world(int nx, int ny, NodeKind first_column) {
  WorldDef def;
  def.gravity = Vec3{0.0, 0.0, 0.0};
  def.tissues.push_back(test::tissue_def("sheet", ladder_sheet(nx, ny, first_column), 4));
  return test::make_world(std::move(def));
}

}  // namespace

TEST_CASE("external force: a sheet pinned along one edge and pulled on the other deflects by i F / k") {
  const int nx = 4, ny = 3;
  World w = ladder_world(nx, ny, NodeKind::kPinned);
  const TissueId sheet = w.find_tissue("sheet");
  const TissueModel& m = w.tissue_model(sheet);
  const double F = 0.01;  // N on every free-edge node, along +x
  for (int j = 0; j < ny; ++j) w.set_external_force(sheet, j * (nx + 1) + nx, Vec3{F, 0.0, 0.0});
  CHECK(w.external_force(sheet, nx) == Vec3{F, 0.0, 0.0});
  CHECK(w.external_force(sheet, 0) == Vec3{});
  for (int k = 0; k < 3000; ++k) REQUIRE(w.step(1e-3).flags == kStepOk);
  // the rows are springs in series, each carrying F: node i moves by i F / k; the y springs stay
  // at rest length (every row moves alike)
  const TissueState& s = w.tissue_state(sheet);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const auto n = static_cast<std::size_t>(j * (nx + 1) + i);
      const Vec3 u = s.pos[n] - m.node_rest_pos[n];
      INFO("node (" << i << ", " << j << ") u = " << u.x << " " << u.y << " " << u.z);
      CHECK(u.x == Approx(i * F / kK).margin(1e-9));
      CHECK(std::abs(u.y) < 1e-9);
      CHECK(std::abs(u.z) < 1e-12);
    }
  }
  // the supports carry the load: the rows pull the pinned column with ny F in all
  double pull = 0.0;
  for (int j = 0; j < ny; ++j) pull += s.force[static_cast<std::size_t>(j * (nx + 1))].x;
  CHECK(pull == Approx(ny * F).epsilon(1e-6));
  // cleared: back to rest
  w.clear_external_forces(sheet);
  CHECK(w.external_force(sheet, nx) == Vec3{});
  for (int k = 0; k < 2000; ++k) REQUIRE(w.step(1e-3).flags == kStepOk);
  double worst = 0.0;
  for (std::size_t n = 0; n < s.pos.size(); ++n) worst = std::max(worst, norm(s.pos[n] - m.node_rest_pos[n]));
  CHECK(worst < 1e-9);
  CHECK(w.warnings().total() == 0);
  CHECK(test::misuse_count() == 0);
}

TEST_CASE("kinematic target: a driven node follows its path exactly and drags its neighbours") {
  const int nx = 4, ny = 3;
  World w = ladder_world(nx, ny, NodeKind::kKinematic);
  const TissueId sheet = w.find_tissue("sheet");
  const TissueModel& m = w.tissue_model(sheet);
  const TissueState& s = w.tissue_state(sheet);
  const double dt = 1e-3, A = 0.005, omega = 2.0 * 3.141592653589793 * 2.0;  // 2 Hz
  auto path = [&](int j, double t) {
    const Vec3 rest = m.node_rest_pos[static_cast<std::size_t>(j * (nx + 1))];
    return rest + Vec3{A * (1.0 - std::cos(omega * t)), 0.0, 0.3 * A * std::sin(omega * t)};
  };
  // half a period: the driven column goes out by 2A along x and back to z = 0
  for (int k = 1; k <= 250; ++k) {
    const double t = k * dt;
    std::vector<Vec3> before(static_cast<std::size_t>(ny));
    for (int j = 0; j < ny; ++j) {
      before[static_cast<std::size_t>(j)] = s.pos[static_cast<std::size_t>(j * (nx + 1))];
      w.set_kinematic_target(sheet, j * (nx + 1), path(j, t));
    }
    REQUIRE(w.step(dt).flags == kStepOk);
    for (int j = 0; j < ny; ++j) {
      const auto n = static_cast<std::size_t>(j * (nx + 1));
      INFO("step " << k << " row " << j);
      REQUIRE(s.pos[n] == path(j, t));                                     // exactly on the path
      REQUIRE(s.vel[n] == (path(j, t) - before[static_cast<std::size_t>(j)]) / dt);  // average over the step
    }
  }
  // the rows follow, lagging behind the driven end (soft, damped springs)
  const double driven = s.pos[0].x - m.node_rest_pos[0].x;
  CHECK(driven == Approx(2.0 * A));
  for (int j = 0; j < ny; ++j) {
    for (int i = 1; i <= nx; ++i) {
      const auto n = static_cast<std::size_t>(j * (nx + 1) + i);
      const double u = s.pos[n].x - m.node_rest_pos[n].x;
      INFO("node (" << i << ", " << j << ") follows by " << u / driven);
      CHECK(u > 0.25 * driven);
      CHECK(u < driven);
    }
  }
  // no new targets: the driven nodes stay on the last one at rest, the rest settles around them
  const Vec3 held = s.pos[0];
  for (int k = 0; k < 100; ++k) REQUIRE(w.step(dt).flags == kStepOk);
  CHECK(s.pos[0] == held);
  CHECK(s.vel[0] == Vec3{});
  CHECK(w.warnings().total() == 0);
  CHECK(test::misuse_count() == 0);
}

TEST_CASE("kinematic target: without a target a kinematic node keeps its velocity (unchanged behaviour)") {
  World w = ladder_world(2, 1, NodeKind::kKinematic);
  const TissueId sheet = w.find_tissue("sheet");
  const TissueState& s = w.tissue_state(sheet);
  const Vec3 rest = s.pos[0];
  for (int k = 0; k < 10; ++k) w.step(1e-3);
  CHECK(s.pos[0] == rest);  // velocity zero: never moves
  // a target on one node leaves the other kinematic nodes alone
  World two = ladder_world(2, 2, NodeKind::kKinematic);
  const TissueId sheet2 = two.find_tissue("sheet");
  const TissueState& s2 = two.tissue_state(sheet2);
  const Vec3 other = s2.pos[3];
  two.set_kinematic_target(sheet2, 0, s2.pos[0] + Vec3{0.001, 0.0, 0.0});
  two.step(1e-3);
  CHECK(s2.pos[0].x == Approx(0.001));
  CHECK(s2.pos[3] == other);
}
