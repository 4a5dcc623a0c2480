// Ids are harmless when null, stale, foreign or out of range, in every build type: every World call
// that takes an id (or an index, or a node) checks it, returns the documented harmless value, has
// no effect on the world, counts the misuse in warnings() and reports it through the assert hook.
// Runs on an empty world and on a populated one.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "misuse_capture.h"
#include "trocar/world_state.h"
#include "world_fixtures.h"

using namespace trocar;

namespace {

WorldDef small_def() {
  WorldDef def;
  def.tissues.push_back(test::tissue_def("block", test::pinned_block(4, 2, 0.01, 0.0), 2));
  def.tissues.push_back(test::tissue_def("sheet", test::pinned_sheet(5, 0.005, 0.001), 2));
  def.instruments.push_back(test::vertical_grasper(Vec3{0.0, 0.0, 0.03}));
  RegionDef r;
  r.name = "corner";
  r.tissue = "sheet";
  r.nodes = {0, 1};
  def.regions.push_back(r);
  return def;
}

// Calls every id-taking member of World with (t, i, r), checks each harmless result and that each
// bad id produced exactly one report; returns the number of reports expected (and checked).
void check_every_call_is_harmless(World& w, TissueId t, InstrumentId i, RegionId r) {
  REQUIRE_FALSE(w.is_valid(t));
  REQUIRE_FALSE(w.is_valid(i));
  REQUIRE_FALSE(w.is_valid(r));
  const std::uint64_t hash = w.state_hash();
  const WorldWarnings before = w.warnings();
  test::clear_misuse();
  std::size_t expected = 0;
  auto one = [&](const char* call, int n = 1) {
    expected += static_cast<std::size_t>(n);
    INFO(call);
    CHECK(test::misuse_count() == expected);
    if (test::misuse_count() > 0) {
      const std::string& m = test::misuse_reports().back().message;
      CHECK(m.find(std::string("World::") + call + ":") != std::string::npos);
    }
  };

  // lookup
  CHECK(w.name(t).empty());
  one("name");
  CHECK(w.name(i).empty());
  one("name");
  CHECK(w.name(r).empty());
  one("name");

  // input
  InstrumentInput in;
  in.handle_offset = Vec3{0.0, 0.0, 0.05};
  in.jaw_closed = true;
  w.set_instrument_input(i, in);
  one("set_instrument_input");
  const InstrumentInput& got = w.instrument_input(i);
  CHECK(got.handle_offset == Vec3{});
  CHECK_FALSE(got.jaw_closed);
  one("instrument_input");
  const InstrumentInput ik = w.input_for_tip(i, Vec3{0.0, 0.0, 0.01}, 0.25, true);
  CHECK(ik.handle_offset == Vec3{});
  CHECK(ik.roll == 0.25);
  CHECK(ik.jaw_closed);
  one("input_for_tip");

  // host inputs on tissues
  w.set_external_force(t, 0, Vec3{1.0, 2.0, 3.0});
  one("set_external_force");
  w.clear_external_forces(t);
  one("clear_external_forces");
  CHECK(w.external_force(t, 0) == Vec3{});
  one("external_force");
  w.set_kinematic_target(t, 0, Vec3{0.1, 0.0, 0.0});
  one("set_kinematic_target");

  // counts and tissue access
  const EventCounts c = w.event_counts(i);
  CHECK(c.contact_begin + c.contact_end + c.grasp + c.release + c.grasp_missed + c.force_over_threshold == 0);
  one("event_counts");
  const TissueModel& m = w.tissue_model(t);
  CHECK(m.node_count() == 0);
  CHECK(m.spring_count() == 0);
  one("tissue_model");
  const TissueState& s = w.tissue_state(t);
  CHECK(s.pos.empty());
  CHECK(s.vel.empty());
  CHECK(s.time == 0.0);
  one("tissue_state");
  CHECK(w.max_strain(t) == 0.0);
  one("max_strain");

  // instruments
  const InstrumentPose p = w.instrument_pose(i);
  CHECK(p.tip == Vec3{});
  CHECK_FALSE(p.jaw_closed);
  one("instrument_pose");
  CHECK(w.instrument_tip(i) == Vec3{});
  one("instrument_tip");
  CHECK(w.instrument_force(i) == Vec3{});
  one("instrument_force");
  const LocalForceModel fm = w.force_model(i);
  CHECK(fm.f0 == Vec3{});
  CHECK(fm.sequence == 0);
  one("force_model");
  CHECK(w.grasped_nodes(i).empty());
  one("grasped_nodes");
  CHECK(w.grasped_count(i) == 0);
  one("grasped_count");
  CHECK(w.contact_count(i) == 0);
  one("contact_count");
  CHECK_FALSE(w.in_contact(i, t));
  one("in_contact", 2);

  // regions
  CHECK(w.region_tissue(r) == TissueId{});
  one("region_tissue");
  CHECK(w.region_nodes(r).empty());
  one("region_nodes");
  std::vector<Vec3> pos{Vec3{1.0, 1.0, 1.0}};
  w.region_node_positions(r, pos);
  CHECK(pos.empty());
  one("region_node_positions");
  CHECK(std::isinf(w.distance_to_region(Vec3{}, r)));
  one("distance_to_region");
  CHECK(std::isinf(w.tip_distance_to_region(i, r)));
  one("tip_distance_to_region", 2);
  CHECK_FALSE(w.tip_in_region(i, r));
  one("tip_in_region", 2);
  CHECK(w.max_strain(r) == 0.0);
  one("max_strain");
  CHECK(w.region_exposed_fraction(r) == 0.0);
  one("region_exposed_fraction");

  // index-based lookup
  CHECK(w.tissue_at(-1) == TissueId{});
  one("tissue_at");
  CHECK(w.tissue_at(w.tissue_count()) == TissueId{});
  one("tissue_at");
  CHECK(w.instrument_at(w.instrument_count()) == InstrumentId{});
  one("instrument_at");
  CHECK(w.region_at(w.region_count() + 7) == RegionId{});
  one("region_at");

  // every misuse counted once as an invalid id, and nothing changed
  CHECK(w.warnings().invalid_id - before.invalid_id == expected);
  CHECK(w.warnings().node_out_of_range == before.node_out_of_range);
  CHECK(w.state_hash() == hash);
  test::clear_misuse();
}

}  // namespace

TEST_CASE("ids: an empty world answers every call harmlessly") {
  World w = test::make_world(WorldDef{});
  CHECK(w.tissue_count() == 0);
  CHECK(w.instrument_count() == 0);
  CHECK(w.region_count() == 0);
  check_every_call_is_harmless(w, TissueId{}, InstrumentId{}, RegionId{});
  // index 1 of a world with nothing in it, with the right world serial
  World other = test::make_world(small_def());
  const TissueId t1 = other.tissue_at(0);
  const InstrumentId i1 = other.instrument_at(0);
  const RegionId r1 = other.region_at(0);
  check_every_call_is_harmless(w, t1, i1, r1);  // from another world
  // and the empty world still steps, snapshots and renders
  for (int k = 0; k < 3; ++k) CHECK(w.step(1e-3).flags == kStepOk);
  CHECK(w.step_count() == 3);
  WorldState st = w.save_state();
  CHECK(st.tissues.empty());
  CHECK(w.restore_state(st).ok());
  CHECK(w.step_count() == 3);
  RenderSnapshot snap;
  w.fill_render_snapshot(snap);
  CHECK(snap.tissues.empty());
  CHECK(test::misuse_count() == 0);
}

TEST_CASE("ids: null, out-of-range, foreign and stale ids on a populated world") {
  World w = test::make_world(small_def());
  const TissueId sheet = w.find_tissue("sheet");
  const InstrumentId tool = w.find_instrument("grasper");
  const RegionId corner = w.find_region("corner");
  REQUIRE(w.is_valid(sheet));
  REQUIRE(w.is_valid(tool));
  REQUIRE(w.is_valid(corner));
  for (int k = 0; k < 5; ++k) w.step(1e-3);

  SECTION("null ids") { check_every_call_is_harmless(w, TissueId{}, InstrumentId{}, RegionId{}); }
  SECTION("indices out of range, this world's serial") {
    check_every_call_is_harmless(w, TissueId{3, sheet.world}, InstrumentId{2, tool.world},
                                 RegionId{2, corner.world});
    check_every_call_is_harmless(w, TissueId{0, sheet.world}, InstrumentId{0, tool.world},
                                 RegionId{0, corner.world});
    check_every_call_is_harmless(w, TissueId{0xffffffffu, sheet.world}, InstrumentId{0xffffffffu, tool.world},
                                 RegionId{0xffffffffu, corner.world});
  }
  SECTION("ids of another live world (same indices)") {
    World other = test::make_world(small_def());
    check_every_call_is_harmless(w, other.find_tissue("sheet"), other.find_instrument("grasper"),
                                 other.find_region("corner"));
  }
  SECTION("stale ids: the world was destroyed and re-created from the same def") {
    TissueId t;
    InstrumentId i;
    RegionId r;
    {
      World gone = test::make_world(small_def());
      t = gone.find_tissue("sheet");
      i = gone.find_instrument("grasper");
      r = gone.find_region("corner");
    }
    World again = test::make_world(small_def());
    CHECK_FALSE(again.is_valid(t));  // same name, same index, new generation
    check_every_call_is_harmless(again, t, i, r);
    check_every_call_is_harmless(w, t, i, r);
    // a world moved into `w` takes its ids with it; the old ones are stale
    const TissueId old_sheet = w.find_tissue("sheet");
    w = std::move(again);
    CHECK_FALSE(w.is_valid(old_sheet));
    CHECK(w.is_valid(w.find_tissue("sheet")));
  }
  // the valid ids still work after all that
  CHECK(w.is_valid(w.find_tissue("sheet")));
  CHECK(w.name(w.find_tissue("sheet")) == "sheet");
  CHECK(test::misuse_count() == 0);
}

TEST_CASE("ids: node indices out of range and wrong node kinds are harmless") {
  World w = test::make_world(small_def());
  const TissueId sheet = w.find_tissue("sheet");
  const std::int32_t n = w.tissue_model(sheet).node_count();
  const std::uint64_t hash = w.state_hash();
  for (std::int32_t bad : {-1, n, n + 100, std::numeric_limits<std::int32_t>::min()}) {
    w.set_external_force(sheet, bad, Vec3{1.0, 0.0, 0.0});
    CHECK(w.external_force(sheet, bad) == Vec3{});
    w.set_kinematic_target(sheet, bad, Vec3{});
  }
  CHECK(w.warnings().node_out_of_range == 12);
  CHECK(test::misuse_count() == 12);
  // a free node (12, the centre) and a pinned one (0, a corner) are not kinematic
  w.set_kinematic_target(sheet, 12, Vec3{0.0, 0.0, 0.01});
  w.set_kinematic_target(sheet, 0, Vec3{0.0, 0.0, 0.01});
  CHECK(w.warnings().not_kinematic == 2);
  CHECK(test::misuse_count() == 14);
  CHECK(test::misuse_reports().back().message.find("is pinned, not kinematic") != std::string::npos);
  CHECK(w.state_hash() == hash);
  // non-finite values are ignored and counted, not reported as programmer errors
  w.set_external_force(sheet, 12, Vec3{std::nan(""), 0.0, 0.0});
  CHECK(w.external_force(sheet, 12) == Vec3{});
  CHECK(w.warnings().non_finite_input == 1);
  CHECK(test::misuse_count() == 14);
  CHECK(w.warnings().total() == 15);
  // after all that the world steps as one never misused
  World clean = test::make_world(small_def());
  for (int k = 0; k < 20; ++k) {
    w.step(1e-3);
    clean.step(1e-3);
  }
  CHECK(w.state_hash() == clean.state_hash());
}
