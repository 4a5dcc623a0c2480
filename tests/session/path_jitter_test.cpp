// The expert's tool path, perturbed the way a realtime run or a replay perturbs it (sampled 0.1 ms
// early or late, rounded to float32 as the session store keeps it), must not tear the flap.
// Before the contact stiffness of light explicit nodes was held to their sub-step (contact.cpp,
// cap_contact_stiffness), the held contact spring threw a 12.5 mg sheet node through the jaws and
// back: the +0.1 ms path tore the peritoneum at 4.94 s and the -0.1 ms path at 5.03 s (strain
// 0.96-1.06 against the 0.4 limit), while the unperturbed run peaked at 0.29. Now every version
// peaks at about 0.064, at the release. The control drives the same path but pulls the flap 3 cm
// past the expert's hold point: that stretches the sheet over the limit with no tool contact, so
// the tear event still fires for a real over-stretch.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <catch2/catch.hpp>

#include "drill_test_util.h"
#include "trocar/haptics/scripted_device.h"
#include "trocar/session/path_perturbation.h"

using namespace trocar;

namespace {

std::vector<haptics::Keyframe> expert_keys(const lua::Scenario& s) {
  const lua::TrajectoryDef* t = s.find_trajectory("expert");
  REQUIRE(t != nullptr);
  return session::trajectory_keyframes(*t);
}

session::PerturbedRun run(const std::vector<haptics::Keyframe>& keys, double shift, bool float32) {
  lua::LoadResult r = drill_test::load_drill();
  auto res = session::run_perturbed(*r.scenario, keys, {shift, float32, 0.0}, "peritoneum");
  if (!res.ok()) FAIL(res.error().message());
  return res.value();
}

}  // namespace

TEST_CASE("drill jitter: the expert's path 0.1 ms early, late or in float32 does not tear the flap",
          "[drill][jitter]") {
  const std::vector<haptics::Keyframe> keys = expert_keys(*drill_test::load_drill().scenario);
  struct Case {
    const char* what;
    double shift;  // s
    bool float32;
  };
  for (const Case& c : {Case{"0.1 ms late", 1e-4, false}, Case{"0.1 ms early", -1e-4, false},
                        Case{"float32 tip", 0.0, true}}) {
    const session::PerturbedRun x = run(keys, c.shift, c.float32);
    INFO(c.what << ": outcome " << x.outcome << ", " << x.tears << " tear events, max strain "
                << x.max_strain);
    CHECK(x.tears == 0);
    CHECK(x.outcome == "completed");
    CHECK(x.all_steps);
    // far from the 0.4 tear strain: half of it (the runs peak near 0.064 at the release)
    CHECK(x.max_strain < 0.2);
  }
}

TEST_CASE("drill jitter: control: pulling the flap 3 cm past the expert's hold point tears it",
          "[drill][jitter]") {
  std::vector<haptics::Keyframe> keys = expert_keys(*drill_test::load_drill().scenario);
  int moved = 0;
  for (haptics::Keyframe& k : keys)
    if (k.t >= 5.4 && k.t <= 9.9) {  // the two hold keys at y = -0.07 m
      k.position.y = -0.10;
      ++moved;
    }
  REQUIRE(moved == 2);
  const session::PerturbedRun x = run(keys, 0.0, false);
  INFO("outcome " << x.outcome << ", " << x.tears << " tear events, max strain " << x.max_strain);
  CHECK(x.tears > 0);
  CHECK(x.outcome == "failed");
  CHECK(x.max_strain > 0.4);
}
