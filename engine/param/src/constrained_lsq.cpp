// Constrained linear least squares (see trocar/constrained_lsq.h).
//
// Method: a primal active-set method on the KKT conditions of
//   min ||W(Ax - b)||^2  s.t.  Cx = d,  x_i >= 0 (i in S).
// The working set holds the bounded columns currently fixed at zero. Each iteration solves the
// equality-constrained subproblem on the remaining ("free") columns for a step p that stays in
// the null space of C restricted to the free columns (basis from a column-pivoting QR of C_F^T),
// so C x = d is preserved exactly (to round-off) once it holds. If the full step would make a
// bounded column negative, the step is shortened to the first blocking bound and that bound joins
// the working set (Lawson-Hanson). At a subproblem minimum the bound multipliers
//   mu_i = g_i + (C^T lambda)_i,   g = 2 A^T W^2 (A x - b),   C_F^T lambda = -g_F
// are checked; the most negative one leaves the working set. When all are >= 0 the point is a KKT
// point of the convex problem, hence optimal.
//
// A feasible start comes from phase I: the same iteration on  min ||Cx - d||^2  s.t. x_S >= 0
// starting from x = 0 (trivially bound-feasible). A phase I residual above the feasibility
// tolerance means the equalities and bounds have no common point: the result is ok = false with a
// message saying so.
//
// Rank deficiency (redundant conditions, more unknowns than conditions) is handled with complete
// orthogonal decompositions: each step is the minimum-norm step, which keeps the iteration
// deterministic and the answer the minimum-change one.
#include "trocar/constrained_lsq.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace trocar {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Orthonormal basis (n x k) of the null space of M (p x n), computed from a pivoted QR of M^T.
MatrixXd null_space(const MatrixXd& M, double rel_threshold) {
  const Eigen::Index n = M.cols();
  if (M.rows() == 0) return MatrixXd::Identity(n, n);
  Eigen::ColPivHouseholderQR<MatrixXd> qr(M.transpose());
  qr.setThreshold(rel_threshold);
  const Eigen::Index r = qr.rank();
  MatrixXd Q = qr.householderQ();
  return Q.rightCols(n - r);
}

VectorXd min_norm_solve(const MatrixXd& M, const VectorXd& rhs, double rel_threshold) {
  if (M.cols() == 0) return VectorXd();
  if (M.rows() == 0) return VectorXd::Zero(M.cols());
  Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod(M);
  cod.setThreshold(rel_threshold);
  return cod.solve(rhs);
}

struct ActiveSetOutcome {
  bool converged = false;
  int iterations = 0;
};

// Runs the active-set iteration from a point x that satisfies C x = d and x_S >= 0, with
// `fixed[i]` marking the bounded columns held at zero. WA, Wb already carry the row weights.
ActiveSetOutcome active_set(const MatrixXd& WA, const VectorXd& Wb, const MatrixXd& C,
                            const std::vector<char>& bounded, std::vector<char>& fixed,
                            VectorXd& x, double tolerance, int max_iterations) {
  const Eigen::Index n = WA.cols();
  const double rank_thr = std::max(tolerance, 64.0 * std::numeric_limits<double>::epsilon());
  // Multiplier scale: |g| ~ 2 ||WA|| (||WA|| ||x|| + ||Wb||).
  const double a_norm = WA.norm();
  ActiveSetOutcome out;
  std::vector<Eigen::Index> free_idx;
  free_idx.reserve(static_cast<size_t>(n));
  while (out.iterations < max_iterations) {
    ++out.iterations;
    free_idx.clear();
    for (Eigen::Index i = 0; i < n; ++i)
      if (!fixed[static_cast<size_t>(i)]) free_idx.push_back(i);
    const Eigen::Index nf = static_cast<Eigen::Index>(free_idx.size());

    // Subproblem step on the free columns.
    VectorXd p = VectorXd::Zero(n);
    if (nf > 0) {
      MatrixXd WAf(WA.rows(), nf);
      MatrixXd Cf(C.rows(), nf);
      for (Eigen::Index j = 0; j < nf; ++j) {
        WAf.col(j) = WA.col(free_idx[static_cast<size_t>(j)]);
        if (C.rows() > 0) Cf.col(j) = C.col(free_idx[static_cast<size_t>(j)]);
      }
      const VectorXd r = Wb - WA * x;
      VectorXd pf;
      if (C.rows() > 0) {
        const MatrixXd Z = null_space(Cf, rank_thr);
        if (Z.cols() > 0) {
          const VectorXd y = min_norm_solve(WAf * Z, r, rank_thr);
          pf = Z * y;
        } else {
          pf = VectorXd::Zero(nf);
        }
      } else {
        pf = min_norm_solve(WAf, r, rank_thr);
      }
      for (Eigen::Index j = 0; j < nf; ++j) p[free_idx[static_cast<size_t>(j)]] = pf[j];
    }

    const double x_scale = std::max(1.0, x.cwiseAbs().maxCoeff() + p.cwiseAbs().maxCoeff());
    const double step_eps = tolerance * x_scale;
    // Longest feasible fraction of the step.
    double alpha = 1.0;
    Eigen::Index blocking = -1;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!bounded[static_cast<size_t>(i)] || fixed[static_cast<size_t>(i)]) continue;
      if (p[i] < -step_eps && x[i] + p[i] < 0.0) {
        const double a = std::max(0.0, x[i]) / (x[i] - (x[i] + p[i]));
        if (a < alpha) {
          alpha = a;
          blocking = i;
        }
      }
    }
    x += alpha * p;
    if (blocking >= 0) {
      x[blocking] = 0.0;
      fixed[static_cast<size_t>(blocking)] = 1;
      // Round-off may leave other bounded columns marginally negative: fix them too.
      for (Eigen::Index i = 0; i < n; ++i)
        if (bounded[static_cast<size_t>(i)] && !fixed[static_cast<size_t>(i)] && x[i] < 0.0) {
          x[i] = 0.0;
          fixed[static_cast<size_t>(i)] = 1;
        }
      continue;
    }

    // At the subproblem minimum: multipliers of the fixed bounds.
    const VectorXd g = 2.0 * WA.transpose() * (WA * x - Wb);
    VectorXd lambda;
    if (C.rows() > 0 && nf > 0) {
      MatrixXd CfT(nf, C.rows());
      VectorXd gf(nf);
      for (Eigen::Index j = 0; j < nf; ++j) {
        CfT.row(j) = C.col(free_idx[static_cast<size_t>(j)]).transpose();
        gf[j] = g[free_idx[static_cast<size_t>(j)]];
      }
      lambda = min_norm_solve(CfT, -gf, rank_thr);
    } else {
      lambda = VectorXd::Zero(C.rows());
    }
    const double mu_scale =
        2.0 * a_norm * (a_norm * x.cwiseAbs().maxCoeff() + Wb.norm()) + 1e-300;
    const double mu_thr = -std::sqrt(tolerance) * 1e-2 * mu_scale;
    double worst = 0.0;
    Eigen::Index release = -1;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!fixed[static_cast<size_t>(i)]) continue;
      const double mu = g[i] + (C.rows() > 0 ? C.col(i).dot(lambda) : 0.0);
      if (mu < mu_thr && mu < worst) {
        worst = mu;
        release = i;
      }
    }
    if (release < 0) {
      out.converged = true;
      return out;
    }
    fixed[static_cast<size_t>(release)] = 0;
  }
  return out;
}

}  // namespace

ConstrainedLsqResult solve_constrained_lsq(const ConstrainedLsqProblem& problem, double tolerance,
                                           int max_iterations) {
  ConstrainedLsqResult res;
  const Eigen::Index n = problem.A.cols();
  const Eigen::Index m = problem.A.rows();
  const Eigen::Index p = problem.C.rows();
  auto fail = [&](const std::string& msg) {
    res.ok = false;
    res.message = msg;
    if (res.x.size() != n) res.x = VectorXd::Zero(n);
    return res;
  };
  // Shape checks (content of the problem is the caller's; report instead of asserting so a bad
  // mesh cannot crash a host).
  if (problem.b.size() != m) return fail("constrained_lsq: b has wrong size");
  if (problem.weights.size() != 0 && problem.weights.size() != m)
    return fail("constrained_lsq: weights have wrong size");
  if (p > 0 && problem.C.cols() != n) return fail("constrained_lsq: C has wrong column count");
  if (problem.d.size() != p) return fail("constrained_lsq: d has wrong size");
  std::vector<char> bounded(static_cast<size_t>(n), 0);
  for (int i : problem.nonnegative) {
    if (i < 0 || i >= n) return fail("constrained_lsq: nonnegative index out of range");
    bounded[static_cast<size_t>(i)] = 1;
  }
  if (!problem.A.allFinite() || !problem.b.allFinite() || (p > 0 && !problem.C.allFinite()) ||
      !problem.d.allFinite())
    return fail("constrained_lsq: non-finite entries in the problem");
  if (tolerance <= 0.0) tolerance = 1e-12;

  MatrixXd WA = problem.A;
  VectorXd Wb = problem.b;
  if (problem.weights.size() == m) {
    WA = problem.weights.asDiagonal() * problem.A;
    Wb = problem.weights.asDiagonal() * problem.b;
  }
  const MatrixXd C = p > 0 ? problem.C : MatrixXd(0, n);

  VectorXd x = VectorXd::Zero(n);
  std::vector<char> fixed = bounded;  // start: every bounded column at zero
  int total_iterations = 0;
  if (p > 0) {
    // Phase I: a point meeting C x = d with x_S >= 0.
    const MatrixXd none(0, n);
    ActiveSetOutcome ph1 =
        active_set(C, problem.d, none, bounded, fixed, x, tolerance, max_iterations);
    total_iterations += ph1.iterations;
    const double feas = (C * x - problem.d).norm();
    const double feas_scale =
        std::max({1.0, problem.d.norm(), C.norm() * x.cwiseAbs().maxCoeff()});
    if (!ph1.converged)
      return fail("constrained_lsq: feasibility phase did not converge in " +
                  std::to_string(max_iterations) + " iterations");
    if (feas > 1e3 * tolerance * feas_scale) {
      std::ostringstream os;
      os << "constrained_lsq: infeasible: the " << p << " hard conditions"
         << (problem.nonnegative.empty() ? "" : " and the bounds x >= 0")
         << " have no common solution (closest ||Cx - d|| = " << feas << ")";
      res.x = x;
      res.constraint_norm = feas;
      return fail(os.str());
    }
  }
  ActiveSetOutcome ph2 =
      active_set(WA, Wb, C, bounded, fixed, x, tolerance, max_iterations - total_iterations);
  total_iterations += ph2.iterations;
  res.x = x;
  res.iterations = total_iterations;
  res.residual_norm = (WA * x - Wb).norm();
  res.constraint_norm = p > 0 ? (C * x - problem.d).norm() : 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (bounded[static_cast<size_t>(i)] && fixed[static_cast<size_t>(i)])
      res.active_bounds.push_back(static_cast<int>(i));
  if (!ph2.converged) {
    res.ok = false;
    res.message = "constrained_lsq: active set did not converge in " +
                  std::to_string(max_iterations) + " iterations";
    return res;
  }
  res.ok = true;
  res.message = "ok";
  return res;
}

}  // namespace trocar
