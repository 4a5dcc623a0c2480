// StepGuard: the run-time guard around step(). Every step is checked for non-finite values, node
// speeds over a limit, and energy gained beyond the work of the external forces; a failing step is
// rolled back to the last good state and retried, first with more substeps, then with backward
// Euler; if that fails too, the tissue is frozen (held at the last good state with zero velocity)
// and stays frozen until the host calls reset(). Every intervention is reported in the returned
// GuardReport and as a GuardEvent, which scenarios and the session log see.
//
// The guard allocates only in its constructor (copies of the state for rollback are preallocated).
#pragma once

#include <cstdint>
#include <vector>

#include "trocar/step.h"

namespace trocar {

struct StepGuardSettings {
  double max_speed = 20.0;             // m/s; tools move < 1 m/s and tissue snap-through stays well
                                       // below this, so faster nodes mean a blow-up
  double energy_tolerance = 0.05;      // fraction of the step's energy scale gained beyond work in;
                                       // explicit schemes add their own bounded energy oscillation
                                       // (symplectic Euler omega h / 2, Verlet (omega h)^2 / 4)
  double energy_floor = 1e-9;          // J, absolute slack for the energy check
  int retry_substep_factor = 8;        // first retry: substeps x this factor, same integrator
  bool retry_implicit = true;          // second retry: backward Euler
  int freeze_after_failures = 3;       // consecutive failed steps (after retries) before freezing
};

enum class GuardAction : std::uint8_t {
  kNone = 0,            ///< the step passed its checks
  kRetriedSubsteps = 1, ///< rolled back, passed with more substeps
  kRetriedImplicit = 2, ///< rolled back, passed with backward Euler
  kRejected = 3,        ///< rolled back, every retry failed; the last good state is kept
  kFrozen = 4,          ///< repeated failure: the tissue is frozen
};

const char* guard_action_name(GuardAction action);

/// What tripped the check (bit flags).
enum GuardCause : std::uint32_t {
  kGuardOk = 0,
  kGuardNonFinite = 1u << 0,
  kGuardSpeed = 1u << 1,
  kGuardEnergy = 1u << 2,
  kGuardSolver = 1u << 3,  ///< implicit solver did not converge (reported, not by itself a failure)
};

struct GuardReport {
  StepReport step;              // report of the step that was kept; a rejected step adds
                                // kStepGuardRejected, a frozen tissue kStepFrozen to its flags
  GuardAction action = GuardAction::kNone;
  std::uint32_t cause = kGuardOk;  // what failed on the first attempt
  double energy_before = 0.0;   // J
  double energy_after = 0.0;    // J
  double external_work = 0.0;   // J, work of external forces over the kept step
  double max_speed = 0.0;       // m/s after the kept step
  bool frozen = false;
};

/// What a StepGuard carries from one step to the next (World::save_state keeps it). Everything else
/// the guard holds is rebuilt: the rollback copy and the start-of-step forces at the start of every
/// step, omega_max and the explicit limit from the model at construction, events are drained by
/// the caller after every step.
struct StepGuardState {
  bool frozen = false;  // held at the last good state until reset()
  int failures = 0;     // consecutive steps that failed every retry (freeze_after_failures freezes)
};

struct GuardEvent {
  double time = 0.0;            // s, simulated time of the step
  GuardAction action = GuardAction::kNone;
  std::uint32_t cause = kGuardOk;
};

class StepGuard {
 public:
  StepGuard(const TissueModel& model, StepGuardSettings settings = {});

  /// Steps `state` with `settings`, checking and recovering as described above.
  GuardReport step(const TissueModel& model, TissueState& state, const StepInputs& inputs,
                   const StepSettings& settings, StepWorkspace& workspace);

  bool frozen() const { return frozen_; }
  /// Unfreezes (after the host fixed the cause, e.g. released a grasp).
  void reset() { frozen_ = false; failures_ = 0; }
  /// The carried state (for snapshots).
  StepGuardState state() const { return {frozen_, failures_}; }
  /// Sets the carried state and drops undrained events (they belong to steps of another timeline).
  void set_state(const StepGuardState& s) {
    frozen_ = s.frozen;
    failures_ = s.failures < 0 ? 0 : s.failures;
    events_.clear();
  }
  /// Events since the last call to clear_events().
  const std::vector<GuardEvent>& events() const { return events_; }
  void clear_events() { events_.clear(); }

 private:
  bool check(const TissueModel& model, const TissueState& before, const TissueState& after,
             const StepInputs& inputs, const StepSettings& used, const StepReport& rep,
             GuardReport& out) const;

  StepGuardSettings settings_;
  double omega_max_ = 0.0;  // rad/s, power-iteration estimate at rest: scales the explicit tolerance
  double dt_stable_ = 0.0;  // s, explicit stable step at rest (with damping); above it: strict check
  TissueState good_;       // last good state (rollback target)
  std::vector<Vec3> force_before_;  // (n) N, forces at the start of the step (for driver work)
  bool has_kinematic_ = false;      // only driven nodes need force_before_ (one spring pass a step)
  bool frozen_ = false;
  int failures_ = 0;
  std::vector<GuardEvent> events_;
};

}  // namespace trocar
