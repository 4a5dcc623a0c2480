// Out-of-plane stability of a flat preloaded spring network (see param_1d2d.h).
//
// At the flat rest state the only out-of-plane stiffness is geometric: a spring of preload P and
// rest length U adds (P/U)(w_a - w_b)^2 / 2 to the energy, so K = sum_s (P_s/U_s) g_s g_s^T with
// g_s = e_a - e_b. Compressed (P < 0) flexion springs make K indefinite unless the tensioned ones
// outweigh them everywhere. K of a free sheet is at best positive semi-definite with the rigid
// modes (w = 1, x, y) in its null space; the count below is the number of negative eigenvalues of
// K + sigma I with sigma = 1e-10 of the largest diagonal entry (so the rigid modes count as
// stable), read off the LDL^T pivots (Sylvester's law of inertia; AMD ordering is a symmetric
// permutation, so the inertia is unchanged).
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include "trocar/param_1d2d.h"

namespace trocar {

int transverse_negative_modes(const TissueModel& model) {
  const std::int32_t n = model.node_count();
  if (n == 0 || model.spring_count() == 0) return 0;
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<size_t>(model.spring_count()) * 4 + static_cast<size_t>(n));
  std::vector<double> diag(static_cast<size_t>(n), 0.0);
  for (std::int32_t s = 0; s < model.spring_count(); ++s) {
    const auto& e = model.spring_nodes[static_cast<size_t>(s)];
    const double u = model.spring_rest_length[static_cast<size_t>(s)];
    if (!(u > 0.0)) continue;
    const double g = model.spring_preload[static_cast<size_t>(s)] / u;  // N/m
    trip.emplace_back(e.a, e.b, -g);
    trip.emplace_back(e.b, e.a, -g);
    diag[static_cast<size_t>(e.a)] += g;
    diag[static_cast<size_t>(e.b)] += g;
  }
  double scale = 0.0;
  for (double d : diag) scale = std::max(scale, std::abs(d));
  if (!(scale > 0.0)) return 0;  // no preload: K = 0, neutral, not unstable
  const double sigma = 1e-10 * scale;
  for (std::int32_t i = 0; i < n; ++i) trip.emplace_back(i, i, diag[static_cast<size_t>(i)] + sigma);
  Eigen::SparseMatrix<double> k(n, n);
  k.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
  ldlt.compute(k);
  if (ldlt.info() != Eigen::Success) return n;  // a zero pivot: treat as unstable
  int negative = 0;
  const auto& d = ldlt.vectorD();
  for (Eigen::Index i = 0; i < d.size(); ++i) negative += !(d[i] > 0.0);
  return negative;
}

}  // namespace trocar
