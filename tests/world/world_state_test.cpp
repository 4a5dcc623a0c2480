// WorldState: save mid-grasp, step, restore, step again: the same hashes and bitwise the same
// instrument forces, in the same world and in a second world built from the same def; host inputs
// and the guard's carried state are part of the state; states of other layouts are rejected.
#include <catch2/catch.hpp>

#include <cstring>
#include <utility>
#include <vector>

#include "flap_scene.h"
#include "misuse_capture.h"
#include "trocar/world_state.h"
#include "world_fixtures.h"

using namespace trocar;

namespace {

constexpr double kRoll = 1.5707963267948966;  // jaws open in the vertical plane through the shaft

// moves the grasper tip towards `goal` at `speed` (m/s) for `steps` 1 ms steps; the input depends
// only on the world's state, so a restored world gets the same inputs
void drive(World& w, InstrumentId g, const Vec3& goal, double speed, bool closed, int steps) {
  for (int i = 0; i < steps; ++i) {
    const Vec3 now = w.instrument_tip(g);
    const Vec3 d = goal - now;
    const double n = norm(d);
    const Vec3 next = n > speed * 1e-3 ? now + d * (speed * 1e-3 / n) : goal;
    w.set_instrument_input(g, w.input_for_tip(g, next, kRoll, closed));
    REQUIRE(w.step(1e-3).flags == kStepOk);
  }
}

struct Trace {
  std::vector<std::uint64_t> hash;
  std::vector<Vec3> force;
  std::vector<int> grasped, contacts;
  std::vector<std::uint64_t> events;
};

bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof(Vec3)) == 0; }

std::uint64_t events_this_step(const World& w) {
  const StepEvents e = w.events();
  return e.contact_begin.size() + e.contact_end.size() + e.grasp.size() + e.release.size() +
         e.grasp_missed.size() + e.tear.size() + e.force_over_threshold.size() + e.tissue_guard.size();
}

// M steps of the retraction script: lift and pull back (the grasp stays closed); an external force
// set before the save is cleared half way, so the restored world must have had it too
Trace run_script(World& w, int steps) {
  const InstrumentId g = w.find_instrument(flap_scene::kGrasper);
  const TissueId wall = w.find_tissue(flap_scene::kWall);
  Trace t;
  for (int k = 0; k < steps; ++k) {
    if (k == steps / 2) w.clear_external_forces(wall);
    const Vec3 goal = k < steps / 3 ? Vec3{0.0, 0.0, 0.035} : Vec3{0.0, -0.03, 0.05};
    drive(w, g, goal, 0.05, true, 1);
    t.hash.push_back(w.state_hash());
    t.force.push_back(w.instrument_force(g));
    t.grasped.push_back(w.grasped_count(g));
    t.contacts.push_back(w.contact_count(g));
    t.events.push_back(events_this_step(w));
  }
  return t;
}

void require_same(const Trace& a, const Trace& b) {
  REQUIRE(a.hash.size() == b.hash.size());
  for (std::size_t k = 0; k < a.hash.size(); ++k) {
    INFO("step " << k << " after the save");
    REQUIRE(a.hash[k] == b.hash[k]);
    REQUIRE(same_bits(a.force[k], b.force[k]));
    REQUIRE(a.grasped[k] == b.grasped[k]);
    REQUIRE(a.contacts[k] == b.contacts[k]);
    REQUIRE(a.events[k] == b.events[k]);
  }
}

WorldDef flap_def() {
  Result<WorldDef> def = build_flap_retraction_scene();
  if (!def.ok()) FAIL(def.error().message());
  return std::move(def.value());
}

}  // namespace

TEST_CASE("world state: restore mid-grasp reproduces the next steps bit for bit (flap scene)") {
  const WorldDef def = flap_def();
  World w = test::make_world(def);
  const InstrumentId g = w.find_instrument(flap_scene::kGrasper);
  const TissueId wall = w.find_tissue(flap_scene::kWall);
  const TissueId sheet = w.find_tissue(flap_scene::kSheet);
  // as in flap_scene_test: roll the jaws, approach the free edge with them open, close, lift a little
  drive(w, g, w.instrument_tip(g), 0.0, false, 100);
  drive(w, g, Vec3{0.0, 0.016, 0.002}, 0.1, false, 600);
  drive(w, g, w.instrument_tip(g), 0.0, true, 50);
  drive(w, g, Vec3{0.0, 0.0, 0.035}, 0.05, true, 150);
  REQUIRE(w.event_counts(g).grasp == 1);
  REQUIRE(w.grasped_count(g) >= 2);
  REQUIRE(w.contact_count(g) + w.grasped_count(g) > 0);
  // a host force on a wall node under the flap, kept over the save
  w.set_external_force(wall, w.region_nodes(w.find_region(flap_scene::kTarget))[0], Vec3{0.0, 0.0, -0.02});

  const WorldState saved = w.save_state();
  const std::uint64_t hash_at_save = w.state_hash();
  const double time_at_save = w.time();
  const std::uint64_t steps_at_save = w.step_count();
  const double strain_at_save = w.max_strain(sheet);
  const std::vector<GraspedNode> held(w.grasped_nodes(g).begin(), w.grasped_nodes(g).end());
  REQUIRE(saved.layout == w.layout_signature());
  REQUIRE(saved.instruments[0].grasps.size() == held.size());

  const int M = 400;
  const Trace first = run_script(w, M);
  CHECK(w.state_hash() != hash_at_save);

  SECTION("into the same world") {
    REQUIRE(w.restore_state(saved).ok());
    CHECK(w.state_hash() == hash_at_save);
    CHECK(w.time() == time_at_save);
    CHECK(w.step_count() == steps_at_save);
    CHECK(w.max_strain(sheet) == strain_at_save);
    CHECK(events_this_step(w) == 0);  // the events belonged to the step that produced them
    REQUIRE(w.grasped_count(g) == static_cast<int>(held.size()));
    for (std::size_t k = 0; k < held.size(); ++k) {
      CHECK(w.grasped_nodes(g)[k].tissue == held[k].tissue);
      CHECK(w.grasped_nodes(g)[k].node == held[k].node);
    }
    require_same(first, run_script(w, M));
    // and once more, to show the restore does not depend on what ran in between
    REQUIRE(w.restore_state(saved).ok());
    require_same(first, run_script(w, M));
  }
  SECTION("into a second world created from the same def") {
    World other = test::make_world(def);
    REQUIRE(other.layout_signature() == w.layout_signature());
    REQUIRE(other.restore_state(saved).ok());
    CHECK(other.state_hash() == hash_at_save);
    const InstrumentId g2 = other.find_instrument(flap_scene::kGrasper);
    REQUIRE(other.grasped_count(g2) == static_cast<int>(held.size()));
    // the holds name this world's ids
    const TissueId held_tissue = other.grasped_nodes(g2)[0].tissue;
    CHECK(other.is_valid(held_tissue));
    CHECK(other.name(held_tissue) == w.name(held[0].tissue));
    CHECK(other.event_counts(g2).grasp == 1);
    require_same(first, run_script(other, M));
  }
  SECTION("saving into a used state gives the same state") {
    WorldState again = w.save_state();  // of the later state
    REQUIRE(w.restore_state(saved).ok());
    w.save_state(again);                 // reuses again's arrays
    CHECK(again.time == saved.time);
    CHECK(again.tissues[1].state.pos == saved.tissues[1].state.pos);
    CHECK(again.tissues[0].broadphase_boxes == saved.tissues[0].broadphase_boxes);
    CHECK(again.instruments[0].grasps.size() == saved.instruments[0].grasps.size());
    World other = test::make_world(def);
    REQUIRE(other.restore_state(again).ok());
    require_same(first, run_script(other, M));
  }
  CHECK(test::misuse_count() == 0);
}

TEST_CASE("world state: a state from another layout is rejected and the world is left alone") {
  World flap = test::make_world(flap_def());
  WorldDef small;
  small.tissues.push_back(test::tissue_def("block", test::pinned_block(5, 2, 0.01, 0.0), 2));
  small.tissues.push_back(test::tissue_def("sheet", test::pinned_sheet(5, 0.005, 0.001), 4));
  small.instruments.push_back(test::vertical_grasper(Vec3{0.0, 0.0, 0.03}));
  World w = test::make_world(std::move(small));
  for (int k = 0; k < 10; ++k) w.step(1e-3);
  const std::uint64_t hash = w.state_hash();
  CHECK(flap.layout_signature() != w.layout_signature());

  const Result<void> foreign = w.restore_state(flap.save_state());
  REQUIRE_FALSE(foreign.ok());
  INFO(foreign.error().message());
  CHECK(foreign.error().message() == "restore_state: tissue 'block': nodes: 243 in the state, 50 in this world");
  CHECK(w.state_hash() == hash);

  const Result<void> empty = w.restore_state(WorldState{});
  REQUIRE_FALSE(empty.ok());
  CHECK(empty.error().message().find("empty") != std::string::npos);

  // same counts, other names: only the layout signature tells them apart
  WorldDef renamed;
  renamed.tissues.push_back(test::tissue_def("block", test::pinned_block(5, 2, 0.01, 0.0), 2));
  renamed.tissues.push_back(test::tissue_def("sheet2", test::pinned_sheet(5, 0.005, 0.001), 4));
  renamed.instruments.push_back(test::vertical_grasper(Vec3{0.0, 0.0, 0.03}));
  World r = test::make_world(std::move(renamed));
  const Result<void> other_layout = w.restore_state(r.save_state());
  REQUIRE_FALSE(other_layout.ok());
  CHECK(other_layout.error().message().find("another layout") != std::string::npos);

  // a tampered state: one node too few, a grasp on a node that does not exist
  WorldState st = w.save_state();
  st.tissues[1].state.pos.pop_back();
  CHECK_FALSE(w.restore_state(st).ok());
  st = w.save_state();
  st.instruments[0].grasps.push_back({1, 999, Vec3{}});
  const Result<void> bad_grasp = w.restore_state(st);
  REQUIRE_FALSE(bad_grasp.ok());
  CHECK(bad_grasp.error().message().find("grasp hold on tissue 1 node 999 out of range") != std::string::npos);
  CHECK(w.state_hash() == hash);
  // its own state is fine
  CHECK(w.restore_state(w.save_state()).ok());
  CHECK(w.state_hash() == hash);
}

TEST_CASE("world state: host inputs and the guard's counters are part of the state") {
  SECTION("kinematic targets and external forces") {
    // a strip: kinematic node 0, free nodes 1..4, a host force on the end node
    TissueModel m;
    for (int i = 0; i < 5; ++i)
      m.add_node(Vec3{0.01 * i, 0.0, 0.0}, 1e-3, i == 0 ? NodeKind::kKinematic : NodeKind::kFree, 0.02);
    for (int i = 0; i < 4; ++i) m.add_spring(i, i + 1, 10.0);
    WorldDef def;
    def.tissues.push_back(test::tissue_def("strip", std::move(m), 2));
    World w = test::make_world(def);
    const TissueId strip = w.find_tissue("strip");
    w.set_kinematic_target(strip, 0, Vec3{0.0, 0.004, 0.0});
    w.set_external_force(strip, 4, Vec3{0.0, 0.0, 0.003});
    for (int k = 0; k < 20; ++k) w.step(1e-3);
    // the saved target is a new one not yet reached: restore must bring it back
    w.set_kinematic_target(strip, 0, Vec3{0.002, 0.004, 0.001});
    const WorldState saved = w.save_state();
    REQUIRE(saved.tissues[0].kinematic_targets.size() == 1);
    auto run = [&](World& x) {
      std::vector<std::uint64_t> h;
      for (int k = 0; k < 60; ++k) {
        if (k == 30) x.clear_external_forces(strip);
        if (k == 40) x.set_kinematic_target(x.find_tissue("strip"), 0, Vec3{0.0, 0.0, 0.0});
        x.step(1e-3);
        h.push_back(x.state_hash());
      }
      return h;
    };
    const std::vector<std::uint64_t> a = run(w);
    REQUIRE(w.restore_state(saved).ok());
    CHECK(w.external_force(strip, 4) == Vec3{0.0, 0.0, 0.003});
    CHECK(run(w) == a);
    World fresh = test::make_world(def);
    REQUIRE(fresh.restore_state(saved).ok());
    std::vector<std::uint64_t> b;
    for (int k = 0; k < 60; ++k) {
      if (k == 30) fresh.clear_external_forces(fresh.find_tissue("strip"));
      if (k == 40) fresh.set_kinematic_target(fresh.find_tissue("strip"), 0, Vec3{0.0, 0.0, 0.0});
      fresh.step(1e-3);
      b.push_back(fresh.state_hash());
    }
    CHECK(b == a);
  }
  SECTION("guard: consecutive failures and the frozen flag") {
    // a block stepped far above its explicit limit with no retries: every step fails, the third
    // freezes the tissue
    TissueModel block = test::pinned_block(5, 3, 0.01, 0.0, 2e3, 1e-3);
    WorldDef def;
    TissueDef td = test::tissue_def("block", std::move(block), 1);
    td.guard_settings.retry_substep_factor = 1;
    td.guard_settings.retry_implicit = false;
    td.guard_settings.freeze_after_failures = 3;
    def.tissues.push_back(std::move(td));
    World w = test::make_world(def);
    std::uint64_t guard_events = 0;
    auto step_until_rejected = [&](World& x) {
      for (int k = 0; k < 200 && x.event_counts().tissue_guard == guard_events; ++k) x.step(1e-3);
    };
    step_until_rejected(w);
    REQUIRE(w.event_counts().tissue_guard == 1);  // one failure: rejected, not yet frozen
    REQUIRE(w.events().tissue_guard.size() == 1);
    CHECK(w.events().tissue_guard[0].action == GuardAction::kRejected);
    const WorldState saved = w.save_state();
    CHECK(saved.tissues[0].guard.failures == 1);
    CHECK_FALSE(saved.tissues[0].guard.frozen);
    auto trace = [](World& x) {
      std::vector<std::pair<std::uint64_t, std::uint64_t>> t;
      for (int k = 0; k < 100; ++k) {
        x.step(1e-3);
        t.emplace_back(x.state_hash(), x.event_counts().tissue_guard);
      }
      return t;
    };
    const auto a = trace(w);
    CHECK(w.save_state().tissues[0].guard.frozen);  // it froze on the way
    REQUIRE(w.restore_state(saved).ok());
    CHECK(w.events().tissue_guard.empty());
    CHECK(trace(w) == a);
    World fresh = test::make_world(def);  // its guard is not built yet: restore builds it
    REQUIRE(fresh.restore_state(saved).ok());
    CHECK(trace(fresh) == a);
  }
}
