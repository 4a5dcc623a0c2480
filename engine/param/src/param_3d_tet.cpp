// Unstructured tetrahedral meshes, Wang (2005) Sec. 7.2: Hooke constants from the isotropy
// conditions, the stiffness condition (7.59) and k >= 0 (7.60), by constrained least squares.
//
// Conditions used (reading of Sec. 7.2.1; docs/thesis-ch6-ch7.md Sec. 2.8 checks it): the 17
// printed homogeneous Fourier conditions (7.32)-(7.40), (7.45)-(7.50), (7.52)-(7.53) (with the
// sign of (7.27) corrected) span the same 14-dimensional space as the degree-2 and degree-4
// spherical harmonics of the spring direction. Equivalently, with w_i = k_i U_i^2,
//     sum_i w_i e_i (x) e_i (x) e_i (x) e_i = (sum_i w_i / 15) sym(delta delta),
// 15 component equations of which one (the full trace) is an identity. We use this tensor form:
// it is exact, has no trigonometry in (alpha, beta) and no pole at alpha = 0.
//
// Per node m (influence volume V_m, target T_m = 12 E V_m):
//   unknowns  x_i = k_i U_i^2 / T_m  (dimensionless) for the springs i incident to m
//   soft      sqrt(mult_c) * sum_i x_i (e_c(e_i) - delta_c / 15) = 0   for the 15 components c,
//             weighted by the component's multiplicity so that the squared residual is the
//             Frobenius norm^2 of the deviation of the 4-tensor (rotation invariant);
//             ridge rows 0.3 * (x_i - 1/n_m) = 0. On a perfect lattice they pick the balanced
//             split among springs the conditions cannot tell apart (antipodal pairs); on a
//             perturbed mesh those springs become nearly indistinguishable and an unregularized
//             node optimum swings between them, so the two ends of a spring disagree. Measured on
//             jittered BCC meshes (docs/thesis-validation.md), 0.3 gave the lowest coupled
//             residual of {2e-3, 0.03, 0.1, 0.3, 1};
//   hard      sum_i x_i = 1                  (7.59)
//   bounds    x_i >= 0                       (7.60; no upper bound M: the text gives none)
// solved by solve_constrained_lsq. Each spring then has two proposals, one from each end; it
// gets their mean, and a symmetric scaling k_ab <- s_a s_b k_ab (Sinkhorn-Knopp) restores the
// stiffness condition at every node while keeping k >= 0. The mean of two disagreeing optima is
// poor, so block Gauss-Seidel sweeps over node stars (refine_sweeps below) then minimise the
// coupled objective (the sum of every node's tensor residual), and a last scaling meets (7.59)
// to ~1e-13. Cost is linear in the node count (small dense problems: ~15 x 15 per node, then
// ~250 x 15 per star and sweep); docs/thesis-validation.md gives timings.
#include <algorithm>
#include <cmath>
#include <string>

#include "param_3d_internal.h"
#include "trocar/constrained_lsq.h"

namespace trocar::param3d {

namespace {

// Row coefficients of one spring direction in the 15 tensor conditions (even in e).
void tensor_row(const Vec3& e, double out[15]) {
  for (int c = 0; c < 15; ++c) {
    const SymComponent& comp = kSymComponents[c];
    out[c] = std::sqrt(comp.multiplicity) * (monomial(comp, e) - comp.delta_sym / 15.0);
  }
}

// Block Gauss-Seidel on the coupled problem. The independent node solves above disagree on the
// springs they share, and their mean is much worse than either end's optimum. Each block here is
// the star of one node m (its incident springs), with everything else fixed:
//   soft  the 15 tensor rows of m and of every neighbour j (each j sees only spring m-j moving),
//         divided by the node's target T so that every node counts the same;
//         the stiffness rows of the neighbours, weight 10 (they are restored exactly at the end);
//         a proximal row 2e-3 * (y_i - y_i_current) that keeps the step unique;
//   hard  the stiffness row of m; bounds y >= 0.
// Unknowns y_i = k_i U_i^2 / T_m. Sweeps stop when the summed squared residual improves by less
// than 2 %, or after 6 sweeps.
void refine_sweeps(TissueModel& model, const NodeSprings& adj, const std::vector<double>& target,
                   TetSolveStats& stats) {
  constexpr double kStiffWeight = 10.0;
  constexpr double kProx = 2e-3;
  constexpr int kMaxSweeps = 6;
  const std::size_t n = model.node_rest_pos.size();
  const std::size_t ns = model.spring_nodes.size();
  // Per-spring tensor row (same from both ends) and w = k U^2.
  std::vector<double> rows(15 * ns);
  std::vector<double> w(ns);
  for (std::size_t s = 0; s < ns; ++s) {
    const auto e = model.spring_nodes[s];
    tensor_row(spring_direction(model, static_cast<std::int32_t>(s), e.a), &rows[15 * s]);
    const double U = model.spring_rest_length[s];
    w[s] = model.spring_stiffness[s] * U * U;
  }
  // Per-node tensor sums and stiffness sums.
  std::vector<double> tsum(15 * n, 0.0), wsum(n, 0.0);
  auto add_spring = [&](std::size_t s, double dw) {
    const auto e = model.spring_nodes[s];
    for (std::int32_t nd : {e.a, e.b}) {
      const auto u = static_cast<std::size_t>(nd);
      for (int c = 0; c < 15; ++c) tsum[15 * u + static_cast<std::size_t>(c)] += dw * rows[15 * s + static_cast<std::size_t>(c)];
      wsum[u] += dw;
    }
  };
  for (std::size_t s = 0; s < ns; ++s) add_spring(s, w[s]);
  auto objective = [&]() {
    double f = 0.0;
    for (std::size_t m = 0; m < n; ++m) {
      if (!(target[m] > 0.0)) continue;
      for (int c = 0; c < 15; ++c) {
        const double r = tsum[15 * m + static_cast<std::size_t>(c)] / target[m];
        f += r * r;
      }
    }
    return f;
  };

  ConstrainedLsqProblem prob;
  double f_prev = objective();
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    for (std::size_t m = 0; m < n; ++m) {
      const int first = adj.offset[m];
      const int nm = adj.offset[m + 1] - first;
      if (nm == 0 || !(target[m] > 0.0)) continue;
      const double Tm = target[m];
      // Rows: the 15 tensor rows of m, then one row per spring i. All rows of the other end j
      // (its 15 tensor rows, its stiffness row, the proximal row) involve y_i alone, so their sum
      // of squares sum_r (c_r y_i - b_r)^2 equals (|c| y_i - c.b/|c|)^2 + const: one row.
      prob.A.setZero(15 + nm, nm);
      prob.b.setZero(15 + nm);
      prob.C.setOnes(1, nm);
      prob.d.setOnes(1);
      prob.weights.resize(0);
      prob.nonnegative.resize(static_cast<std::size_t>(nm));
      for (int i = 0; i < nm; ++i) {
        const auto s = static_cast<std::size_t>(adj.spring[static_cast<std::size_t>(first + i)]);
        const auto e = model.spring_nodes[s];
        const auto j = static_cast<std::size_t>(e.a == static_cast<std::int32_t>(m) ? e.b : e.a);
        double cc = 0.0, cb = 0.0;  // sum c_r^2, sum c_r b_r over the rows of column i
        if (target[j] > 0.0) {
          const double Tj = target[j];
          for (int c = 0; c < 15; ++c) {
            const double a = rows[15 * s + static_cast<std::size_t>(c)];
            const double coef = a * Tm / Tj;
            const double rhs = -(tsum[15 * j + static_cast<std::size_t>(c)] - w[s] * a) / Tj;
            cc += coef * coef;
            cb += coef * rhs;
          }
          const double coef = kStiffWeight * Tm / Tj;
          cc += coef * coef;
          cb += coef * kStiffWeight * (1.0 - (wsum[j] - w[s]) / Tj);
        }
        cc += kProx * kProx;
        cb += kProx * kProx * w[s] / Tm;
        for (int c = 0; c < 15; ++c) prob.A(c, i) = rows[15 * s + static_cast<std::size_t>(c)];
        const double norm_c = std::sqrt(cc);
        prob.A(15 + i, i) = norm_c;
        prob.b(15 + i) = cb / norm_c;
        prob.nonnegative[static_cast<std::size_t>(i)] = i;
      }
      const ConstrainedLsqResult r = solve_constrained_lsq(prob);
      stats.iterations += r.iterations;
      if (!r.ok || r.x.size() != nm || !r.x.allFinite()) continue;  // keep the current values
      for (int i = 0; i < nm; ++i) {
        const auto s = static_cast<std::size_t>(adj.spring[static_cast<std::size_t>(first + i)]);
        const double wn = std::max(0.0, r.x[i]) * Tm;
        add_spring(s, wn - w[s]);
        w[s] = wn;
      }
    }
    ++stats.refine_sweeps;
    const double f = objective();
    if (f > 0.98 * f_prev) break;
    f_prev = f;
  }
  for (std::size_t s = 0; s < ns; ++s) {
    const double U = model.spring_rest_length[s];
    model.spring_stiffness[s] = w[s] / (U * U);
  }
}

}  // namespace

std::string solve_tet_lsq(TissueModel& model, const std::vector<double>& target,
                          TetSolveStats& stats) {
  constexpr double kRidge = 0.3;
  const NodeSprings adj = node_springs(model);
  const std::size_t n = model.node_rest_pos.size();
  std::vector<double> sum_k(model.spring_nodes.size(), 0.0);
  std::vector<int> proposals(model.spring_nodes.size(), 0);

  ConstrainedLsqProblem prob;
  for (std::size_t m = 0; m < n; ++m) {
    const int first = adj.offset[m];
    const int nm = adj.offset[m + 1] - first;
    if (nm == 0 || !(target[m] > 0.0)) continue;
    prob.A.setZero(15 + nm, nm);
    prob.b.setZero(15 + nm);
    prob.C.setOnes(1, nm);
    prob.d.setOnes(1);
    prob.weights.resize(0);
    prob.nonnegative.resize(static_cast<std::size_t>(nm));
    for (int i = 0; i < nm; ++i) {
      const std::int32_t s = adj.spring[static_cast<std::size_t>(first + i)];
      const Vec3 e = spring_direction(model, s, static_cast<std::int32_t>(m));
      for (int c = 0; c < 15; ++c) {
        const SymComponent& comp = kSymComponents[c];
        prob.A(c, i) = std::sqrt(comp.multiplicity) * (monomial(comp, e) - comp.delta_sym / 15.0);
      }
      prob.A(15 + i, i) = kRidge;
      prob.b(15 + i) = kRidge / nm;
      prob.nonnegative[static_cast<std::size_t>(i)] = i;
    }
    const ConstrainedLsqResult r = solve_constrained_lsq(prob);
    stats.iterations += r.iterations;
    // Fallback (solver failure): uniform w over the node's springs, which meets (7.59) only.
    const bool fallback = !r.ok || r.x.size() != nm || !r.x.allFinite();
    if (fallback) ++stats.failed_nodes;
    for (int i = 0; i < nm; ++i) {
      const std::int32_t s = adj.spring[static_cast<std::size_t>(first + i)];
      const double U = model.spring_rest_length[static_cast<std::size_t>(s)];
      const double xi = fallback ? 1.0 / nm : std::max(0.0, r.x[i]);
      sum_k[static_cast<std::size_t>(s)] += xi * target[m] / (U * U);
      ++proposals[static_cast<std::size_t>(s)];
    }
  }
  for (std::size_t s = 0; s < sum_k.size(); ++s)
    model.spring_stiffness[s] = proposals[s] > 0 ? sum_k[s] / proposals[s] : 0.0;

  // Every node with a target must keep at least one spring with k > 0, or no scaling can reach it.
  for (std::size_t m = 0; m < n; ++m) {
    if (!(target[m] > 0.0)) continue;
    double w = 0.0;
    for (auto p = adj.offset[m]; p < adj.offset[m + 1]; ++p)
      w += model.spring_stiffness[static_cast<std::size_t>(adj.spring[static_cast<std::size_t>(p)])];
    if (!(w > 0.0))
      return "node " + std::to_string(m) + " ended with no stiff spring; the stiffness condition "
             "(7.59) cannot be met";
  }
  scale_to_stiffness_targets(model, adj, target, &stats.scaling_residual);
  refine_sweeps(model, adj, target, stats);
  stats.scaling_sweeps = scale_to_stiffness_targets(model, adj, target, &stats.scaling_residual);
  return {};
}

}  // namespace trocar::param3d
