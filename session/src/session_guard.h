// GuardWatch: tells a simulation fault from a trainee's mistake. The step guard (docs/stability.md)
// may retry or reject a step now and then; when it fires on every step for a stretch, or freezes a
// tissue, the scene itself is broken (e.g. an absurd gravity), and the session must be aborted as a
// simulation fault instead of being scored as the trainee's failure.
#pragma once

#include <cstdint>
#include <string>

#include "trocar/world.h"

namespace trocar::session {

class GuardWatch {
 public:
  /// Consecutive steps with a guard intervention that count as persistent.
  static constexpr int kPersistentSteps = 100;

  /// Call after every world.step(); returns "" or the abort reason ("simulation fault: ...").
  std::string after_step(const World& world, const WorldStepReport& rep) {
    const auto guard = world.events().tissue_guard;
    const bool fired = !guard.empty() || (rep.flags & (kStepGuardRejected | kStepFrozen)) != 0;
    consecutive_ = fired ? consecutive_ + 1 : 0;
    if (!guard.empty()) {
      last_tissue_ = world.name(guard.back().tissue);
      last_action_ = guard_action_name(guard.back().action);
      last_cause_ = guard.back().cause;
    }
    if (rep.flags & kStepFrozen)
      return "simulation fault: the step guard froze tissue '" + last_tissue_ +
             "' after repeated failed steps (" + cause_text() + "); the scene is numerically broken, "
             "the session is not scored";
    if (consecutive_ >= kPersistentSteps)
      return "simulation fault: the step guard intervened on " + std::to_string(consecutive_) +
             " consecutive steps (tissue '" + last_tissue_ + "', " + last_action_ + ", " + cause_text() +
             "); the scene is numerically broken (check gravity, stiffness and dt), the session is not scored";
    return {};
  }

 private:
  std::string cause_text() const {
    std::string s;
    auto add = [&s](const char* t) { s += (s.empty() ? "" : "+") + std::string(t); };
    if (last_cause_ & kGuardNonFinite) add("non-finite state");
    if (last_cause_ & kGuardSpeed) add("node speed over the limit");
    if (last_cause_ & kGuardEnergy) add("energy gain");
    if (last_cause_ & kGuardSolver) add("solver did not converge");
    return s.empty() ? "unknown cause" : s;
  }
  int consecutive_ = 0;
  std::string last_tissue_ = "?";
  std::string last_action_ = "?";
  std::uint32_t last_cause_ = 0;
};

}  // namespace trocar::session
