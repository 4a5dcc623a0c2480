// The hard-case catalogue of `trocar stress` ([stability]). Each case runs a deliberately hard
// configuration through the engine (with the StepGuard where the case is about recovery) and
// reports, per integrator, what happened against the pass criteria:
//   no NaN or Inf in the final state, total energy never above the energy put in plus the stated
//   tolerance, displacements bounded, and the run ends in a valid (finite, unfrozen or deliberately
//   frozen) state.
// tests/stress runs the same functions and asserts the rows, so the command and the tests
// report the same numbers.
#pragma once

#include <string>
#include <vector>

namespace trocar::bench {

struct StressRow {
  std::string case_name;    // stable name, e.g. "stiff-implicit"
  std::string integrator;   // integrator_name()
  long steps = 0;
  double max_displacement = 0.0;  // m, largest node displacement from rest seen
  double displacement_bound = 0.0;  // m, the case's bound
  double energy_ratio = 0.0;  // max over the run of E(t) / (E(0) + work in + tolerance), <= 1 passes
  bool nan_seen = false;      // a NaN/Inf appeared in some attempted step (caught or not)
  bool recovered = true;      // the final state is valid (finite; guard interventions allowed)
  int guard_interventions = 0;
  double stable_dt = 0.0;     // s, the integrator's stable-step estimate at the start (power
                              // iteration, trocar/stable_step.h); inf = unconditional, 0 = not given
  double dt = 0.0;            // s, the (sub)step the case used
  bool pass = false;
  std::string note;
};

using StressFn = void (*)(std::vector<StressRow>& out);

struct StressCase {
  const char* name;
  const char* description;
  StressFn run;
};

void register_stress_case(const StressCase& c);
const std::vector<StressCase>& stress_cases();  // sorted by name
const StressCase* find_stress_case(const std::string& name);

struct StressCaseRegistration {
  explicit StressCaseRegistration(const StressCase& c) { register_stress_case(c); }
};

}  // namespace trocar::bench
