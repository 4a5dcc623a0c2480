// Stable-step estimates: how large a time step each integrator can take on a tissue.
//
// For the undamped linearised system M a = -K x, explicit symplectic Euler and velocity Verlet are
// stable for dt < 2 / omega_max with omega_max^2 the largest eigenvalue of M^-1 K. K here includes
// every spring's material and geometric (preload) stiffness at the current configuration, plus
// attachment and contact springs from the inputs. Two estimates:
//  - Gershgorin: omega_max^2 <= max_i (1/m_i) sum_j ||K_ij||_inf, cheap and always an upper bound
//    (so the step it gives is always safe, sometimes by a factor of 2-3 too small);
//  - power iteration on M^-1 K: a close estimate from below (multiply by a safety factor).
// Damping evaluated explicitly has a limit of its own: for one mode x'' + c x' + w^2 x = 0 the
// symplectic Euler step matrix has determinant 1 - h c and trace 2 - h c - h^2 w^2, so (Jury)
// it is stable iff h c < 2 and w^2 h^2 + 2 c h < 4, i.e. h < (sqrt(c^2 + 4 w^2) - c) / w^2. We use
// that with c the Gershgorin bound of M^-1 C (node, axial and attachment damping) for symplectic
// Euler and velocity Verlet.
// The printed forward Euler (2.7)-(2.8) is stable only with damping: per mode it needs
// dt < c / omega^2 (c the damping rate) and 4 - 2 c dt + omega^2 dt^2 > 0; without damping its
// limit is zero. Backward Euler is unconditionally stable (infinite limit).
#pragma once

#include "trocar/step.h"

namespace trocar {

enum class StableStepMethod { kGershgorin, kPowerIteration };

struct StableStepEstimate {
  double omega_max = 0.0;   // rad/s, largest natural frequency estimate
  double damping_rate = 0.0;  // 1/s, Gershgorin bound of M^-1 C
  double dt_max = 0.0;      // s, stable step for the integrator (inf when unconditional)
  int iterations = 0;       // power iterations used (0 for Gershgorin)
};

/// Estimates omega_max at `state` and the stable step of `integrator`. Free nodes only.
StableStepEstimate estimate_stable_step(const TissueModel& model, const TissueState& state,
                                        const StepInputs& inputs, Integrator integrator,
                                        StableStepMethod method = StableStepMethod::kGershgorin);

}  // namespace trocar
