// The world steps every tissue through the StepGuard: a tissue stepped above its explicit limit
// is rescued (and the intervention is an event), and a tissue without the guard blows up.
#include <catch2/catch.hpp>

#include <cmath>

#include "trocar/stable_step.h"
#include "world_fixtures.h"

using namespace trocar;

namespace {
// A stiff block whose explicit limit is well below the world's 1 ms step with one substep.
WorldDef stiff_block_world(bool guarded) {
  TissueModel block = test::pinned_block(5, 3, 0.01, 0.0, 2e3, 1e-3);
  WorldDef def;
  TissueDef td = test::tissue_def("block", std::move(block), 1);
  td.guard = guarded;
  def.tissues.push_back(std::move(td));
  return def;
}

double worst_drift(const World& world, TissueId id) {
  const TissueModel& m = world.tissue_model(id);
  const TissueState& s = world.tissue_state(id);
  double d = 0.0;
  for (std::size_t i = 0; i < s.pos.size(); ++i)
    d = std::max(d, std::isfinite(s.pos[i].z) ? std::abs(s.pos[i].z - m.node_rest_pos[i].z) : 1e300);
  return d;
}
}  // namespace

TEST_CASE("world: the guard rescues a tissue stepped above its explicit limit") {
  for (bool guarded : {true, false}) {
    World world = test::make_world(stiff_block_world(guarded));
    const TissueId id = world.find_tissue("block");
    const auto est = estimate_stable_step(world.tissue_model(id), world.tissue_state(id), {},
                                          Integrator::kSymplecticEuler, StableStepMethod::kPowerIteration);
    REQUIRE(est.dt_max < 1e-3 / 2.0);  // the world's 1 ms step is more than twice the limit
    std::uint64_t guard_events = 0;
    for (int i = 0; i < 300; ++i) {
      world.step(1e-3);
      guard_events += world.events().tissue_guard.size();
    }
    INFO((guarded ? "guarded" : "unguarded"));
    if (guarded) {
      CHECK(guard_events > 0);
      CHECK(world.event_counts().tissue_guard == guard_events);
      CHECK(worst_drift(world, id) < 0.01);  // sags under gravity, stays physical
    } else {
      CHECK(guard_events == 0);
      CHECK(worst_drift(world, id) > 1.0);  // the same scene explodes without the guard
    }
  }
}
