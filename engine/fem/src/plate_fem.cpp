// Morley plate triangle (Kirchhoff bending): assembly and solve. See trocar/plate_fem.h.
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "trocar/plate_fem.h"

namespace trocar {

double plate_bending_stiffness(const Material& m) {
  const double h = m.thickness;
  return m.young_modulus * h * h * h / (12.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
}

void build_plate_rect_mesh(double lx, double ly, int nx, int ny, std::vector<Vec3>* nodes,
                           std::vector<Triangle>* triangles) {
  nodes->clear();
  triangles->clear();
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) nodes->push_back({lx * i / nx, ly * j / ny, 0.0});
  auto id = [&](int i, int j) { return static_cast<std::int32_t>(i + (nx + 1) * j); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::int32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if ((i + j) % 2 == 0) {
        triangles->push_back(Triangle{{a, b, c}});
        triangles->push_back(Triangle{{a, c, d}});
      } else {
        triangles->push_back(Triangle{{a, b, d}});
        triangles->push_back(Triangle{{b, c, d}});
      }
    }
}

Result<PlateSolution> solve_plate(const PlateProblem& p) {
  const std::string where = "plate";
  const Material& mat = p.material;
  if (!(mat.young_modulus > 0.0) || !(mat.thickness > 0.0) || !(mat.poisson_ratio > -1.0) ||
      !(mat.poisson_ratio < 0.5)) {
    return make_error(where, "plate material needs E > 0, thickness > 0 and -1 < nu < 0.5");
  }
  const auto nn = static_cast<std::int32_t>(p.nodes.size());
  if (nn < 3 || p.triangles.empty()) return make_error(where, "plate mesh is empty");

  // Edge dofs: one per unique edge; the edge's normal is the (b - a) direction turned by -90 deg,
  // with a < b, so both neighbouring triangles agree on its sign.
  std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> edge_id;
  std::vector<std::pair<std::int32_t, std::int32_t>> edges;
  std::vector<std::array<std::int32_t, 3>> tri_edges(p.triangles.size());
  for (std::size_t t = 0; t < p.triangles.size(); ++t) {
    const auto& v = p.triangles[t].v;
    for (int k = 0; k < 3; ++k) {
      if (v[k] < 0 || v[k] >= nn) return make_error(where, "triangle " + std::to_string(t) + " has a bad node index");
    }
    for (int k = 0; k < 3; ++k) {
      std::int32_t a = v[(k + 1) % 3], b = v[(k + 2) % 3];
      if (a > b) std::swap(a, b);
      auto [it, inserted] = edge_id.try_emplace({a, b}, static_cast<std::int32_t>(edges.size()));
      if (inserted) edges.push_back({a, b});
      tri_edges[t][k] = it->second;
    }
  }
  const auto ne = static_cast<std::int32_t>(edges.size());
  const std::int32_t ndof = nn + ne;

  // constrained dofs
  std::vector<char> fixed(static_cast<std::size_t>(ndof), 0), clamped(static_cast<std::size_t>(nn), 0);
  for (std::int32_t c : p.clamped_nodes) {
    if (c < 0 || c >= nn) return make_error(where, "clamped node out of range");
    fixed[c] = 1;
    clamped[c] = 1;
  }
  for (std::int32_t s : p.supported_nodes) {
    if (s < 0 || s >= nn) return make_error(where, "supported node out of range");
    fixed[s] = 1;
  }
  for (std::int32_t e = 0; e < ne; ++e) {
    if (clamped[edges[e].first] && clamped[edges[e].second]) fixed[nn + e] = 1;
  }
  std::vector<std::int32_t> eq(static_cast<std::size_t>(ndof), -1);
  std::int32_t neq = 0;
  for (std::int32_t d = 0; d < ndof; ++d)
    if (!fixed[d]) eq[d] = neq++;
  if (neq == 0) return make_error(where, "every plate dof is constrained");

  const double D = plate_bending_stiffness(mat), nu = mat.poisson_ratio;
  Eigen::Matrix3d Db;
  Db << 1.0, nu, 0.0, nu, 1.0, 0.0, 0.0, 0.0, 0.5 * (1.0 - nu);
  Db *= D;

  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(p.triangles.size() * 36);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(neq);
  for (std::size_t t = 0; t < p.triangles.size(); ++t) {
    const auto& v = p.triangles[t].v;
    const Vec3 c = (p.nodes[v[0]] + p.nodes[v[1]] + p.nodes[v[2]]) / 3.0;
    Eigen::Vector2d x[3];
    for (int k = 0; k < 3; ++k) x[k] << p.nodes[v[k]].x - c.x, p.nodes[v[k]].y - c.y;
    const double area2 = (x[1] - x[0]).x() * (x[2] - x[0]).y() - (x[1] - x[0]).y() * (x[2] - x[0]).x();
    const double area = 0.5 * std::abs(area2);
    const double h2 = (x[1] - x[0]).squaredNorm() + (x[2] - x[0]).squaredNorm();
    if (!(area > 1e-12 * h2)) return make_error(where, "triangle " + std::to_string(t) + " is degenerate");
    // dof functionals applied to the monomials 1, x, y, x^2, xy, y^2
    Eigen::Matrix<double, 6, 6> C;
    Eigen::Vector2d mid[3];
    for (int k = 0; k < 3; ++k) {
      const double px = x[k].x(), py = x[k].y();
      C.row(k) << 1.0, px, py, px * px, px * py, py * py;
    }
    std::array<std::int32_t, 6> dof{};
    for (int k = 0; k < 3; ++k) {
      const auto& ed = edges[tri_edges[t][k]];
      const Vec3 pa = p.nodes[ed.first], pb = p.nodes[ed.second];
      Eigen::Vector2d n(pb.y - pa.y, -(pb.x - pa.x));
      n.normalize();
      mid[k] = 0.5 * (x[(k + 1) % 3] + x[(k + 2) % 3]);
      const double mx = mid[k].x(), my = mid[k].y();
      C.row(3 + k) << 0.0, n.x(), n.y(), 2.0 * mx * n.x(), my * n.x() + mx * n.y(), 2.0 * my * n.y();
      dof[k] = v[k];
      dof[3 + k] = nn + tri_edges[t][k];
    }
    const Eigen::Matrix<double, 6, 6> Ci = C.inverse();  // coefficients = Ci * dofs
    Eigen::Matrix<double, 3, 6> B;
    B.row(0) = 2.0 * Ci.row(3);  // w_xx
    B.row(1) = 2.0 * Ci.row(5);  // w_yy
    B.row(2) = 2.0 * Ci.row(4);  // 2 w_xy
    const Eigen::Matrix<double, 6, 6> K = area * B.transpose() * Db * B;
    // consistent pressure load: p * integral of each shape function (midpoint rule, exact for P2)
    Eigen::Matrix<double, 6, 1> phi_int = Eigen::Matrix<double, 6, 1>::Zero();
    for (int k = 0; k < 3; ++k) {
      const double mx = mid[k].x(), my = mid[k].y();
      Eigen::Matrix<double, 6, 1> phi;
      phi << 1.0, mx, my, mx * mx, mx * my, my * my;
      phi_int += phi * (area / 3.0);
    }
    const Eigen::Matrix<double, 6, 1> fe = p.pressure * (Ci.transpose() * phi_int);
    for (int i = 0; i < 6; ++i) {
      const std::int32_t ri = eq[dof[i]];
      if (ri < 0) continue;
      f[ri] += fe[i];
      for (int j = 0; j < 6; ++j) {
        const std::int32_t cj = eq[dof[j]];
        if (cj >= 0) trip.emplace_back(ri, cj, K(i, j));
      }
    }
  }
  for (const PlateLoad& l : p.point_loads) {
    if (l.node < 0 || l.node >= nn) return make_error(where, "point load node out of range");
    if (eq[l.node] >= 0) f[eq[l.node]] += l.force;
  }
  Eigen::SparseMatrix<double> A(neq, neq);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  if (ldlt.info() != Eigen::Success) return make_error(where, "plate system is singular (add supports)");
  // rigid-body modes show up as (near-)zero pivots rather than a failed factorisation
  const Eigen::VectorXd piv = ldlt.vectorD().cwiseAbs();
  if (!(piv.minCoeff() > 1e-10 * piv.maxCoeff())) {
    return make_error(where, "plate system is singular (add supports)");
  }
  const Eigen::VectorXd u = ldlt.solve(f);
  if (!u.allFinite()) return make_error(where, "plate system is singular (add supports)");
  // a singular system factorises with a zero pivot: check the residual
  if ((A * u - f).norm() > 1e-6 * std::max(f.norm(), 1e-300)) {
    return make_error(where, "plate system is singular (add supports)");
  }
  PlateSolution s;
  s.deflection.assign(static_cast<std::size_t>(nn), 0.0);
  s.bending_stiffness = D;
  s.dof_count = ndof;
  for (std::int32_t i = 0; i < nn; ++i) {
    s.deflection[i] = eq[i] >= 0 ? u[eq[i]] : 0.0;
    if (std::abs(s.deflection[i]) > s.max_abs_deflection) {
      s.max_abs_deflection = std::abs(s.deflection[i]);
      s.max_node = i;
    }
  }
  return s;
}

}  // namespace trocar
