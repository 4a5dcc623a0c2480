// Helpers of the 1D/2D thesis validation cases (see trocar/bench/thesis1d2d.h).
#include <cmath>
#include <complex>
#include <cstdlib>
#include <fstream>
#include <unordered_map>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>

#include "trocar/bench/thesis1d2d.h"

namespace trocar::bench::thesis1d2d {

std::map<FourierKey, double> appendix_e_table(double al, double be, bool printed) {
  const double C2 = std::cos(2 * al), C4 = std::cos(4 * al);
  const double S2 = std::sin(2 * al), S4 = std::sin(4 * al);
  const double sb = std::sin(be), cb = std::cos(be);
  const double s2b = std::sin(2 * be), c2b = std::cos(2 * be);
  const double s3b = std::sin(3 * be), c3b = std::cos(3 * be);
  const double s4b = std::sin(4 * be), c4b = std::cos(4 * be);
  std::map<FourierKey, double> t;
  // cos 2 phi, (E.1)-(E.12)
  t[{'a', 0, 0}] = (C2 - 1) / 4;
  t[{'a', 0, 2}] = (1 - C2) * c2b / 4;
  t[{'a', 2, 0}] = (1 + 3 * C2) / 4;
  t[{'a', 2, 1}] = -S2 * sb / 2;
  t[{'a', 2, -1}] = -t[{'a', 2, 1}];
  t[{'a', 2, 2}] = (C2 - 1) * c2b / 8;
  t[{'a', 2, -2}] = t[{'a', 2, 2}];
  t[{'b', 0, 2}] = (1 - C2) * s2b / 4;
  t[{'b', 2, 1}] = S2 * cb / 2;
  t[{'b', 2, -1}] = t[{'b', 2, 1}];
  t[{'b', 2, 2}] = (C2 - 1) * s2b / 8;
  t[{'b', 2, -2}] = -t[{'b', 2, 2}];
  // cos 4 phi, (E.13)-(E.51)
  const double r24 = printed ? -1.5 : -2.0 / 3.0;  // (E.23), (E.42)
  const double r44 = printed ? 3.0 / 8.0 : 1.0 / 6.0;  // (E.32), (E.50)
  t[{'c', 0, 0}] = (9 * C4 - 4 * C2 - 5) / 64;
  t[{'c', 0, 2}] = C2 * c2b / 4 - c2b / 16 - 3 * C4 * c2b / 16;
  t[{'c', 0, 4}] = (-12 * C2 + 9 + 3 * C4) * c4b / 64;
  t[{'c', 2, 0}] = (5 * C4 - 4 * C2 - 1) / 16;
  t[{'c', 2, 1}] = S2 * sb / 4 - S4 * sb / 8;
  t[{'c', 2, -1}] = -t[{'c', 2, 1}];
  t[{'c', 2, 2}] = (1 - C4) * c2b / 8;
  t[{'c', 2, -2}] = t[{'c', 2, 2}];
  t[{'c', 2, 3}] = -S2 * s3b / 4 + S4 * s3b / 8;
  t[{'c', 2, -3}] = -t[{'c', 2, 3}];
  t[{'c', 2, 4}] = r24 * t[{'c', 0, 4}];
  t[{'c', 2, -4}] = t[{'c', 2, 4}];
  t[{'c', 4, 0}] = (35 * C4 + 20 * C2 + 9) / 64;
  t[{'c', 4, 1}] = -S2 * sb / 8 - 7 * S4 * sb / 16;
  t[{'c', 4, -1}] = -t[{'c', 4, 1}];
  t[{'c', 4, 2}] = -C2 * c2b / 8 - 3 * c2b / 32 + 7 * C4 * c2b / 32;
  t[{'c', 4, -2}] = t[{'c', 4, 2}];
  t[{'c', 4, 3}] = -0.5 * t[{'c', 2, 3}];
  t[{'c', 4, -3}] = -t[{'c', 4, 3}];
  t[{'c', 4, 4}] = r44 * t[{'c', 0, 4}];
  t[{'c', 4, -4}] = t[{'c', 4, 4}];
  t[{'d', 0, 2}] = C2 * s2b / 4 - s2b / 16 - 3 * C4 * s2b / 16;
  t[{'d', 0, 4}] = (-12 * C2 + 9 + 3 * C4) * s4b / 64;
  t[{'d', 2, 1}] = -S2 * cb / 4 + S4 * cb / 8;
  t[{'d', 2, -1}] = t[{'d', 2, 1}];
  t[{'d', 2, 2}] = (1 - C4) * s2b / 8;
  t[{'d', 2, -2}] = -t[{'d', 2, 2}];
  t[{'d', 2, 3}] = S2 * c3b / 4 - S4 * c3b / 8;
  t[{'d', 2, -3}] = t[{'d', 2, 3}];
  t[{'d', 2, 4}] = r24 * t[{'d', 0, 4}];
  t[{'d', 2, -4}] = -t[{'d', 2, 4}];
  t[{'d', 4, 1}] = S2 * cb / 8 + 7 * S4 * cb / 16;
  t[{'d', 4, -1}] = t[{'d', 4, 1}];
  t[{'d', 4, 2}] = -C2 * s2b / 8 - 3 * s2b / 32 + 7 * C4 * s2b / 32;
  t[{'d', 4, -2}] = -t[{'d', 4, 2}];
  t[{'d', 4, 3}] = -0.5 * t[{'d', 2, 3}];
  t[{'d', 4, -3}] = t[{'d', 4, 3}];
  t[{'d', 4, 4}] = r44 * t[{'d', 0, 4}];
  t[{'d', 4, -4}] = -t[{'d', 4, 4}];
  return t;
}

std::map<FourierKey, double> appendix_e_numeric(double al, double be, int grid) {
  const double pi = 3.14159265358979323846;
  const double ex = std::sin(al) * std::cos(be), ey = std::sin(al) * std::sin(be),
               ez = std::cos(al);
  std::map<FourierKey, double> out;
  for (int which = 0; which < 2; ++which) {
    const char cos_kind = which == 0 ? 'a' : 'c', sin_kind = which == 0 ? 'b' : 'd';
    const int mmax = which == 0 ? 2 : 4;
    for (int m = 0; m <= 4; ++m)
      for (int n = -4; n <= 4; ++n) {
        if (m == 0 && n < 0) continue;
        if (m > mmax) continue;
        std::complex<double> f(0.0, 0.0);
        for (int j = 0; j < grid; ++j)
          for (int l = 0; l < grid; ++l) {
            const double a = 2 * pi * j / grid, b = 2 * pi * l / grid;
            const double cphi = std::sin(a) * std::cos(b) * ex + std::sin(a) * std::sin(b) * ey +
                                std::cos(a) * ez;
            const double c2 = 2 * cphi * cphi - 1;
            const double v = which == 0 ? c2 : 2 * c2 * c2 - 1;
            f += v * std::exp(std::complex<double>(0.0, -(m * a + n * b)));
          }
        f /= static_cast<double>(grid) * grid;
        if (m == 0 && n == 0) {
          out[{cos_kind, 0, 0}] = f.real();
        } else {
          out[{cos_kind, m, n}] = 2.0 * f.real();
          out[{sin_kind, m, n}] = -2.0 * f.imag();
        }
      }
  }
  return out;
}

std::vector<double> transverse_linear_solve(const TissueModel& model,
                                            const std::vector<char>& fixed,
                                            const std::vector<double>& fz) {
  const std::int32_t n = model.node_count();
  std::vector<int> index(static_cast<size_t>(n), -1);
  int nf = 0;
  for (std::int32_t i = 0; i < n; ++i)
    if (!fixed[static_cast<size_t>(i)]) index[static_cast<size_t>(i)] = nf++;
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<size_t>(model.spring_count()) * 4);
  for (std::int32_t s = 0; s < model.spring_count(); ++s) {
    const auto& e = model.spring_nodes[static_cast<size_t>(s)];
    const double g = model.spring_preload[static_cast<size_t>(s)] /
                     model.spring_rest_length[static_cast<size_t>(s)];
    const int ia = index[static_cast<size_t>(e.a)], ib = index[static_cast<size_t>(e.b)];
    if (ia >= 0) trip.emplace_back(ia, ia, g);
    if (ib >= 0) trip.emplace_back(ib, ib, g);
    if (ia >= 0 && ib >= 0) {
      trip.emplace_back(ia, ib, -g);
      trip.emplace_back(ib, ia, -g);
    }
  }
  Eigen::SparseMatrix<double> k(nf, nf);
  k.setFromTriplets(trip.begin(), trip.end());
  Eigen::VectorXd f(nf);
  for (std::int32_t i = 0; i < n; ++i)
    if (index[static_cast<size_t>(i)] >= 0) f[index[static_cast<size_t>(i)]] = fz[static_cast<size_t>(i)];
  // LDL^T rather than LU: a stable network needs K positive definite, and the pivots say whether
  // it is (an indefinite K would buckle the flat sheet in a dynamic run).
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  ldlt.compute(k);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) return {};
  const Eigen::VectorXd w = ldlt.solve(f);
  if (ldlt.info() != Eigen::Success || !w.allFinite()) return {};
  std::vector<double> out(static_cast<size_t>(n), 0.0);
  for (std::int32_t i = 0; i < n; ++i)
    if (index[static_cast<size_t>(i)] >= 0) out[static_cast<size_t>(i)] = w[index[static_cast<size_t>(i)]];
  return out;
}

void refine_triangles(std::vector<Vec3>& nodes, std::vector<Triangle>& triangles,
                      const Vec3& center, double radius) {
  std::unordered_map<std::uint64_t, std::int32_t> mid;
  std::unordered_map<std::uint64_t, int> edge_count;
  auto key = [](std::int32_t a, std::int32_t b) {
    if (a > b) std::swap(a, b);
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
           static_cast<std::uint32_t>(b);
  };
  for (const Triangle& t : triangles)
    for (int k = 0; k < 3; ++k) edge_count[key(t.v[k], t.v[(k + 1) % 3])] += 1;
  auto on_circle = [&](const Vec3& p) {
    if (radius <= 0.0) return false;
    const double r = std::hypot(p.x - center.x, p.y - center.y);
    return std::abs(r - radius) <= 1e-6 * radius;
  };
  auto midpoint = [&](std::int32_t a, std::int32_t b) {
    const auto k = key(a, b);
    auto it = mid.find(k);
    if (it != mid.end()) return it->second;
    const Vec3 pa = nodes[static_cast<size_t>(a)], pb = nodes[static_cast<size_t>(b)];
    Vec3 m{(pa.x + pb.x) / 2, (pa.y + pb.y) / 2, (pa.z + pb.z) / 2};
    if (edge_count[k] == 1 && on_circle(pa) && on_circle(pb)) {
      const double r = std::hypot(m.x - center.x, m.y - center.y);
      m.x = center.x + (m.x - center.x) * radius / r;
      m.y = center.y + (m.y - center.y) * radius / r;
    }
    const auto idx = static_cast<std::int32_t>(nodes.size());
    nodes.push_back(m);
    mid[k] = idx;
    return idx;
  };
  std::vector<Triangle> out;
  out.reserve(triangles.size() * 4);
  for (const Triangle& t : triangles) {
    const std::int32_t a = t.v[0], b = t.v[1], c = t.v[2];
    const std::int32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    out.push_back(Triangle{{a, ab, ca}});
    out.push_back(Triangle{{ab, b, bc}});
    out.push_back(Triangle{{ca, bc, c}});
    out.push_back(Triangle{{ab, bc, ca}});
  }
  triangles.swap(out);
}


}  // namespace trocar::bench::thesis1d2d
