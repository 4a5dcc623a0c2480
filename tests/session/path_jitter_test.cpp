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
#include "trocar/session/session.h"

using namespace trocar;

namespace {

constexpr double kJawOpen = 0.5236;  // rad, the session's keyframe angle for open jaws

/// The scripted expert read at now + shift (s), optionally with the tip rounded to float32 and
/// offset by a deterministic wobble of amplitude `wobble` (m) that changes every read.
class PerturbedDevice final : public haptics::Device {
 public:
  PerturbedDevice(std::vector<haptics::Keyframe> keys, double shift, bool float32, double wobble)
      : inner_(std::move(keys), "perturbed"), shift_(shift), float32_(float32), wobble_(wobble) {}
  const char* name() const override { return "perturbed"; }
  haptics::DeviceLimits limits() const override {
    haptics::DeviceLimits l;  // a scripted hand: no force limit worth clamping to (as the session)
    l.max_force = 100.0;
    l.max_force_rate = 1e6;
    return l;
  }
  haptics::DeviceStatus read(double now, haptics::DeviceInput* out) override {
    const haptics::DeviceStatus s = inner_.read(now + shift_, out);
    if (float32_)
      for (int k = 0; k < 3; ++k)
        out->position[k] = static_cast<double>(static_cast<float>(out->position[k]));
    ++reads_;
    if (wobble_ > 0.0)
      for (int k = 0; k < 3; ++k)
        out->position[k] += wobble_ * std::sin(1.7 * static_cast<double>(reads_) + 2.1 * k);
    return s;
  }
  haptics::DeviceStatus write(const haptics::DeviceOutput& o) override { return inner_.write(o); }

 private:
  haptics::ScriptedDevice inner_;
  double shift_;
  bool float32_;
  double wobble_;
  long reads_ = 0;
};

std::vector<haptics::Keyframe> expert_keys(const lua::Scenario& s) {
  const lua::TrajectoryDef* t = s.find_trajectory("expert");
  REQUIRE(t != nullptr);
  std::vector<haptics::Keyframe> keys;
  for (const lua::TrajectoryKey& tk : t->keys) {  // as the session turns Lua keys into keyframes
    haptics::Keyframe k;
    k.t = tk.t;
    k.position = tk.tip;
    k.jaw_angle = tk.jaw_closed ? 0.0 : kJawOpen;
    k.buttons = tk.jaw_closed ? haptics::kButtonJawClose : 0u;
    keys.push_back(k);
  }
  return keys;
}

struct Run {
  std::string outcome;
  int tears = 0;               // strain-over-limit events of the peritoneum
  double max_strain = 0.0;     // largest spring strain of the peritoneum over the run
  double max_strain_t = 0.0;   // s, when
  double first_tear_t = -1.0;  // s
  bool all_steps = false;
};

Run run(std::vector<haptics::Keyframe> keys, double shift, bool float32, double wobble = 0.0) {
  lua::LoadResult r = drill_test::load_drill();
  Run out;
  session::SessionOptions o;
  o.db_path = "none";
  o.progress_interval = 0;
  o.print = [](const std::string&) {};
  o.end_after = keys.back().t + 2.0;
  o.make_device = [keys, shift, float32, wobble]() {
    return std::make_unique<PerturbedDevice>(keys, shift, float32, wobble);
  };
  o.on_step = [&out](const World& w, const lua::ProcedureRunner&) {
    const TissueId sheet = w.find_tissue("peritoneum");
    if (w.max_strain(sheet) > out.max_strain) {
      out.max_strain = w.max_strain(sheet);
      out.max_strain_t = w.time();
    }
    for (const TearEvent& e : w.events().tear)
      if (e.tissue == sheet) {
        if (out.tears++ == 0) out.first_tear_t = e.time;
      }
    return true;
  };
  auto res = session::run_session(*r.scenario, o);
  if (!res.ok()) FAIL(res.error().message());
  out.outcome = res->outcome;
  out.all_steps = res->steps.size() == 5;
  for (const auto& s : res->steps) out.all_steps = out.all_steps && s.completed;
  return out;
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
    const Run x = run(keys, c.shift, c.float32);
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
  const Run x = run(keys, 0.0, false);
  INFO("outcome " << x.outcome << ", " << x.tears << " tear events, max strain " << x.max_strain);
  CHECK(x.tears > 0);
  CHECK(x.outcome == "failed");
  CHECK(x.max_strain > 0.4);
}

// The sweep behind the before/after numbers in docs/performance.md (hidden: about 25 s; run with
// test_drill "[.sweep]" -s). It prints one line per perturbation and asserts nothing.
TEST_CASE("drill jitter: sweep of path perturbations (prints a table)", "[.sweep]") {
  const std::vector<haptics::Keyframe> keys = expert_keys(*drill_test::load_drill().scenario);
  std::vector<std::tuple<double, bool, double>> cases;  // shift (s), float32, wobble (m)
  for (double ms : {-0.5, -0.4, -0.3, -0.2, -0.15, -0.1, -0.05, -0.02, 0.0, 0.02, 0.05, 0.1, 0.15,
                    0.2, 0.3, 0.4, 0.5})
    cases.emplace_back(ms * 1e-3, false, 0.0);
  cases.emplace_back(0.0, true, 0.0);
  for (double a : {1e-9, 1e-8, 1e-7, 1e-6}) cases.emplace_back(0.0, false, a);
  for (const auto& [shift, f32, wobble] : cases) {
    const Run x = run(keys, shift, f32, wobble);
    std::printf(
        "shift %+.2f ms  float32 %d  wobble %.0e m: %-9s tears %d (first %.3f s)  max strain %.3f "
        "at %.3f s\n",
        shift * 1e3, f32 ? 1 : 0, wobble, x.outcome.c_str(), x.tears, x.first_tear_t, x.max_strain,
        x.max_strain_t);
  }
}
