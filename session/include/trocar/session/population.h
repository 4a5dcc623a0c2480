// Scripted trainee populations: stochastic trainees of three skill levels drawn from a scenario's
// expert trajectory (`--device scripted:expert|intermediate|novice --seed N`), for benchmarks
// from an expert cohort (`trocar proficiency`) and validity evidence (`trocar report --validity`).
//
// The model (docs/metrics.md §11 gives the table and the reasoning): a trainee is a set of traits
// drawn once per (skill, seed): time scale, path deviation, detours, tremor amplitude and
// frequency, grasp-miss probability, retraction overshoot, probability and depth of pressing into
// the tissue under the target, hesitation. An attempt (seed, attempt) draws one performance from
// those traits: per-key timing and position noise, the misses, presses and pauses that happen.
// The same seed with another attempt is the same trainee again (test-retest); another seed is
// another trainee. Random numbers come from std::mt19937_64 with a hand-written Box-Muller, so the
// same seed gives the same trainee on every platform.
//
// The template is the scenario trajectory named "expert" (else the first): its first closed-jaw
// key is the grasp, the closed keys after it the retraction, the key where the jaws open again
// the release. "Down" (presses) is -z, the world's vertical.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "trocar/haptics/scripted_device.h"
#include "trocar/lua/scenario.h"
#include "trocar/result.h"

namespace trocar::session {

enum class Skill { Expert, Intermediate, Novice };

std::optional<Skill> skill_from_name(std::string_view name);
const char* skill_name(Skill s);

/// Group parameters: the mean of each trait in one skill group (units in the field comments).
struct SkillParams {
  double time_scale;      // 1, duration of every movement relative to the template
  double path_sd;         // m, SD of the position error at each free keyframe (per axis)
  double detour_prob;     // 1, probability of a detour between two keyframes more than 1 cm apart
  double detour_sd;       // m, SD of the detour's lateral offset
  double tremor_amp;      // m, amplitude of the tremor (per axis, random phase)
  double tremor_hz;       // Hz, tremor frequency (physiological tremor 8-12 Hz)
  double grasp_sd;        // m, SD of the grasp point error (per axis)
  double miss_prob;       // 1, probability that a grasp attempt closes on nothing (repeats)
  double overshoot;       // 1, retraction excursion beyond the template, fraction of its length
  double press_prob;      // 1, probability of pressing into the tissue below before the grasp
  double press_depth;     // m, depth of that press below the grasp point's height above the wall
  double hesitation;      // s, mean pause at each phase boundary (exponential)
  double trait_sd;        // 1, log-normal spread of each trainee's traits around the group mean
};
const SkillParams& skill_params(Skill s);

/// One trainee's traits (drawn from the group parameters by seed).
struct Trainee {
  Skill skill = Skill::Expert;
  std::uint64_t seed = 0;
  SkillParams traits{};
};
Trainee draw_trainee(Skill skill, std::uint64_t seed);

/// One attempt of a trainee on the template: device keyframes (times strictly increasing).
Result<std::vector<haptics::Keyframe>> synthesize_attempt(const Trainee& trainee, const lua::TrajectoryDef& tmpl,
                                                          int attempt);

/// The template trajectory of a scenario: the one named "expert", else the first; null if none.
const lua::TrajectoryDef* population_template(const lua::Scenario& s);

}  // namespace trocar::session
