#include "block_system.h"

#include <algorithm>
#include <cmath>

namespace trocar::detail {

void BlockSystem::prepare(const TissueModel& m) {
  if (model == &m && model_springs == m.spring_nodes.size() &&
      model_nodes == m.node_rest_pos.size())
    return;
  model = &m;
  model_springs = m.spring_nodes.size();
  model_nodes = m.node_rest_pos.size();
  n = m.node_count();
  // neighbour lists, then sorted unique columns per row (diagonal included)
  std::vector<std::vector<std::int32_t>> cols(static_cast<std::size_t>(n));
  for (std::int32_t i = 0; i < n; ++i) cols[static_cast<std::size_t>(i)].push_back(i);
  for (const auto& s : m.spring_nodes) {
    cols[static_cast<std::size_t>(s.a)].push_back(s.b);
    cols[static_cast<std::size_t>(s.b)].push_back(s.a);
  }
  row_begin.assign(static_cast<std::size_t>(n) + 1, 0);
  col.clear();
  for (std::int32_t i = 0; i < n; ++i) {
    auto& c = cols[static_cast<std::size_t>(i)];
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    row_begin[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(col.size());
    col.insert(col.end(), c.begin(), c.end());
  }
  row_begin[static_cast<std::size_t>(n)] = static_cast<std::int32_t>(col.size());
  block.assign(col.size(), Mat3{});
  auto slot = [&](std::int32_t r, std::int32_t c) {
    const auto b = col.begin() + row_begin[static_cast<std::size_t>(r)];
    const auto e = col.begin() + row_begin[static_cast<std::size_t>(r) + 1];
    return static_cast<std::int32_t>(std::lower_bound(b, e, c) - col.begin());
  };
  diag_slot.resize(static_cast<std::size_t>(n));
  for (std::int32_t i = 0; i < n; ++i) diag_slot[static_cast<std::size_t>(i)] = slot(i, i);
  spring_ab.resize(m.spring_nodes.size());
  spring_ba.resize(m.spring_nodes.size());
  for (std::size_t e = 0; e < m.spring_nodes.size(); ++e) {
    spring_ab[e] = slot(m.spring_nodes[e].a, m.spring_nodes[e].b);
    spring_ba[e] = slot(m.spring_nodes[e].b, m.spring_nodes[e].a);
  }
}

void BlockSystem::set_zero() { std::fill(block.begin(), block.end(), Mat3{}); }

void BlockSystem::multiply(const double* x, double* y) const {
  for (std::int32_t i = 0; i < n; ++i) {
    double s0 = 0, s1 = 0, s2 = 0;
    for (std::int32_t k = row_begin[static_cast<std::size_t>(i)];
         k < row_begin[static_cast<std::size_t>(i) + 1]; ++k) {
      const Mat3& b = block[static_cast<std::size_t>(k)];
      const double* xc = x + 3 * col[static_cast<std::size_t>(k)];
      s0 += b(0, 0) * xc[0] + b(0, 1) * xc[1] + b(0, 2) * xc[2];
      s1 += b(1, 0) * xc[0] + b(1, 1) * xc[1] + b(1, 2) * xc[2];
      s2 += b(2, 0) * xc[0] + b(2, 1) * xc[1] + b(2, 2) * xc[2];
    }
    y[3 * i] = s0;
    y[3 * i + 1] = s1;
    y[3 * i + 2] = s2;
  }
}

Mat3 inverse3(const Mat3& a) {
  Mat3 r;
  const double c00 = a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1);
  const double c01 = a(1, 2) * a(2, 0) - a(1, 0) * a(2, 2);
  const double c02 = a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0);
  const double det = a(0, 0) * c00 + a(0, 1) * c01 + a(0, 2) * c02;
  const double scale = std::abs(a(0, 0)) + std::abs(a(1, 1)) + std::abs(a(2, 2));
  if (!(std::abs(det) > 1e-300) || !(std::abs(det) > 1e-14 * scale * scale * scale)) {
    for (int i = 0; i < 3; ++i) r(i, i) = a(i, i) != 0.0 ? 1.0 / a(i, i) : 1.0;
    return r;
  }
  const double inv = 1.0 / det;
  r(0, 0) = c00 * inv;
  r(1, 0) = c01 * inv;
  r(2, 0) = c02 * inv;
  r(0, 1) = (a(0, 2) * a(2, 1) - a(0, 1) * a(2, 2)) * inv;
  r(1, 1) = (a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0)) * inv;
  r(2, 1) = (a(0, 1) * a(2, 0) - a(0, 0) * a(2, 1)) * inv;
  r(0, 2) = (a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1)) * inv;
  r(1, 2) = (a(0, 2) * a(1, 0) - a(0, 0) * a(1, 2)) * inv;
  r(2, 2) = (a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0)) * inv;
  return r;
}

void BlockCg::prepare(std::int32_t n) {
  const auto m = static_cast<std::size_t>(3 * n);
  if (r.size() != m) {
    r.assign(m, 0.0);
    z.assign(m, 0.0);
    p.assign(m, 0.0);
    q.assign(m, 0.0);
    inv_diag.assign(static_cast<std::size_t>(n), Mat3{});
  }
}

int BlockCg::solve(const BlockSystem& a, const std::vector<std::uint8_t>& fixed, const double* b,
                   double* x, int max_iterations, double tolerance, bool* converged,
                   double* relative_residual) {
  const std::int32_t n = a.n;
  const auto m = static_cast<std::size_t>(3 * n);
  prepare(n);
  for (std::int32_t i = 0; i < n; ++i)
    inv_diag[static_cast<std::size_t>(i)] =
        inverse3(a.block[static_cast<std::size_t>(a.diag_slot[static_cast<std::size_t>(i)])]);
  auto apply_fixed = [&](double* v) {
    for (std::int32_t i = 0; i < n; ++i)
      if (fixed[static_cast<std::size_t>(i)]) v[3 * i] = v[3 * i + 1] = v[3 * i + 2] = 0.0;
  };
  auto precondition = [&](const double* in, double* out) {
    for (std::int32_t i = 0; i < n; ++i) {
      const Mat3& d = inv_diag[static_cast<std::size_t>(i)];
      const double* v = in + 3 * i;
      for (int rr = 0; rr < 3; ++rr)
        out[3 * i + rr] = d(rr, 0) * v[0] + d(rr, 1) * v[1] + d(rr, 2) * v[2];
    }
    apply_fixed(out);
  };
  apply_fixed(x);
  a.multiply(x, q.data());
  double bnorm2 = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    r[i] = b[i] - q[i];
    bnorm2 += b[i] * b[i];
  }
  apply_fixed(r.data());
  // the fixed rows of b do not count towards the norm
  bnorm2 = 0.0;
  for (std::int32_t i = 0; i < n; ++i)
    if (!fixed[static_cast<std::size_t>(i)])
      for (int c = 0; c < 3; ++c) bnorm2 += b[3 * i + c] * b[3 * i + c];
  const double bnorm = std::sqrt(bnorm2);
  auto dot = [&](const std::vector<double>& u, const std::vector<double>& w) {
    double s = 0.0;
    for (std::size_t i = 0; i < m; ++i) s += u[i] * w[i];
    return s;
  };
  double rnorm = std::sqrt(dot(r, r));
  *converged = false;
  if (bnorm == 0.0 || rnorm <= tolerance * bnorm) {
    *converged = true;
    *relative_residual = bnorm > 0.0 ? rnorm / bnorm : 0.0;
    return 0;
  }
  precondition(r.data(), z.data());
  p = z;
  double rz = dot(r, z);
  int it = 0;
  for (; it < max_iterations; ++it) {
    a.multiply(p.data(), q.data());
    apply_fixed(q.data());
    const double pq = dot(p, q);
    if (!(pq > 0.0)) break;  // not positive definite along p: stop with what we have
    const double alpha = rz / pq;
    for (std::size_t i = 0; i < m; ++i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
    }
    rnorm = std::sqrt(dot(r, r));
    if (rnorm <= tolerance * bnorm) {
      *converged = true;
      ++it;
      break;
    }
    precondition(r.data(), z.data());
    const double rz_new = dot(r, z);
    const double beta = rz_new / rz;
    rz = rz_new;
    for (std::size_t i = 0; i < m; ++i) p[i] = z[i] + beta * p[i];
  }
  *relative_residual = rnorm / bnorm;
  return it;
}

}  // namespace trocar::detail
