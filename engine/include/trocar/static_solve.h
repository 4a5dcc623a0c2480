// solve_static(): the equilibrium of a tissue under gravity, external forces and attachments.
// Newton's method on the total potential energy with a backtracking line search; used by
// validation (cantilevers, plates, blocks) and to settle scenes before a session starts.
#pragma once

#include "trocar/step.h"

namespace trocar {

struct StaticSolveSettings {
  int max_iterations = 100;
  double relative_tolerance = 1e-10;  // |free-node force residual| / max(|applied load|, scale)
  LinearSolver linear_solver = LinearSolver::kSparseCholesky;
  bool verbose = false;               // each iteration to the log handler (trocar/diagnostics.h, kDebug)
};

struct StaticSolveReport {
  bool converged = false;
  int iterations = 0;
  double relative_residual = 0.0;   // as defined above
  double residual_norm = 0.0;       // N, 2-norm of the free-node force vector
};

/// Moves `state.pos` of free nodes to equilibrium; velocities are set to zero.
StaticSolveReport solve_static(const TissueModel& model, TissueState& state,
                               const StepInputs& inputs, const StaticSolveSettings& settings = {});

}  // namespace trocar
