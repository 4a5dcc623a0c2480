// Quadratic (10-node, isoparametric) tetrahedra of the reference FEM: shape functions, quadrature
// rules, the two builders (from a 4-node mesh, from explicit T10 connectivity), HRZ mass lumping
// and the consistent integration of face tractions (also used for linear models by
// fem_add_face_load).
#include <algorithm>
#include <cmath>
#include <string>

#include "fem_internal.h"
#include "trocar/fem.h"

namespace trocar {
namespace fem_detail {

namespace {

// Corner pairs of the six T10 edges in the order of the mid-edge entries 4..9 (VTK order); used
// by the shape functions and the builders below.
constexpr int kEdge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};

// 4-point rule: barycentric coordinates (5 + 3 sqrt5)/20 and (5 - sqrt5)/20
constexpr double kA4 = 0.5854101966249685, kB4 = 0.1381966011250105;
constexpr TetQuadPoint kRule4[4] = {{{kA4, kB4, kB4, kB4}, 0.25},
                                    {{kB4, kA4, kB4, kB4}, 0.25},
                                    {{kB4, kB4, kA4, kB4}, 0.25},
                                    {{kB4, kB4, kB4, kA4}, 0.25}};

// Keast (1986) rule #6, 15 points, degree 5, all weights positive. Weights here are volume
// fractions (Keast's values times 6). Checked offline to integrate every monomial of degree <= 5
// to round-off; tests/fem sees it through the HRZ masses of a straight T10 (degree-4 integrands).
constexpr double kW0 = 0.181702068582535114, kW1 = 0.0361607142857142958,
                 kW2 = 0.0698714945161738452, kW3 = 0.0656948493683187204;
constexpr double kT = 1.0 / 3.0, kP = 1.0 / 11.0, kQ = 8.0 / 11.0;
constexpr double kC = 0.0665501535736642813, kD = 0.5 - kC;
constexpr TetQuadPoint kRule15[15] = {
    {{0.25, 0.25, 0.25, 0.25}, kW0}, {{0.0, kT, kT, kT}, kW1}, {{kT, 0.0, kT, kT}, kW1},
    {{kT, kT, 0.0, kT}, kW1},        {{kT, kT, kT, 0.0}, kW1}, {{kQ, kP, kP, kP}, kW2},
    {{kP, kQ, kP, kP}, kW2},         {{kP, kP, kQ, kP}, kW2},  {{kP, kP, kP, kQ}, kW2},
    {{kC, kC, kD, kD}, kW3},         {{kC, kD, kC, kD}, kW3},  {{kC, kD, kD, kC}, kW3},
    {{kD, kC, kC, kD}, kW3},         {{kD, kC, kD, kC}, kW3},  {{kD, kD, kC, kC}, kW3},
};

// Jacobian dx/dxi of the T10 map with nodes `x` at barycentric point L.
Eigen::Matrix3d t10_jacobian(const Vec3* const x[10], const double dN[10][3]) {
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 10; ++i)
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < 3; ++k) J(a, k) += (*x[i])[a] * dN[i][k];
  return J;
}

}  // namespace

void t10_shape(const double L[4], double N[10]) {
  for (int i = 0; i < 4; ++i) N[i] = L[i] * (2.0 * L[i] - 1.0);
  for (int k = 0; k < 6; ++k) N[4 + k] = 4.0 * L[kEdge[k][0]] * L[kEdge[k][1]];
}

std::span<const TetQuadPoint> tet_rule4() {
  return kRule4;
}
std::span<const TetQuadPoint> tet_rule15() {
  return kRule15;
}

void t10_shape_derivatives(const double L[4], double dN[10][3]) {
  // N depends on L0..L3 with L0 = 1 - xi - eta - zeta, L1 = xi, L2 = eta, L3 = zeta, so
  // dN/dxi_k = dN/dL_k - dN/dL_0 (k = 1..3).
  double dL[10][4] = {};
  for (int i = 0; i < 4; ++i) dL[i][i] = 4.0 * L[i] - 1.0;
  for (int k = 0; k < 6; ++k) {
    dL[4 + k][kEdge[k][0]] = 4.0 * L[kEdge[k][1]];
    dL[4 + k][kEdge[k][1]] = 4.0 * L[kEdge[k][0]];
  }
  for (int i = 0; i < 10; ++i)
    for (int k = 0; k < 3; ++k) dN[i][k] = dL[i][k + 1] - dL[i][0];
}

bool t10_inverted(const FemModel& m, std::size_t e, std::span<const Vec3> x) {
  const Vec3* xs[10];
  for (int i = 0; i < 10; ++i) xs[i] = &x[m.tet10[e][i]];
  for (const TetQuadPoint& q : kRule15) {
    double dN[10][3];
    t10_shape_derivatives(q.L, dN);
    if (!(t10_jacobian(xs, dN).determinant() > 0.0)) return true;
  }
  return false;
}

}  // namespace fem_detail

using fem_detail::TetQuadPoint;

namespace {

// Element integrals of one T10: stiffness, volume, HRZ mass shares, centroid gradients. Returns
// false if det J <= 0 at a point of the 15-point rule (or of the stiffness rule).
bool integrate_t10(const FemModel& m, const std::array<std::int32_t, 10>& t,
                   std::array<double, 900>* K, double* volume, std::array<double, 10>* mass_share,
                   std::array<Vec3, 10>* centroid_grad) {
  const Vec3* X[10];
  for (int i = 0; i < 10; ++i) X[i] = &m.node_rest_pos[t[i]];
  // Straight-sided elements have a constant Jacobian and a quadratic B^T D B: the 4-point rule is
  // exact. Curved ones (boundary mid-edge nodes moved) have a rational integrand: 15 points.
  bool straight = true;
  for (int k = 0; k < 6; ++k) {
    const Vec3& a = *X[fem_detail::kEdge[k][0]];
    const Vec3& b = *X[fem_detail::kEdge[k][1]];
    if (norm(*X[4 + k] - (a + b) * 0.5) > 1e-12 * norm(b - a)) straight = false;
  }
  // volume, HRZ diagonal and the Jacobian check on the 15-point rule
  double vol = 0.0;
  std::array<double, 10> diag{};
  for (const TetQuadPoint& q : fem_detail::tet_rule15()) {
    double dN[10][3];
    fem_detail::t10_shape_derivatives(q.L, dN);
    const Eigen::Matrix3d J = fem_detail::t10_jacobian(X, dN);
    const double det = J.determinant();
    if (!(det > 0.0) || !std::isfinite(det)) return false;
    const double dv = q.w * det / 6.0;  // reference tet volume 1/6
    vol += dv;
    double N[10];
    fem_detail::t10_shape(q.L, N);
    for (int i = 0; i < 10; ++i) diag[i] += dv * N[i] * N[i];
  }
  *volume = vol;
  // HRZ lumping: m_i proportional to the consistent-mass diagonal int N_i^2 dV, scaled so the
  // element keeps its mass. Straight T10: 1/36 of the element mass per corner, 4/27 per mid-edge
  // node. (Row-sum lumping would give each corner int N_i dV = -V/20: negative masses.)
  double dsum = 0.0;
  for (double d : diag) dsum += d;
  for (int i = 0; i < 10; ++i) (*mass_share)[i] = diag[i] / dsum;

  const double lambda = m.lambda, mu = m.mu;
  K->fill(0.0);
  const auto rule = straight ? fem_detail::tet_rule4() : fem_detail::tet_rule15();
  for (const TetQuadPoint& q : rule) {
    double dN[10][3];
    fem_detail::t10_shape_derivatives(q.L, dN);
    const Eigen::Matrix3d J = fem_detail::t10_jacobian(X, dN);
    const double det = J.determinant();
    if (!(det > 0.0)) return false;
    const Eigen::Matrix3d Jinv = J.inverse();
    Vec3 g[10];  // grad N_i = J^-T dN_i/dxi, 1/m
    for (int i = 0; i < 10; ++i)
      for (int a = 0; a < 3; ++a)
        g[i][a] = Jinv(0, a) * dN[i][0] + Jinv(1, a) * dN[i][1] + Jinv(2, a) * dN[i][2];
    const double dv = q.w * det / 6.0;
    // K_ij^{ab} += dV (lambda g_i^a g_j^b + mu g_i^b g_j^a + mu delta_ab g_i.g_j)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) {
        const double gg = dot(g[i], g[j]);
        for (int b = 0; b < 3; ++b)
          for (int a = 0; a < 3; ++a) {
            double v = lambda * g[i][a] * g[j][b] + mu * g[i][b] * g[j][a];
            if (a == b) v += mu * gg;
            (*K)[(3 * j + b) * 30 + (3 * i + a)] += dv * v;
          }
      }
  }
  // centroid gradients for the corotational rotation
  {
    const double Lc[4] = {0.25, 0.25, 0.25, 0.25};
    double dN[10][3];
    fem_detail::t10_shape_derivatives(Lc, dN);
    const Eigen::Matrix3d J = fem_detail::t10_jacobian(X, dN);
    if (!(J.determinant() > 0.0)) return false;
    const Eigen::Matrix3d Jinv = J.inverse();
    for (int i = 0; i < 10; ++i)
      for (int a = 0; a < 3; ++a)
        (*centroid_grad)[i][a] =
            Jinv(0, a) * dN[i][0] + Jinv(1, a) * dN[i][1] + Jinv(2, a) * dN[i][2];
  }
  return true;
}


}  // namespace

Result<FemModel> build_fem_model_t10(const std::vector<Vec3>& nodes,
                                     const std::vector<std::array<std::int32_t, 10>>& tets10,
                                     const Material& material,
                                     const std::vector<std::int32_t>& fixed_nodes,
                                     const std::string& name) {
  if (auto v = validate_material(material); !v) return make_error(name, v.error().message());
  if (nodes.empty() || tets10.empty())
    return make_error(name, "FEM model needs nodes and tetrahedra");
  const auto nn = static_cast<std::int32_t>(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!is_finite(nodes[i]))
      return make_error(name, "node " + std::to_string(i) + " is not finite");
  }
  FemModel m = fem_detail::model_with_nodes(nodes, material, name);
  m.element_order = FemElementOrder::kQuadratic;
  m.tet10 = tets10;
  const std::size_t ne = tets10.size();
  m.tets.resize(ne);
  m.tet_volume.resize(ne);
  m.tet_grad.resize(ne);
  m.tet10_stiffness.resize(ne);
  m.tet10_centroid_grad.resize(ne);
  const double bbox = fem_detail::bbox_diagonal(nodes);
  for (std::size_t e = 0; e < ne; ++e) {
    auto& t = m.tet10[e];
    for (int k = 0; k < 10; ++k) {
      if (t[k] < 0 || t[k] >= nn) {
        return make_error(name, "tetrahedron " + std::to_string(e) + " has a bad node index");
      }
    }
    double vol = fem_detail::signed_volume(nodes[t[0]], nodes[t[1]], nodes[t[2]], nodes[t[3]]);
    if (vol < 0.0) {
      // swapping corners 2 and 3 maps the edges 12 <-> 13 and 20 <-> 03 (entries 5 <-> 8, 6 <-> 7)
      std::swap(t[2], t[3]);
      std::swap(t[5], t[8]);
      std::swap(t[6], t[7]);
      vol = -vol;
    }
    if (!(vol > 1e-15 * bbox * bbox * bbox)) {
      return make_error(name, "tetrahedron " + std::to_string(e) + " has zero volume");
    }
    m.tets[e] = Tetrahedron{{t[0], t[1], t[2], t[3]}};
    m.tet_grad[e] =
        fem_detail::shape_gradients(nodes[t[0]], nodes[t[1]], nodes[t[2]], nodes[t[3]], vol);
  }
  // edge -> mid-edge node, shared by all elements around the edge
  m.edge_nodes.reserve(ne * 6);
  for (const auto& t : m.tet10) {
    for (int k = 0; k < 6; ++k) {
      const std::int32_t a = t[fem_detail::kEdge[k][0]], b = t[fem_detail::kEdge[k][1]];
      m.edge_nodes.push_back({std::min(a, b), std::max(a, b), t[4 + k]});
    }
  }
  auto key_less = [](const FemEdgeNode& x, const FemEdgeNode& y) {
    return x.a != y.a ? x.a < y.a : (x.b != y.b ? x.b < y.b : x.mid < y.mid);
  };
  std::sort(m.edge_nodes.begin(), m.edge_nodes.end(), key_less);
  std::size_t out = 0;
  for (std::size_t i = 0; i < m.edge_nodes.size(); ++i) {
    const FemEdgeNode& en = m.edge_nodes[i];
    if (out > 0 && m.edge_nodes[out - 1].a == en.a && m.edge_nodes[out - 1].b == en.b) {
      if (m.edge_nodes[out - 1].mid != en.mid) {
        return make_error(name, "edge (" + std::to_string(en.a) + ", " + std::to_string(en.b) +
                                    ") has two different mid-edge nodes (non-conforming mesh)");
      }
      continue;
    }
    m.edge_nodes[out++] = en;
  }
  m.edge_nodes.resize(out);

  for (std::size_t e = 0; e < ne; ++e) {
    std::array<double, 10> share{};
    double vol = 0.0;
    if (!integrate_t10(m, m.tet10[e], &m.tet10_stiffness[e], &vol, &share,
                       &m.tet10_centroid_grad[e])) {
      return make_error(name, "quadratic tetrahedron " + std::to_string(e) +
                                  " has a zero or negative Jacobian at a quadrature point "
                                  "(inverted, or a mid-edge node moved too far)");
    }
    m.tet_volume[e] = vol;
    for (int k = 0; k < 10; ++k) m.node_mass[m.tet10[e][k]] += material.density * vol * share[k];
  }
  for (std::int32_t f : fixed_nodes) {
    if (f < 0 || f >= nn)
      return make_error(name, "fixed node " + std::to_string(f) + " out of range");
    m.node_kind[f] = NodeKind::kPinned;
  }
  m.surface_triangles = fem_detail::boundary_faces(m.tets);
  return m;
}

Result<FemModel> build_fem_model_quadratic(const std::vector<Vec3>& nodes,
                                           const std::vector<Tetrahedron>& tets,
                                           const Material& material,
                                           const std::vector<std::int32_t>& fixed_nodes,
                                           const std::string& name,
                                           const FemQuadraticOptions& options) {
  if (nodes.empty() || tets.empty())
    return make_error(name, "FEM model needs nodes and tetrahedra");
  const auto nn = static_cast<std::int32_t>(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!is_finite(nodes[i]))
      return make_error(name, "node " + std::to_string(i) + " is not finite");
  }
  std::vector<Tetrahedron> corner = tets;
  for (std::size_t e = 0; e < corner.size(); ++e) {
    Tetrahedron& t = corner[e];
    for (int k = 0; k < 4; ++k) {
      if (t.v[k] < 0 || t.v[k] >= nn) {
        return make_error(name, "tetrahedron " + std::to_string(e) + " has a bad node index");
      }
    }
    // orient the corners first, so the mid-edge entries are generated in the final order
    if (fem_detail::signed_volume(nodes[t.v[0]], nodes[t.v[1]], nodes[t.v[2]], nodes[t.v[3]]) <
        0.0) {
      std::swap(t.v[2], t.v[3]);
    }
  }
  std::vector<bool> pinned(nodes.size(), false);
  for (std::int32_t f : fixed_nodes) {
    if (f < 0 || f >= nn)
      return make_error(name, "fixed node " + std::to_string(f) + " out of range");
    pinned[f] = true;
  }
  // unique edges, numbered after the corner nodes
  std::vector<std::pair<std::int32_t, std::int32_t>> edges;
  edges.reserve(corner.size() * 6);
  for (const Tetrahedron& t : corner)
    for (const auto& ed : fem_detail::kEdge) {
      const std::int32_t a = t.v[ed[0]], b = t.v[ed[1]];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  auto edge_index = [&](std::int32_t a, std::int32_t b) {
    const auto key = std::make_pair(std::min(a, b), std::max(a, b));
    return static_cast<std::int32_t>(std::lower_bound(edges.begin(), edges.end(), key) -
                                     edges.begin());
  };
  std::vector<bool> boundary_edge(edges.size(), false);
  for (const Triangle& f : fem_detail::boundary_faces(corner))
    for (int k = 0; k < 3; ++k) boundary_edge[edge_index(f.v[k], f.v[(k + 1) % 3])] = true;

  std::vector<Vec3> all = nodes;
  all.reserve(nodes.size() + edges.size());
  std::vector<std::int32_t> fixed = fixed_nodes;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const Vec3& a = nodes[edges[k].first];
    const Vec3& b = nodes[edges[k].second];
    Vec3 p = (a + b) * 0.5;
    if (boundary_edge[k] && options.place_boundary_midnode) {
      p = options.place_boundary_midnode(p, a, b);
      if (!is_finite(p)) {
        return make_error(name, "boundary mid-edge node of edge (" +
                                    std::to_string(edges[k].first) + ", " +
                                    std::to_string(edges[k].second) + ") is not finite");
      }
    }
    all.push_back(p);
    // an edge between two clamped corners lies in the clamp: its mid-edge node is clamped too
    if (pinned[edges[k].first] && pinned[edges[k].second])
      fixed.push_back(nn + static_cast<std::int32_t>(k));
  }
  std::vector<std::array<std::int32_t, 10>> t10(corner.size());
  for (std::size_t e = 0; e < corner.size(); ++e) {
    const Tetrahedron& t = corner[e];
    for (int k = 0; k < 4; ++k) t10[e][k] = t.v[k];
    for (int k = 0; k < 6; ++k)
      t10[e][4 + k] = nn + edge_index(t.v[fem_detail::kEdge[k][0]], t.v[fem_detail::kEdge[k][1]]);
  }
  return build_fem_model_t10(all, t10, material, fixed, name);
}

void fem_add_face_load(const FemModel& model, const Triangle& face,
                       const FemTractionField& traction, std::span<Vec3> f) {
  const auto nn = model.node_count();
  for (int k = 0; k < 3; ++k)
    if (face.v[k] < 0 || face.v[k] >= nn) return;
  const bool quadratic = model.element_order == FemElementOrder::kQuadratic;
  // nodes: corners a, b, c, then (quadratic) the mid-edge nodes of ab, bc, ca
  std::int32_t id[6] = {face.v[0], face.v[1], face.v[2], -1, -1, -1};
  const int count = quadratic ? 6 : 3;
  if (quadratic) {
    for (int k = 0; k < 3; ++k) {
      id[3 + k] = fem_mid_edge_node(model, face.v[k], face.v[(k + 1) % 3]);
      if (id[3 + k] < 0) return;  // not a face of this model
    }
  }
  // Radon's 7-point degree-5 rule on the triangle (barycentric; weights sum to 1). For a
  // quadratic face n dA is a degree-2 polynomial, so pressure and linear fields are integrated
  // exactly.
  const double r15 = std::sqrt(15.0);
  const double a1 = (6.0 - r15) / 21.0, a2 = (6.0 + r15) / 21.0;
  const double w1 = (155.0 - r15) / 1200.0, w2 = (155.0 + r15) / 1200.0;
  const double pts[7][4] = {{1.0 / 3, 1.0 / 3, 1.0 / 3, 9.0 / 40},
                            {a1, a1, 1 - 2 * a1, w1},
                            {a1, 1 - 2 * a1, a1, w1},
                            {1 - 2 * a1, a1, a1, w1},
                            {a2, a2, 1 - 2 * a2, w2},
                            {a2, 1 - 2 * a2, a2, w2},
                            {1 - 2 * a2, a2, a2, w2}};
  for (const auto& q : pts) {
    const double L[3] = {q[0], q[1], q[2]};
    double N[6], Ns[6], Nt[6];  // values and derivatives along s = L1, t = L2 (L0 = 1 - s - t)
    if (quadratic) {
      for (int k = 0; k < 3; ++k) N[k] = L[k] * (2.0 * L[k] - 1.0);
      for (int k = 0; k < 3; ++k) N[3 + k] = 4.0 * L[k] * L[(k + 1) % 3];
      const double d0 = 4.0 * L[0] - 1.0, d1 = 4.0 * L[1] - 1.0, d2 = 4.0 * L[2] - 1.0;
      Ns[0] = -d0;
      Ns[1] = d1;
      Ns[2] = 0.0;
      Nt[0] = -d0;
      Nt[1] = 0.0;
      Nt[2] = d2;
      // N3 = 4 L0 L1, N4 = 4 L1 L2, N5 = 4 L2 L0
      Ns[3] = 4.0 * (L[0] - L[1]);
      Nt[3] = -4.0 * L[1];
      Ns[4] = 4.0 * L[2];
      Nt[4] = 4.0 * L[1];
      Ns[5] = -4.0 * L[2];
      Nt[5] = 4.0 * (L[0] - L[2]);
    } else {
      for (int k = 0; k < 3; ++k) N[k] = L[k];
      Ns[0] = -1.0;
      Ns[1] = 1.0;
      Ns[2] = 0.0;
      Nt[0] = -1.0;
      Nt[1] = 0.0;
      Nt[2] = 1.0;
    }
    Vec3 x, xs, xt;
    for (int k = 0; k < count; ++k) {
      const Vec3& X = model.node_rest_pos[id[k]];
      x += X * N[k];
      xs += X * Ns[k];
      xt += X * Nt[k];
    }
    const Vec3 n2 = cross(xs, xt);  // dA / (ds dt) times the unit normal
    const double jac = norm(n2);
    if (!(jac > 0.0)) continue;
    const Vec3 tr = traction(x, n2 / jac);
    const double dA = 0.5 * q[3] * jac;  // reference triangle area 1/2
    for (int k = 0; k < count; ++k) f[id[k]] += tr * (N[k] * dA);
  }
}

std::int32_t fem_mid_edge_node(const FemModel& model, std::int32_t a, std::int32_t b) {
  if (a > b) std::swap(a, b);
  const auto it =
      std::lower_bound(model.edge_nodes.begin(), model.edge_nodes.end(), FemEdgeNode{a, b, 0},
                       [](const FemEdgeNode& x, const FemEdgeNode& y) {
                         return x.a != y.a ? x.a < y.a : x.b < y.b;
                       });
  if (it == model.edge_nodes.end() || it->a != a || it->b != b) return -1;
  return it->mid;
}

}  // namespace trocar
