// Shared runner of the MSD stress cases: steps a model (optionally through the StepGuard), lets a
// driver move kinematic nodes or apply forces each step, and measures the pass criteria.
#pragma once

#include <functional>
#include <string>

#include "trocar/bench/stress.h"
#include "trocar/step.h"
#include "trocar/step_guard.h"

namespace trocar::bench {

struct StressSpec {
  std::string case_name;
  TissueModel model;
  TissueState state;           // initial state (defaults to the rest state if empty)
  StepSettings settings;
  StepInputs inputs;           // gravity etc.; attachments must outlive the run
  long steps = 1000;
  bool guarded = true;
  StepGuardSettings guard;
  double displacement_bound = 1.0;  // m
  double energy_tolerance = 1e-6;   // J, slack on top of E(0) + work in
  std::string integrator_label;     // default: integrator_name(settings.integrator)
  /// Called before each step with the step index; may set kinematic velocities or forces.
  std::function<void(long, const TissueModel&, TissueState&)> drive;
  /// Extra acceptance (e.g. "the guard must have intervened"); empty = none.
  std::function<bool(const StressRow&)> extra_check;
  bool expect_freeze = false;       // the case is about the guard freezing the tissue
  std::string note;
};

StressRow run_stress(StressSpec spec);

/// A cubic lattice with uniform constants (k in N/m, m in kg, node damping in N*s/m).
TissueModel stress_lattice(int nx, int ny, int nz, double spacing, double k, double m,
                           double node_damping = 0.0, double spring_damping = 0.0);

}  // namespace trocar::bench
