// Tests of solve_constrained_lsq() (trocar/constrained_lsq.h) against small problems whose
// solutions are known in closed form, against brute-force enumeration of active sets, and by
// checking the KKT conditions of the returned point.
#include <catch2/catch.hpp>

#include <random>

#include "trocar/constrained_lsq.h"

using trocar::ConstrainedLsqProblem;
using trocar::solve_constrained_lsq;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// KKT check: g + C^T lambda - sum_{i active} mu_i e_i = 0, mu >= 0, x_S >= 0, Cx = d.
// Returns the stationarity residual relative to |g| scale and the most negative multiplier.
struct KktCheck {
  double stationarity = 0.0;
  double min_mu = 0.0;
  double min_bounded_x = 0.0;
  double constraint = 0.0;
};

KktCheck check_kkt(const ConstrainedLsqProblem& pr, const VectorXd& x) {
  const Eigen::Index n = pr.A.cols();
  VectorXd w = pr.weights.size() ? pr.weights : VectorXd::Ones(pr.A.rows());
  const VectorXd g = 2.0 * pr.A.transpose() * w.cwiseAbs2().asDiagonal() * (pr.A * x - pr.b);
  std::vector<int> active;
  for (int i : pr.nonnegative)
    if (std::abs(x[i]) < 1e-12) active.push_back(i);
  const Eigen::Index p = pr.C.rows();
  MatrixXd M(n, p + static_cast<Eigen::Index>(active.size()));
  if (p > 0) M.leftCols(p) = pr.C.transpose();
  for (size_t j = 0; j < active.size(); ++j) {
    M.col(p + static_cast<Eigen::Index>(j)).setZero();
    M(active[j], p + static_cast<Eigen::Index>(j)) = -1.0;
  }
  KktCheck k;
  VectorXd mult = M.cols() ? VectorXd(M.completeOrthogonalDecomposition().solve(-g))
                           : VectorXd(VectorXd::Zero(0));
  const VectorXd resid = g + (M.cols() ? VectorXd(M * mult) : VectorXd(VectorXd::Zero(n)));
  const double scale = std::max(1.0, g.cwiseAbs().maxCoeff() + pr.A.norm() * pr.b.norm());
  k.stationarity = resid.cwiseAbs().maxCoeff() / scale;
  k.min_mu = 0.0;
  for (size_t j = 0; j < active.size(); ++j)
    k.min_mu = std::min(k.min_mu, mult[p + static_cast<Eigen::Index>(j)] / scale);
  k.min_bounded_x = 0.0;
  for (int i : pr.nonnegative) k.min_bounded_x = std::min(k.min_bounded_x, x[i]);
  k.constraint = p > 0 ? (pr.C * x - pr.d).norm() : 0.0;
  return k;
}

double objective(const ConstrainedLsqProblem& pr, const VectorXd& x) {
  VectorXd w = pr.weights.size() ? pr.weights : VectorXd::Ones(pr.A.rows());
  return (w.asDiagonal() * (pr.A * x - pr.b)).squaredNorm();
}

// Brute force: every subset of bounds fixed at zero, equality-constrained LS via KKT, keep the
// best feasible one.
double brute_force_best(const ConstrainedLsqProblem& pr) {
  const Eigen::Index n = pr.A.cols();
  const int nb = static_cast<int>(pr.nonnegative.size());
  double best = std::numeric_limits<double>::infinity();
  VectorXd w = pr.weights.size() ? pr.weights : VectorXd::Ones(pr.A.rows());
  const MatrixXd WA = w.asDiagonal() * pr.A;
  const VectorXd Wb = w.asDiagonal() * pr.b;
  for (int mask = 0; mask < (1 << nb); ++mask) {
    std::vector<int> fixed;
    for (int j = 0; j < nb; ++j)
      if (mask & (1 << j)) fixed.push_back(pr.nonnegative[static_cast<size_t>(j)]);
    const Eigen::Index p = pr.C.rows();
    const Eigen::Index nc = p + static_cast<Eigen::Index>(fixed.size());
    MatrixXd K = MatrixXd::Zero(n + nc, n + nc);
    VectorXd rhs = VectorXd::Zero(n + nc);
    K.topLeftCorner(n, n) = WA.transpose() * WA;
    rhs.head(n) = WA.transpose() * Wb;
    if (p > 0) {
      K.block(n, 0, p, n) = pr.C;
      K.block(0, n, n, p) = pr.C.transpose();
      rhs.segment(n, p) = pr.d;
    }
    for (size_t j = 0; j < fixed.size(); ++j) {
      K(n + p + static_cast<Eigen::Index>(j), fixed[j]) = 1.0;
      K(fixed[j], n + p + static_cast<Eigen::Index>(j)) = 1.0;
    }
    const VectorXd sol = K.completeOrthogonalDecomposition().solve(rhs);
    if ((K * sol - rhs).norm() > 1e-8) continue;  // inconsistent subset
    const VectorXd x = sol.head(n);
    bool feasible = true;
    for (int i : pr.nonnegative)
      if (x[i] < -1e-10) feasible = false;
    if (feasible) best = std::min(best, objective(pr, x));
  }
  return best;
}

}  // namespace

TEST_CASE("constrained_lsq: unconstrained problem equals the normal-equation solution",
          "[thesis][lsq]") {
  ConstrainedLsqProblem pr;
  pr.A = MatrixXd(4, 2);
  pr.A << 1, 0, 1, 1, 1, 2, 1, 3;
  pr.b = VectorXd(4);
  pr.b << 1, 2, 2, 4;  // line fit: intercept 0.9... slope 0.9... from normal equations
  const auto r = solve_constrained_lsq(pr);
  REQUIRE(r.ok);
  const VectorXd ref = (pr.A.transpose() * pr.A).ldlt().solve(pr.A.transpose() * pr.b);
  CHECK((r.x - ref).norm() < 1e-12);
  CHECK(r.active_bounds.empty());
  CHECK(r.residual_norm == Approx((pr.A * ref - pr.b).norm()).epsilon(1e-12));
}

TEST_CASE("constrained_lsq: a bound becomes active", "[thesis][lsq]") {
  // min (x0 - 1)^2 + (x1 + 1)^2 + (x0 + x1 - 0.5)^2 with x >= 0.
  // Unconstrained optimum has x1 < 0; with x1 = 0: min (x0-1)^2 + (x0-0.5)^2 -> x0 = 0.75.
  ConstrainedLsqProblem pr;
  pr.A = MatrixXd(3, 2);
  pr.A << 1, 0, 0, 1, 1, 1;
  pr.b = VectorXd(3);
  pr.b << 1, -1, 0.5;
  pr.nonnegative = {0, 1};
  const auto r = solve_constrained_lsq(pr);
  REQUIRE(r.ok);
  CHECK(r.x[0] == Approx(0.75).epsilon(1e-12));
  CHECK(r.x[1] == 0.0);
  REQUIRE(r.active_bounds.size() == 1);
  CHECK(r.active_bounds[0] == 1);
  const auto k = check_kkt(pr, r.x);
  CHECK(k.stationarity < 1e-12);
  CHECK(k.min_mu >= 0.0);
}

TEST_CASE("constrained_lsq: equality plus bounds (projection onto the simplex)", "[thesis][lsq]") {
  // Euclidean projection of v = (1.5, 2, -3) onto {x >= 0, sum x = 1}: x = max(v - 1.25, 0)
  // = (0.25, 0.75, 0).
  ConstrainedLsqProblem pr;
  pr.A = MatrixXd::Identity(3, 3);
  pr.b = VectorXd(3);
  pr.b << 1.5, 2.0, -3.0;
  pr.C = MatrixXd::Ones(1, 3);
  pr.d = VectorXd::Ones(1);
  pr.nonnegative = {0, 1, 2};
  const auto r = solve_constrained_lsq(pr);
  REQUIRE(r.ok);
  CHECK(r.x[0] == Approx(0.25).epsilon(1e-12));
  CHECK(r.x[1] == Approx(0.75).epsilon(1e-12));
  CHECK(r.x[2] == 0.0);
  CHECK(r.constraint_norm < 1e-14);
  const auto k = check_kkt(pr, r.x);
  CHECK(k.stationarity < 1e-12);
  CHECK(k.min_mu >= 0.0);
}

TEST_CASE("constrained_lsq: row weights", "[thesis][lsq]") {
  // min 1^2 (x - 0)^2 + 3^2 (x - 1)^2  ->  x = 9 / 10.
  ConstrainedLsqProblem pr;
  pr.A = MatrixXd::Ones(2, 1);
  pr.b = VectorXd(2);
  pr.b << 0.0, 1.0;
  pr.weights = VectorXd(2);
  pr.weights << 1.0, 3.0;
  const auto r = solve_constrained_lsq(pr);
  REQUIRE(r.ok);
  CHECK(r.x[0] == Approx(0.9).epsilon(1e-13));
}

TEST_CASE("constrained_lsq: equalities are met exactly even when they fight the objective",
          "[thesis][lsq]") {
  // Redundant hard rows (row 3 = row 1 + row 2) must not break the null-space elimination.
  ConstrainedLsqProblem pr;
  pr.A = MatrixXd::Identity(4, 4);
  pr.b = VectorXd::Constant(4, 10.0);
  pr.C = MatrixXd(3, 4);
  pr.C << 1, 1, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1;
  pr.d = VectorXd(3);
  pr.d << 1, 2, 3;
  const auto r = solve_constrained_lsq(pr);
  REQUIRE(r.ok);
  CHECK(r.constraint_norm < 1e-13);
  CHECK(r.x[0] == Approx(0.5).epsilon(1e-12));
  CHECK(r.x[2] == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("constrained_lsq: infeasible problems are reported, not solved", "[thesis][lsq]") {
  SECTION("bounds exclude the equality") {
    ConstrainedLsqProblem pr;
    pr.A = MatrixXd::Identity(2, 2);
    pr.b = VectorXd::Ones(2);
    pr.C = MatrixXd::Ones(1, 2);
    pr.d = VectorXd::Constant(1, -1.0);  // x0 + x1 = -1 with x >= 0: impossible
    pr.nonnegative = {0, 1};
    const auto r = solve_constrained_lsq(pr);
    CHECK_FALSE(r.ok);
    CHECK(r.message.find("infeasible") != std::string::npos);
  }
  SECTION("inconsistent equalities") {
    ConstrainedLsqProblem pr;
    pr.A = MatrixXd::Identity(2, 2);
    pr.b = VectorXd::Ones(2);
    pr.C = MatrixXd(2, 2);
    pr.C << 1, 0, 1, 0;
    pr.d = VectorXd(2);
    pr.d << 1, 2;
    const auto r = solve_constrained_lsq(pr);
    CHECK_FALSE(r.ok);
    CHECK(r.message.find("infeasible") != std::string::npos);
  }
  SECTION("wrong sizes") {
    ConstrainedLsqProblem pr;
    pr.A = MatrixXd::Identity(2, 2);
    pr.b = VectorXd::Ones(3);
    const auto r = solve_constrained_lsq(pr);
    CHECK_FALSE(r.ok);
  }
}

TEST_CASE("constrained_lsq: random problems match brute-force active-set enumeration",
          "[thesis][lsq]") {
  std::mt19937 rng(12345);
  std::normal_distribution<double> nd(0.0, 1.0);
  int with_active = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 6;
    const int m = 4 + trial % 5;  // under- and over-determined A
    const int p = trial % 3;      // 0, 1 or 2 equality rows
    ConstrainedLsqProblem pr;
    pr.A = MatrixXd::NullaryExpr(m, n, [&] { return nd(rng); });
    pr.b = VectorXd::NullaryExpr(m, [&] { return nd(rng); });
    pr.weights = VectorXd::NullaryExpr(m, [&] { return 0.5 + std::abs(nd(rng)); });
    // equalities with a known non-negative point so the problem is feasible
    pr.C = MatrixXd::NullaryExpr(p, n, [&] { return nd(rng); });
    const VectorXd x_feas = VectorXd::NullaryExpr(n, [&] { return std::abs(nd(rng)); });
    pr.d = pr.C * x_feas;
    pr.nonnegative = {0, 1, 2, 3, 5};  // column 4 free
    const auto r = solve_constrained_lsq(pr);
    INFO("trial " << trial << ": " << r.message);
    REQUIRE(r.ok);
    const auto k = check_kkt(pr, r.x);
    CHECK(k.stationarity < 1e-9);
    CHECK(k.min_mu > -1e-9);
    CHECK(k.min_bounded_x >= 0.0);
    CHECK(k.constraint < 1e-10);
    const double best = brute_force_best(pr);
    CHECK(objective(pr, r.x) <= best * (1.0 + 1e-9) + 1e-12);
    if (!r.active_bounds.empty()) ++with_active;
  }
  CHECK(with_active > 10);  // the set exercises the bound logic, not only interior optima
}
