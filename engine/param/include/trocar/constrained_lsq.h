// Constrained linear least squares, the solver behind the dissertation's Ch. 6-7 parameterization:
//
//   minimise   || W (A x - b) ||^2
//   subject to C x = d          (hard constraints, met to round-off: rest equilibrium, stiffness)
//              x_i >= 0  for i in `nonnegative`   (Hooke constants)
//
// Solved by an active-set method on the KKT system (equalities eliminated by a QR null-space basis,
// bounds by Lawson-Hanson style active-set iterations). Dense; sized for one node's or one mesh
// patch's unknowns up to a few thousand columns.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace trocar {

struct ConstrainedLsqProblem {
  Eigen::MatrixXd A;             // (m x n) soft conditions
  Eigen::VectorXd b;             // (m)
  Eigen::VectorXd weights;       // (m) row weights W (empty = all ones)
  Eigen::MatrixXd C;             // (p x n) hard conditions (may have 0 rows)
  Eigen::VectorXd d;             // (p)
  std::vector<int> nonnegative;  // column indices bounded below by zero
};

struct ConstrainedLsqResult {
  Eigen::VectorXd x;             // (n)
  bool ok = false;               // false: infeasible constraints or no convergence (see message)
  int iterations = 0;            // active-set iterations
  double residual_norm = 0.0;    // || W (A x - b) ||
  double constraint_norm = 0.0;  // || C x - d ||, expected at round-off level when ok
  std::vector<int> active_bounds;  // bounded columns that ended at exactly zero
  std::string message;
};

ConstrainedLsqResult solve_constrained_lsq(const ConstrainedLsqProblem& problem,
                                           double tolerance = 1e-12, int max_iterations = 1000);

}  // namespace trocar
