// Grasping: closing the jaws on tissue holds the nodes between them, opening releases them, and
// closing on nothing is a grasp-missed event.
#include <catch2/catch.hpp>

#include <set>
#include <utility>

#include "world_fixtures.h"

using namespace trocar;

namespace {

World sheet_world(InstrumentKind kind = InstrumentKind::kGrasper) {
  WorldDef def;
  def.gravity = Vec3{0.0, 0.0, 0.0};
  def.tissues.push_back(test::tissue_def("sheet", test::pinned_sheet(11, 0.005, 0.0), 4));
  InstrumentDef g = test::vertical_grasper(Vec3{0.0, 0.0, 0.02});
  g.kind = kind;
  def.instruments.push_back(g);
  return test::make_world(std::move(def));
}

void drive(World& w, InstrumentId id, const Vec3& tip, bool closed, int steps) {
  for (int i = 0; i < steps; ++i) {
    const Vec3 now = w.instrument_tip(id);
    const Vec3 d = tip - now;
    const double n = norm(d);
    const Vec3 next = n > 2.5e-4 ? now + d * (2.5e-4 / n) : tip;  // at most 0.25 m/s
    w.set_instrument_input(id, w.input_for_tip(id, next, 0.0, closed));
    REQUIRE(w.step(1e-3).flags == kStepOk);
  }
}

}  // namespace

TEST_CASE("grasp: closing on a sheet holds the nodes between the jaws, opening frees them") {
  World world = sheet_world();
  const InstrumentId tool = world.find_instrument("grasper");
  const TissueId sheet = world.find_tissue("sheet");
  // open jaws down onto the sheet's centre, just touching
  drive(world, tool, Vec3{0.0, 0.0, 0.003}, false, 100);
  CHECK(world.grasped_count(tool) == 0);
  // close: the nodes inside the open jaws' wedge are grasped, no others
  const InstrumentPose open_pose = world.instrument_pose(tool);
  world.set_instrument_input(tool, world.input_for_tip(tool, open_pose.tip, 0.0, true));
  REQUIRE(world.step(1e-3).flags == kStepOk);
  REQUIRE(world.events().grasp.size() == 1);
  const GraspEvent ge = world.events().grasp[0];
  CHECK(ge.instrument == tool);
  CHECK(ge.tissue == sheet);
  const int n = world.grasped_count(tool);
  CHECK(ge.node_count == n);
  CHECK(n >= 1);
  CHECK(n < 20);
  std::set<std::int32_t> held;
  for (const GraspedNode& g : world.grasped_nodes(tool)) {
    CHECK(g.tissue == sheet);
    held.insert(g.node);
    // every grasped node was near the jaws when they closed
    CHECK(norm(world.tissue_state(sheet).pos[static_cast<std::size_t>(g.node)] - open_pose.tip) < 0.012);
  }
  CHECK(held.count(60) == 1);  // the centre node, right under the tip
  CHECK(world.events().grasp_missed.empty());

  // lift 15 mm: the grasped nodes come along, the pinned edges stay
  drive(world, tool, Vec3{0.0, 0.0, 0.018}, true, 100);
  const TissueState& s = world.tissue_state(sheet);
  for (std::int32_t node : held) CHECK(s.pos[static_cast<std::size_t>(node)].z > 0.010);
  CHECK(s.pos[0].z == 0.0);
  // the tissue pulls the tool down, and the haptic model carries the grasp springs' stiffness
  CHECK(world.instrument_force(tool).z < -0.01);
  CHECK(world.force_model(tool).stiffness(0, 0) <= -n * 200.0 + 1e-9);

  // open: released, event carries the count, and the sheet springs back towards its plane
  world.set_instrument_input(tool, world.input_for_tip(tool, world.instrument_tip(tool), 0.0, false));
  REQUIRE(world.step(1e-3).flags == kStepOk);
  REQUIRE(world.events().release.size() == 1);
  CHECK(world.events().release[0].node_count == n);
  CHECK(world.grasped_count(tool) == 0);
  for (int i = 0; i < 1500; ++i) REQUIRE(world.step(1e-3).flags == kStepOk);
  for (std::int32_t node : held) CHECK(std::abs(s.pos[static_cast<std::size_t>(node)].z) < 0.002);
  CHECK(world.event_counts(tool).grasp == 1);
  CHECK(world.event_counts(tool).release == 1);
}

TEST_CASE("grasp-missed: closing on nothing is allowed and recorded") {
  World world = sheet_world();
  const InstrumentId tool = world.find_instrument("grasper");
  world.set_instrument_input(tool, world.input_for_tip(tool, Vec3{0.0, 0.0, 0.02}, 0.0, true));
  REQUIRE(world.step(1e-3).flags == kStepOk);
  CHECK(world.events().grasp.empty());
  REQUIRE(world.events().grasp_missed.size() == 1);
  CHECK(world.events().grasp_missed[0].instrument == tool);
  CHECK(norm(world.events().grasp_missed[0].tip - Vec3{0.0, 0.0, 0.02}) < 1e-9);
  CHECK(world.grasped_count(tool) == 0);
  // the event is for that step only; opening again releases nothing
  world.set_instrument_input(tool, world.input_for_tip(tool, Vec3{0.0, 0.0, 0.02}, 0.0, false));
  REQUIRE(world.step(1e-3).flags == kStepOk);
  CHECK(world.events().grasp_missed.empty());
  CHECK(world.events().release.empty());
  CHECK(world.event_counts().grasp_missed == 1);
}

TEST_CASE("a stapler's jaws do not grasp") {
  World world = sheet_world(InstrumentKind::kStapler);
  const InstrumentId tool = world.find_instrument("grasper");
  drive(world, tool, Vec3{0.0, 0.0, 0.003}, false, 100);
  world.set_instrument_input(tool, world.input_for_tip(tool, world.instrument_tip(tool), 0.0, true));
  REQUIRE(world.step(1e-3).flags == kStepOk);
  CHECK(world.grasped_count(tool) == 0);
  CHECK(world.events().grasp.empty());
  CHECK(world.events().grasp_missed.empty());
}
