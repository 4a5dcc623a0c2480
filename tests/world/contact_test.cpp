// Tool-tissue contact: equal and opposite forces, no tunnelling at 0.5 m/s, event ordering.
#include <catch2/catch.hpp>

#include <map>
#include <utility>
#include <vector>

#include "world_fixtures.h"

using namespace trocar;

namespace {

WorldDef block_scene(const Vec3& tip) {
  WorldDef def;
  def.gravity = Vec3{0.0, 0.0, 0.0};
  def.tissues.push_back(test::tissue_def("block", test::pinned_block(7, 3, 0.01, 0.0), 2));
  def.instruments.push_back(test::vertical_grasper(tip));
  return def;
}

WorldDef sheet_scene(const Vec3& tip, int n = 11, double h = 0.005) {
  WorldDef def;
  def.gravity = Vec3{0.0, 0.0, 0.0};
  TissueDef t = test::tissue_def("sheet", test::pinned_sheet(n, h, 0.0), 4);
  def.tissues.push_back(std::move(t));
  def.instruments.push_back(test::vertical_grasper(tip));
  return def;
}

}  // namespace

TEST_CASE("contact: the instrument feels the opposite of what the supports carry") {
  World world = test::make_world(block_scene(Vec3{0.001, 0.002, 0.02}));
  const InstrumentId tool = world.find_instrument("grasper");
  const TissueId block = world.find_tissue("block");
  // press 4 mm below the top face (tip radius + node radius overlap), closed jaws, then hold
  InstrumentInput in = world.input_for_tip(tool, Vec3{0.001, 0.002, -0.004}, 0.0, true);
  world.set_instrument_input(tool, in);
  for (int i = 0; i < 3000; ++i) REQUIRE(world.step(1e-3).flags == kStepOk);
  const Vec3 f = world.instrument_force(tool);
  REQUIRE(world.contact_count(tool) > 0);
  // the tissue pushes the tool up
  CHECK(f.z > 0.05);
  // supports: the force the tissue puts on its pinned nodes, i.e. minus what they push back with
  const TissueState& s = world.tissue_state(block);
  const TissueModel& m = world.tissue_model(block);
  Vec3 support;
  for (std::size_t i = 0; i < s.force.size(); ++i)
    if (m.node_kind[i] == NodeKind::kPinned) support += s.force[i];
  // at rest: tool force on tissue (-f) is carried by the supports: sum pinned-node load = -f
  INFO("tool force " << f.x << " " << f.y << " " << f.z << " support load " << support.x << " "
                     << support.y << " " << support.z);
  CHECK(norm(support + f) < 0.02 * norm(f));
  // the published haptic model is consistent with the force and is stiff along +z
  const LocalForceModel hm = world.force_model(tool);
  CHECK(norm(hm.f0 - f) < 1e-12);
  CHECK(hm.stiffness(2, 2) < 0.0);
  CHECK(norm(hm.x0 - world.instrument_tip(tool)) < 1e-12);
}

TEST_CASE("contact: a tool driven at 0.5 m/s into a sheet never ends up on its far side") {
  for (const bool open_jaws : {false, true}) {
    World world = test::make_world(sheet_scene(Vec3{0.0005, 0.0007, 0.01}));
    const InstrumentId tool = world.find_instrument("grasper");
    const TissueId sheet = world.find_tissue("sheet");
    const double speed = 0.5;  // m/s, straight down
    Vec3 tip{0.0005, 0.0007, 0.01};
    int steps_in_contact = 0;
    for (int i = 0; i < 60; ++i) {  // 30 mm of travel: 20 mm past the sheet's rest plane
      tip.z -= speed * 1e-3;
      world.set_instrument_input(tool, world.input_for_tip(tool, tip, 0.0, !open_jaws));
      REQUIRE(world.step(1e-3).flags == kStepOk);
      if (world.contact_count(tool) > 0) ++steps_in_contact;
      // every node within the tool's footprint stays below the tip. Footprint: jaw radius 1 mm plus
      // the 2 mm contact radius of a sample, less 0.5 mm of allowed penalty overlap; nodes just
      // outside it may rise along the sides of the jaws as the sheet wraps around the tool
      const TissueState& s = world.tissue_state(sheet);
      for (const Vec3& p : s.pos) {
        const double lateral = std::hypot(p.x - tip.x, p.y - tip.y);
        if (lateral < 0.0025) {
          INFO("step " << i << " tip z " << tip.z << " node z " << p.z << " lateral " << lateral);
          REQUIRE(p.z < tip.z);
        }
      }
    }
    CHECK(steps_in_contact > 30);
    CHECK(world.tissue_state(sheet).pos[60].z < -0.015);  // the centre node was carried along
  }
}

TEST_CASE("contact: a tool driven at 0.5 m/s into a block never ends up inside its top layer") {
  World world = test::make_world(block_scene(Vec3{0.0, 0.0, 0.01}));
  const InstrumentId tool = world.find_instrument("grasper");
  const TissueId block = world.find_tissue("block");
  Vec3 tip{0.0, 0.0, 0.01};
  for (int i = 0; i < 30; ++i) {  // 15 mm down: 5 mm into the block
    tip.z -= 0.5e-3;
    world.set_instrument_input(tool, world.input_for_tip(tool, tip, 0.0, true));
    REQUIRE(world.step(1e-3).flags == kStepOk);
    const TissueModel& m = world.tissue_model(block);
    const TissueState& s = world.tissue_state(block);
    for (std::size_t n = 0; n < s.pos.size(); ++n) {
      if (m.node_rest_pos[n].z < -1e-9) continue;  // top layer only
      if (std::hypot(s.pos[n].x - tip.x, s.pos[n].y - tip.y) < 0.0025) REQUIRE(s.pos[n].z < tip.z);
    }
  }
  CHECK(world.contact_count(tool) > 0);
}

TEST_CASE("contact events: begin before end, one begin per pair while in contact") {
  World world = test::make_world(sheet_scene(Vec3{0.0, 0.0, 0.01}));
  const InstrumentId tool = world.find_instrument("grasper");
  const TissueId sheet = world.find_tissue("sheet");
  std::vector<int> log;  // +1 begin, -1 end, in step order
  bool in_contact = false;
  for (int cycle = 0; cycle < 3; ++cycle) {
    for (int dir : {-1, +1}) {
      for (int i = 0; i < 40; ++i) {  // 10 mm down, then 10 mm up, at 0.25 m/s
        const double z = dir < 0 ? 0.01 - 0.00025 * (i + 1) : 0.00025 * (i + 1);
        world.set_instrument_input(tool, world.input_for_tip(tool, Vec3{0.0, 0.0, z}, 0.0, true));
        REQUIRE(world.step(1e-3).flags == kStepOk);
        const StepEvents ev = world.events();
        for (const ContactBeginEvent& e : ev.contact_begin) {
          CHECK(e.instrument == tool);
          CHECK(e.tissue == sheet);
          CHECK(e.node_count > 0);
          CHECK_FALSE(in_contact);
          in_contact = true;
          log.push_back(+1);
        }
        for (const ContactEndEvent& e : ev.contact_end) {
          CHECK(e.tissue == sheet);
          CHECK(in_contact);
          in_contact = false;
          log.push_back(-1);
        }
        CHECK(world.in_contact(tool, sheet) == in_contact);
      }
    }
    for (int i = 0; i < 20; ++i) world.step(1e-3);  // let the sheet settle away from the tool
  }
  // at least one begin/end per cycle (the recoiling sheet may touch the retreating tool again),
  // strictly alternating, and the totals agree with the arrays
  REQUIRE(log.size() >= 6);
  REQUIRE(log.size() % 2 == 0);
  for (std::size_t i = 0; i < log.size(); ++i) CHECK(log[i] == (i % 2 == 0 ? +1 : -1));
  CHECK(world.event_counts().contact_begin == log.size() / 2);
  CHECK(world.event_counts(tool).contact_end == log.size() / 2);
}

TEST_CASE("contact: the tunnelling check does catch a tool that passes through") {
  // control for the 0.5 m/s test: with collision switched off for the sheet, the same drive ends
  // with the sheet's centre node above the tip, which is what that test rules out
  for (const bool collide : {false, true}) {
    WorldDef def = sheet_scene(Vec3{0.0005, 0.0007, 0.01});
    def.tissues[0].collide = collide;
    World world = test::make_world(std::move(def));
    const InstrumentId tool = world.find_instrument("grasper");
    const TissueId sheet = world.find_tissue("sheet");
    Vec3 tip{0.0005, 0.0007, 0.01};
    for (int i = 0; i < 40; ++i) {
      tip.z -= 0.5e-3;
      world.set_instrument_input(tool, world.input_for_tip(tool, tip, 0.0, true));
      REQUIRE(world.step(1e-3).flags == kStepOk);
    }
    const Vec3 centre = world.tissue_state(sheet).pos[60];
    INFO("collide " << collide << " centre node z " << centre.z << " tip z " << tip.z);
    CHECK((centre.z > tip.z) == !collide);
  }
}
