// A scripted trajectory perturbed the way a realtime run or a replay perturbs it, and a session
// run on it that reports what happened to one tissue. Used by the drill's jitter tests and by
// `trocar bench drill-jitter` (the sweep behind docs/performance.md's numbers).
//
// Perturbations: the trajectory read `shift` s early (< 0) or late (> 0), its tip rounded to
// float32 (as the session store keeps it), and a deterministic wobble of amplitude `wobble` m that
// changes on every read (sin(1.7 n + 2.1 k) on axis k at read n).
#pragma once

#include <string>
#include <vector>

#include "trocar/haptics/scripted_device.h"
#include "trocar/lua/scenario.h"
#include "trocar/result.h"

namespace trocar::session {

/// The keyframes a session plays for a trajectory given as Lua keys (not CSV): jaw angle 0 when
/// closed and 0.5236 rad (30 degrees) when open, the jaw-close button with a closed key.
std::vector<haptics::Keyframe> trajectory_keyframes(const lua::TrajectoryDef& trajectory);

struct PathPerturbation {
  double shift = 0.0;    // s, read the path this much later (> 0) or earlier
  bool float32 = false;  // round the tip to float32
  double wobble = 0.0;   // m, amplitude of the per-read wobble
};

/// What happened to the watched tissue in a perturbed run.
struct PerturbedRun {
  std::string outcome;         // the session's outcome
  bool all_steps = false;      // every procedure step completed
  int tears = 0;               // tear events of the tissue
  double first_tear_t = -1.0;  // s, -1 = none
  double max_strain = 0.0;     // largest spring strain of the tissue over the run
  double max_strain_t = 0.0;   // s, when
};

/// Runs `scenario` (not stored) with `keys` perturbed by `p` driving its first instrument, until
/// 2 s after the last key, watching tissue `tissue`. Errors: the session could not start.
Result<PerturbedRun> run_perturbed(lua::Scenario& scenario, const std::vector<haptics::Keyframe>& keys,
                                   const PathPerturbation& p, const std::string& tissue);

}  // namespace trocar::session
