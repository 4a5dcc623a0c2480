// The flap-retraction reference scene: builds, stays at rest, the grasper can lift the free edge
// and expose the target; step-time statistics are printed (no timing assertion).
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <vector>

#include "flap_scene.h"
#include "world_fixtures.h"

using namespace trocar;

TEST_CASE("flap scene builds and rests") {
  Result<WorldDef> def = build_flap_retraction_scene();
  if (!def.ok()) FAIL(def.error().message());
  World world = test::make_world(std::move(def.value()));
  const TissueId wall = world.find_tissue(flap_scene::kWall);
  const TissueId sheet = world.find_tissue(flap_scene::kSheet);
  REQUIRE(world.is_valid(wall));
  REQUIRE(world.is_valid(sheet));
  const RegionId target = world.find_region(flap_scene::kTarget);
  REQUIRE(world.region_nodes(target).size() == 6);
  // the flap covers the target at rest
  CHECK(world.region_exposed_fraction(target) == Approx(0.0));
  for (int i = 0; i < 500; ++i) {
    const WorldStepReport r = world.step(1e-3);
    REQUIRE(r.flags == kStepOk);
  }
  // the wall sags a little under gravity, the sheet hardly moves
  const TissueState& s = world.tissue_state(sheet);
  const TissueModel& m = world.tissue_model(sheet);
  double max_move = 0.0;
  for (std::size_t i = 0; i < s.pos.size(); ++i) max_move = std::max(max_move, norm(s.pos[i] - m.node_rest_pos[i]));
  INFO("sheet max displacement " << max_move);
  CHECK(max_move < 0.003);
  CHECK(world.event_counts().contact_begin == 0);
}

namespace {

// Wall time and this thread's CPU time per step: on a shared machine the wall-clock tail is the
// scheduler's, the CPU time is the step's own cost.
double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
}

struct Timer {
  std::vector<double> wall_us, cpu_us;
  template <typename F>
  void time(F&& f) {
    const double c0 = thread_cpu_us();
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const auto t1 = std::chrono::steady_clock::now();
    cpu_us.push_back(thread_cpu_us() - c0);
    wall_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  static double quantile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
  }
};

// moves the tip towards `goal` at `speed` (m/s) for `steps` 1 ms steps
void drive(World& w, InstrumentId id, const Vec3& goal, double speed, bool closed, double roll,
           int steps, Timer& timer) {
  for (int i = 0; i < steps; ++i) {
    const Vec3 now = w.instrument_pose(id).tip;
    const Vec3 d = goal - now;
    const double n = norm(d);
    const double stepl = speed * 1e-3;
    const Vec3 next = n > stepl ? now + d * (stepl / n) : goal;
    w.set_instrument_input(id, w.input_for_tip(id, next, roll, closed));
    timer.time([&] { REQUIRE(w.step(1e-3).flags == kStepOk); });
  }
}

}  // namespace

TEST_CASE("flap scene: grasp the free edge, retract, expose the target, release") {
  Result<WorldDef> def = build_flap_retraction_scene();
  REQUIRE(def.ok());
  World world = test::make_world(std::move(def.value()));
  const InstrumentId grasper = world.find_instrument(flap_scene::kGrasper);
  const RegionId target = world.find_region(flap_scene::kTarget);
  const RegionId edge = world.find_region(flap_scene::kFlapEdge);
  const TissueId sheet = world.find_tissue(flap_scene::kSheet);
  const double roll = 1.5707963267948966;  // jaws open in the vertical plane through the shaft
  Timer timer;
  drive(world, grasper, world.instrument_tip(grasper), 0.0, false, roll, 100, timer);
  // approach the middle of the free edge with open jaws
  drive(world, grasper, Vec3{0.0, 0.016, 0.002}, 0.1, false, roll, 600, timer);
  CHECK(world.tip_distance_to_region(grasper, edge) < 0.01);
  CHECK(world.region_exposed_fraction(target) < 0.2);
  drive(world, grasper, world.instrument_tip(grasper), 0.0, true, roll, 50, timer);
  REQUIRE(world.event_counts(grasper).grasp == 1);
  const int grasped = world.grasped_count(grasper);
  CHECK(grasped >= 2);
  // the jaws took the flap, not the wall under it (they took the wall while the grasp counted a
  // node as between the jaws by its sample radius, 4 mm on the 1 cm wall: the flap stayed down
  // and the wall's lifted top exposed the target)
  for (const GraspedNode& gn : world.grasped_nodes(grasper)) CHECK(gn.tissue == sheet);
  // retract: lift and fold the edge back over the hinge (the path of the drill's expert)
  drive(world, grasper, Vec3{0.0, -0.01, 0.045}, 0.05, true, roll, 1000, timer);
  drive(world, grasper, Vec3{0.0, -0.07, 0.012}, 0.05, true, roll, 1400, timer);
  drive(world, grasper, world.instrument_tip(grasper), 0.0, true, roll, 500, timer);  // hold
  const double exposed = world.region_exposed_fraction(target);
  INFO("exposed " << exposed << " grasped " << grasped << " max strain " << world.max_strain(sheet));
  CHECK(exposed > 0.8);
  CHECK(world.grasped_count(grasper) == grasped);
  // release
  drive(world, grasper, world.instrument_tip(grasper), 0.0, false, roll, 200, timer);
  CHECK(world.event_counts(grasper).release == 1);
  CHECK(world.grasped_count(grasper) == 0);

  std::printf("flap scene: %zu steps of 1 ms; step CPU time median %.1f us, p99 %.1f us, max %.1f us; "
              "wall median %.1f us, p99 %.1f us\n",
              timer.cpu_us.size(), Timer::quantile(timer.cpu_us, 0.5), Timer::quantile(timer.cpu_us, 0.99),
              Timer::quantile(timer.cpu_us, 1.0), Timer::quantile(timer.wall_us, 0.5),
              Timer::quantile(timer.wall_us, 0.99));
}
