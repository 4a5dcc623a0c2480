// Ch. 6 (Sec. 6.3.5) parameterization of unstructured triangle meshes.
//
// Preload phase: unknown P per spring. At every node m, with beta the spring's angle at m:
//   hard  (6.67)-(6.68)  sum P sin b = sum P cos b = 0            (rest equilibrium)
//   soft  (6.55)-(6.57)  sum PU, sum PU sin2b, sum PU cos2b = 0   (zero prestress tensor)
//         (6.60)-(6.63)  sum PU^3 {sin,cos}{2b,4b} = 0            (isotropic bending)
//         (6.66)         sum PU^3 = -64 D A_m                     (bending magnitude)
// Reading used for (6.104): its "+48 B_m" is the 1D target copied over; the 2D target is (6.66),
// own check: (6.64) dW/drho = -(1/64) sum PU^3 rho must equal the plate's D A_m rho, so
// sum PU^3 = -64 D A_m (= -16 E A_m h^3 / (3 (1 - nu^2)) as printed in (6.66)).
// Rows are non-dimensional (divided by 64 D A_m, 64 D A_m / Ubar^2 or 64 D A_m / Ubar^3).
// The equilibrium rows of all nodes couple every spring, so this phase is one sparse KKT system
//   [H C^T; C 0] [p; lambda] = [g; 0],  H = A^T W^2 A + r^2 I,  g = A^T W^2 b
// for p = P / Pref, factorised by a sparse LDL^T of the regularised matrix plus refinement. The equilibrium rows have rank 2N - 3 (total force and
// torque of central forces vanish identically), so three rows are dropped: both rows of node 0
// and, at the node b farthest from it, the row perpendicular to x_b - x_0 (with all other nodes
// balanced, f_0 + f_b = 0 and (x_b - x_0) x f_b = 0 follow, so f_b . (x_b - x_0) = 0 closes it).
// Hooke phase: unknown k; per node, soft rows (divided by 6 E h A_m)
//   (6.81) sum kU^2 = 6 E h A_m;  (6.75)-(6.76) sum kU^2 {sin,cos}2b = 0;
//   (6.77)-(6.78) sum kU^2 {sin,cos}4b = sum PU {sin,cos}4b  (P known from phase 1),
// a weak prior toward the node's uniform k (makes the under-determined local problem unique),
// k >= 0; one solve_constrained_lsq problem per node, then each spring takes the mean of its two
// end values (k >= 0 is kept by the mean).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include "param_2d_internal.h"
#include "trocar/constrained_lsq.h"

namespace trocar::detail {

namespace {
// Row weights (multiplying non-dimensional residuals; squared in the objective). The prestress
// and isotropy weights are options (ParameterizationOptions::prestress_weight, isotropy_weight);
// the text gives none ("by adjusting the weights, we obtained satisfactory results"). The four
// Sec. 6.4.1 plates' small-deflection response is very sensitive to them, and so is the
// stability of the flat sheet: with the former defaults (prestress 3, isotropy 1) the corner
// deflection was 63 % too soft, and on the 4x-refined plate the out-of-plane operator had 3
// negative modes (local buckling). Sweeps (prestress 0.3-3 x isotropy 0.03-1 on the Gmsh plates
// and on the same meshes refined 4x; `trocar validate --case plate-weight-sweep`) found a region
// around prestress 1, isotropy 0.06 (the isotropy rows ~1/17 of the magnitude row) where all eight
// meshes are stable and all four plates are within the paper's errors at both resolutions.
constexpr double kWeightTikhonov = 1e-3;   // on P / Pref, keeps H definite on boundary stars
constexpr double kWeightKIsotropy = 1.0;   // (6.75)-(6.78)
constexpr double kWeightKPrior = 0.03;     // per spring, toward the node's uniform k
}  // namespace

Result<int> solve_ch6_2d(TissueModel& model, const Material& material,
                         const std::vector<double>& area, const ParameterizationOptions& options,
                         ParameterizationReport& report) {
  using Eigen::Index;
  const std::int32_t n = model.node_count();
  const std::int32_t ns = model.spring_count();
  const double h = material.thickness, e_mod = material.young_modulus;
  const double nu = material.poisson_ratio;
  const double d = e_mod * h * h * h / (12.0 * (1.0 - nu * nu));
  const auto stars = node_stars(model);
  for (std::int32_t m = 0; m < n; ++m)
    if (stars[static_cast<size_t>(m)].size() < 2 || area[static_cast<size_t>(m)] <= 0.0) {
      std::ostringstream os;
      os << "wang-ch6: node " << m << " has " << stars[static_cast<size_t>(m)].size()
         << " springs and area " << area[static_cast<size_t>(m)]
         << " (isolated or not on a triangle)";
      return make_error(model.name, os.str());
    }
  // reference preload for scaling the unknowns
  double mean_area = 0.0, mean_u2 = 0.0;
  for (double a : area) mean_area += a;
  mean_area /= n;
  for (double l : model.spring_rest_length) mean_u2 += l * l;
  mean_u2 /= ns;
  const double pref = 64.0 * d * mean_area / (mean_u2 * std::sqrt(mean_u2));

  // ---- preload phase: sparse KKT
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<size_t>(n) * 200);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(ns);
  const double wmag = std::sqrt(std::max(options.bend_weight, 0.0));
  const double wp = std::max(options.prestress_weight, 0.0);
  const double wi = std::max(options.isotropy_weight, 0.0);
  const double wrow[8] = {wp, wp, wp, wi, wi, wi, wi, wmag};
  // farthest node from node 0 for the dropped torque row
  std::int32_t far = 1;
  {
    double best = -1.0;
    const Vec3& p0 = model.node_rest_pos[0];
    for (std::int32_t m = 1; m < n; ++m) {
      const Vec3& p = model.node_rest_pos[static_cast<size_t>(m)];
      const double dd = (p.x - p0.x) * (p.x - p0.x) + (p.y - p0.y) * (p.y - p0.y);
      if (dd > best) {
        best = dd;
        far = m;
      }
    }
  }
  const Vec3 dfar{model.node_rest_pos[static_cast<size_t>(far)].x - model.node_rest_pos[0].x,
                  model.node_rest_pos[static_cast<size_t>(far)].y - model.node_rest_pos[0].y, 0};
  const double dfar_len = std::hypot(dfar.x, dfar.y);
  Index nc = 0;  // constraint rows
  std::vector<Eigen::Triplet<double>> ctrip;
  ctrip.reserve(static_cast<size_t>(ns) * 4);
  for (std::int32_t m = 0; m < n; ++m) {
    const auto& star = stars[static_cast<size_t>(m)];
    const auto sc = preload_row_scales(star, d, area[static_cast<size_t>(m)]);
    const size_t k = star.size();
    Eigen::MatrixXd rows(8, static_cast<Index>(k));
    for (size_t i = 0; i < k; ++i) {
      const auto c = preload_row_coefficients(star[i]);
      for (int j = 0; j < 8; ++j) rows(j, static_cast<Index>(i)) = wrow[j] * c[j] * pref / sc[j];
    }
    const Eigen::MatrixXd local = rows.transpose() * rows;
    // target of row 7 is -1 (after scaling): g += A^T W^2 b
    for (size_t i = 0; i < k; ++i) {
      g[star[i].spring] += rows(7, static_cast<Index>(i)) * wmag * (-1.0);
      for (size_t j = 0; j < k; ++j)
        trip.emplace_back(star[i].spring, star[j].spring,
                          local(static_cast<Index>(i), static_cast<Index>(j)));
    }
    if (m == 0) continue;
    for (size_t i = 0; i < k; ++i) {
      const double cx = std::cos(star[i].beta) * pref / sc[9];
      const double cy = std::sin(star[i].beta) * pref / sc[8];
      if (m == far) {
        ctrip.emplace_back(static_cast<int>(nc), star[i].spring,
                           (cx * dfar.x + cy * dfar.y) / dfar_len);
      } else {
        ctrip.emplace_back(static_cast<int>(nc), star[i].spring, cx);
        ctrip.emplace_back(static_cast<int>(nc + 1), star[i].spring, cy);
      }
    }
    nc += m == far ? 1 : 2;
  }
  for (std::int32_t s = 0; s < ns; ++s)
    trip.emplace_back(s, s, kWeightTikhonov * kWeightTikhonov);
  for (const auto& t : ctrip) {
    trip.emplace_back(ns + t.row(), t.col(), t.value());
    trip.emplace_back(t.col(), ns + t.row(), t.value());
  }
  const Index dim = ns + nc;
  // Factorisation: the KKT matrix is symmetric indefinite. Adding -delta I to its (2,2) block
  // makes it quasi-definite, so a sparse LDL^T (AMD ordering, no pivoting) exists; iterative
  // refinement against the exact KKT matrix then removes the O(delta) perturbation, so the
  // equalities hold to round-off. (SparseLU on the same system was ~30x slower at 10k nodes.)
  constexpr double kDelta = 1e-10;
  Eigen::SparseMatrix<double> kkt(dim, dim);
  kkt.setFromTriplets(trip.begin(), trip.end());
  kkt.makeCompressed();
  std::vector<Eigen::Triplet<double>> reg;
  reg.reserve(static_cast<size_t>(nc));
  for (Index i = 0; i < nc; ++i) reg.emplace_back(static_cast<int>(ns + i), static_cast<int>(ns + i), -kDelta);
  Eigen::SparseMatrix<double> dreg(dim, dim);
  dreg.setFromTriplets(reg.begin(), reg.end());
  const Eigen::SparseMatrix<double> kkt_reg = kkt + dreg;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
  ldlt.compute(kkt_reg);
  if (ldlt.info() != Eigen::Success)
    return make_error(model.name,
                      "wang-ch6 preload phase: the KKT factorisation failed (is the mesh one "
                      "connected piece?)");
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(dim);
  rhs.head(ns) = g;
  Eigen::VectorXd sol = ldlt.solve(rhs);
  for (int it = 0; it < 20; ++it) {
    const Eigen::VectorXd r = rhs - kkt * sol;
    if (r.norm() <= 1e-14 * (rhs.norm() + 1e-300)) break;
    sol += ldlt.solve(r);
  }
  if (!sol.allFinite())
    return make_error(model.name, "wang-ch6 preload phase: KKT solve failed");
  for (std::int32_t s = 0; s < ns; ++s)
    model.spring_preload[static_cast<size_t>(s)] = pref * sol[s];

  // ---- Hooke phase: per node, then the mean of the two end values
  std::vector<double> ksum(static_cast<size_t>(ns), 0.0);
  std::vector<int> kcount(static_cast<size_t>(ns), 0);
  const double wst = std::sqrt(std::max(options.stretch_weight, 0.0));
  int iterations = 0;
  ConstrainedLsqProblem pr;
  for (std::int32_t m = 0; m < n; ++m) {
    const auto& star = stars[static_cast<size_t>(m)];
    const Index k = static_cast<Index>(star.size());
    const double target = 6.0 * e_mod * h * area[static_cast<size_t>(m)];
    double sum_u2 = 0.0;
    for (const auto& s : star) sum_u2 += s.u * s.u;
    const double k0 = target / sum_u2;
    pr.A.setZero(5 + k, k);
    pr.b.setZero(5 + k);
    pr.weights.setZero(5 + k);
    pr.nonnegative.resize(static_cast<size_t>(k));
    for (Index i = 0; i < k; ++i) {
      const auto& s = star[static_cast<size_t>(i)];
      const double w = s.u * s.u / target;
      const double p_u = model.spring_preload[static_cast<size_t>(s.spring)] * s.u / target;
      pr.A(0, i) = w;
      pr.A(1, i) = w * std::sin(2 * s.beta);
      pr.A(2, i) = w * std::cos(2 * s.beta);
      pr.A(3, i) = w * std::sin(4 * s.beta);
      pr.A(4, i) = w * std::cos(4 * s.beta);
      pr.b[3] += p_u * std::sin(4 * s.beta);
      pr.b[4] += p_u * std::cos(4 * s.beta);
      // prior row: (k_i - k0) U_i^2 / (target / k_count)
      pr.A(5 + i, i) = w * static_cast<double>(k);
      pr.b[5 + i] = k0 * w * static_cast<double>(k);
      pr.weights[5 + i] = kWeightKPrior;
      pr.nonnegative[static_cast<size_t>(i)] = static_cast<int>(i);
    }
    pr.b[0] = 1.0;
    pr.weights[0] = wst;
    for (int j = 1; j < 5; ++j) pr.weights[j] = kWeightKIsotropy;
    const auto r = solve_constrained_lsq(pr, 1e-12, 200);
    if (!r.ok) {
      std::ostringstream os;
      os << "wang-ch6 Hooke phase at node " << m << ": " << r.message;
      return make_error(model.name, os.str());
    }
    iterations += r.iterations;
    for (Index i = 0; i < k; ++i) {
      const size_t s = static_cast<size_t>(star[static_cast<size_t>(i)].spring);
      ksum[s] += std::max(0.0, r.x[i]);
      kcount[s] += 1;
    }
  }
  for (std::int32_t s = 0; s < ns; ++s)
    model.spring_stiffness[static_cast<size_t>(s)] =
        kcount[static_cast<size_t>(s)] ? ksum[static_cast<size_t>(s)] / kcount[static_cast<size_t>(s)]
                                       : 0.0;

  // ---- residuals of the final P, k
  report.node_residual.assign(static_cast<size_t>(n), 0.0);
  report.max_residual = 0.0;
  for (std::int32_t m = 0; m < n; ++m) {
    const auto& star = stars[static_cast<size_t>(m)];
    const auto pr_rows = preload_rows(star, model.spring_preload, d, area[static_cast<size_t>(m)]);
    double r = 0.0;
    for (int j = 0; j < 8; ++j) r = std::max(r, std::abs(pr_rows[j]));
    const double target = 6.0 * e_mod * h * area[static_cast<size_t>(m)];
    double h0 = 0, h1 = 0, h2 = 0, h3 = 0, h4 = 0;
    for (const auto& s : star) {
      const double w = model.spring_stiffness[static_cast<size_t>(s.spring)] * s.u * s.u;
      const double pu = model.spring_preload[static_cast<size_t>(s.spring)] * s.u;
      h0 += w;
      h1 += w * std::sin(2 * s.beta);
      h2 += w * std::cos(2 * s.beta);
      h3 += (pu - w) * std::sin(4 * s.beta);
      h4 += (pu - w) * std::cos(4 * s.beta);
    }
    r = std::max({r, std::abs(h0 - target) / target, std::abs(h1) / target,
                  std::abs(h2) / target, std::abs(h3) / target, std::abs(h4) / target});
    report.node_residual[static_cast<size_t>(m)] = r;
    report.max_residual = std::max(report.max_residual, r);
  }
  return iterations;
}

}  // namespace trocar::detail
