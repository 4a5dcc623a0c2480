// 3D parameterization (Wang 2005, Ch. 7): dispatch, influence volumes, residuals, closed forms for
// the cubic and BCC lattices, and the naive baseline. The unstructured tet solve is in
// param_3d_tet.cpp.
//
// Reading of the text used here (checked by hand, see docs/thesis-validation.md, "3D (Ch. 7)"):
//  - (7.59) stiffness condition: (1/12) sum_i k_i U_i^2 = E V_m at every node (no preload, P = 0,
//    rest length L = U).
//  - Interior node of the cubic lattice (spacing h, V_m = h^3): 6 edges U = h, 12 face diagonals
//    U^2 = 2h^2, 8 body diagonals U^2 = 3h^2, so sum k U^2 = 6h^2 (k1 + 4k2 + 4k3) and (7.59)
//    gives k1 + 4k2 + 4k3 = 2Eh. The printed (7.70) has 4Eh (what one gets counting only one
//    spring of each +/- pair); Scheme::kWangCh7Printed keeps it, the default uses 2Eh.
//  - (7.69) 3k1 - 3k2 - 8k3 = 0 is the cubic isotropy condition C11 - C12 = 2 C44 with
//    C11 = (k1 + 2k2 + 4k3/3)/h, C12 = C44 = (k2 + 4k3/3)/h (bond-sum homogenization).
//  - Boundary rule of Sec. 7.3: a spring gets (number of cells that contain it) / (number of
//    cells that contain it in the interior) of the interior constant: i/4 for edges, i/2 for face
//    diagonals, 1 for body diagonals. The same per-cell rule is used for the BCC tets (an interior
//    axis edge lies in 4 tets, an interior centre-corner edge in 6).
#include "trocar/param_3d.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <unordered_map>

#include "param_3d_internal.h"

namespace trocar {
namespace param3d {

const SymComponent kSymComponents[15] = {
    {{0, 0, 0, 0}, 1, 3}, {{1, 1, 1, 1}, 1, 3}, {{2, 2, 2, 2}, 1, 3},
    {{0, 0, 1, 1}, 6, 1}, {{0, 0, 2, 2}, 6, 1}, {{1, 1, 2, 2}, 6, 1},
    {{0, 0, 0, 1}, 4, 0}, {{0, 0, 0, 2}, 4, 0}, {{1, 1, 1, 0}, 4, 0},
    {{1, 1, 1, 2}, 4, 0}, {{2, 2, 2, 0}, 4, 0}, {{2, 2, 2, 1}, 4, 0},
    {{0, 0, 1, 2}, 12, 0}, {{1, 1, 0, 2}, 12, 0}, {{2, 2, 0, 1}, 12, 0},
};

double monomial(const SymComponent& c, const Vec3& e) {
  return e[c.idx[0]] * e[c.idx[1]] * e[c.idx[2]] * e[c.idx[3]];
}

NodeSprings node_springs(const TissueModel& model) {
  NodeSprings adj;
  const std::size_t n = model.node_rest_pos.size();
  adj.offset.assign(n + 1, 0);
  for (const auto& s : model.spring_nodes) {
    ++adj.offset[static_cast<std::size_t>(s.a) + 1];
    ++adj.offset[static_cast<std::size_t>(s.b) + 1];
  }
  for (std::size_t i = 0; i < n; ++i) adj.offset[i + 1] += adj.offset[i];
  adj.spring.assign(static_cast<std::size_t>(adj.offset[n]), 0);
  std::vector<std::int32_t> fill(adj.offset.begin(), adj.offset.end() - 1);
  for (std::int32_t s = 0; s < model.spring_count(); ++s) {
    const auto e = model.spring_nodes[static_cast<std::size_t>(s)];
    adj.spring[static_cast<std::size_t>(fill[static_cast<std::size_t>(e.a)]++)] = s;
    adj.spring[static_cast<std::size_t>(fill[static_cast<std::size_t>(e.b)]++)] = s;
  }
  return adj;
}

Vec3 spring_direction(const TissueModel& model, std::int32_t s, std::int32_t m) {
  const auto e = model.spring_nodes[static_cast<std::size_t>(s)];
  const std::int32_t other = e.a == m ? e.b : e.a;
  const Vec3 d = model.node_rest_pos[static_cast<std::size_t>(other)] -
                 model.node_rest_pos[static_cast<std::size_t>(m)];
  return d / norm(d);
}

int scale_to_stiffness_targets(TissueModel& model, const NodeSprings& adj,
                               const std::vector<double>& target, double* residual) {
  // Symmetric Sinkhorn-Knopp: s_m <- sqrt(s_m * t_m / sum_j s_j a_mj), a_mj = k_mj U_mj^2.
  // Converges for the non-bipartite graphs of tet meshes; k >= 0 is preserved.
  const std::size_t n = model.node_rest_pos.size();
  std::vector<double> s(n, 1.0), row(n, 0.0);
  auto row_sums = [&]() {
    std::fill(row.begin(), row.end(), 0.0);
    for (std::size_t e = 0; e < model.spring_nodes.size(); ++e) {
      const auto [a, b] = model.spring_nodes[e];
      const double U = model.spring_rest_length[e];
      const double w = model.spring_stiffness[e] * U * U;
      row[static_cast<std::size_t>(a)] += w * s[static_cast<std::size_t>(b)];
      row[static_cast<std::size_t>(b)] += w * s[static_cast<std::size_t>(a)];
    }
  };
  (void)adj;
  int sweep = 0;
  double worst = 0.0;
  for (; sweep < 5000; ++sweep) {
    row_sums();
    worst = 0.0;
    for (std::size_t m = 0; m < n; ++m) {
      if (!(target[m] > 0.0) || !(row[m] > 0.0)) continue;
      worst = std::max(worst, std::abs(s[m] * row[m] - target[m]) / target[m]);
    }
    if (worst < 1e-13) break;
    for (std::size_t m = 0; m < n; ++m) {
      if (!(target[m] > 0.0) || !(row[m] > 0.0)) continue;
      s[m] = std::sqrt(s[m] * target[m] / row[m]);
    }
  }
  for (std::size_t e = 0; e < model.spring_nodes.size(); ++e) {
    const auto [a, b] = model.spring_nodes[e];
    model.spring_stiffness[e] *= s[static_cast<std::size_t>(a)] * s[static_cast<std::size_t>(b)];
  }
  if (residual) *residual = worst;
  return sweep;
}

}  // namespace param3d

namespace {

using param3d::kSymComponents;

constexpr double kSqrt2 = 1.4142135623730951;
constexpr double kSqrt3 = 1.7320508075688772;

bool close_rel(double a, double b, double rel = 1e-6) { return std::abs(a - b) <= rel * std::abs(b); }

// Number of coordinate axes along which d is (numerically) non-zero, or -1 if d is not a lattice
// direction of the kind (+-1, 0, 0), (+-1, +-1, 0), (+-1, +-1, +-1) times h.
int lattice_direction_class(const Vec3& d, double h) {
  int nonzero = 0;
  for (int a = 0; a < 3; ++a) {
    const double c = std::abs(d[a]) / h;
    if (c < 1e-6) continue;
    if (std::abs(c - 1.0) > 1e-6) return -1;
    ++nonzero;
  }
  return nonzero;
}

// Structured cubic lattice description recovered from geometry: integer grid coordinates.
struct CubicInfo {
  bool ok = false;
  double h = 0.0;
  Vec3 origin;
  std::vector<std::array<int, 3>> grid;  // per node
  bool face_diagonals = false, body_diagonals = false;
};

CubicInfo detect_cubic(const TissueModel& model) {
  CubicInfo info;
  if (!model.tetrahedra.empty() || model.spring_nodes.empty()) return info;
  double h = std::numeric_limits<double>::infinity();
  for (double L : model.spring_rest_length) h = std::min(h, L);
  if (!(h > 0.0)) return info;
  Vec3 lo = model.node_rest_pos.front();
  for (const Vec3& p : model.node_rest_pos) {
    lo.x = std::min(lo.x, p.x);
    lo.y = std::min(lo.y, p.y);
    lo.z = std::min(lo.z, p.z);
  }
  info.grid.resize(model.node_rest_pos.size());
  for (std::size_t i = 0; i < model.node_rest_pos.size(); ++i) {
    const Vec3 q = (model.node_rest_pos[i] - lo) / h;
    for (int a = 0; a < 3; ++a) {
      const double r = std::round(q[a]);
      if (std::abs(q[a] - r) > 1e-6) return info;
      info.grid[i][static_cast<std::size_t>(a)] = static_cast<int>(r);
    }
  }
  bool any3d = false;
  for (std::size_t s = 0; s < model.spring_nodes.size(); ++s) {
    const auto [a, b] = model.spring_nodes[s];
    const Vec3 d = model.node_rest_pos[static_cast<std::size_t>(b)] -
                   model.node_rest_pos[static_cast<std::size_t>(a)];
    const int cls = lattice_direction_class(d, h);
    if (cls < 1) return info;
    if (cls == 2) info.face_diagonals = true;
    if (cls == 3) info.body_diagonals = true;
    if (std::abs(d.z) > 1e-6 * h) any3d = true;
  }
  if (!any3d) return info;
  info.ok = true;
  info.h = h;
  info.origin = lo;
  return info;
}

// BCC lattice (build_bcc_lattice): axis springs of length h along x, y or z, centre-corner springs
// of length sqrt(3) h / 2, and boundary face diagonals of length sqrt(2) h.
struct BccInfo {
  bool ok = false;
  double h = 0.0;
};

enum class BccClass { kAxis, kDiag, kFace };

BccInfo detect_bcc(const TissueModel& model) {
  BccInfo info;
  if (model.tetrahedra.empty()) return info;
  double h = 0.0;
  for (std::size_t s = 0; s < model.spring_nodes.size(); ++s) {
    const auto [a, b] = model.spring_nodes[s];
    const Vec3 d = model.node_rest_pos[static_cast<std::size_t>(b)] -
                   model.node_rest_pos[static_cast<std::size_t>(a)];
    if (lattice_direction_class(d, model.spring_rest_length[s]) == 1) {
      h = model.spring_rest_length[s];
      break;
    }
  }
  if (!(h > 0.0)) return info;
  bool any_diag = false;
  for (std::size_t s = 0; s < model.spring_nodes.size(); ++s) {
    const auto [a, b] = model.spring_nodes[s];
    const Vec3 d = model.node_rest_pos[static_cast<std::size_t>(b)] -
                   model.node_rest_pos[static_cast<std::size_t>(a)];
    const double L = model.spring_rest_length[s];
    if (close_rel(L, h) && lattice_direction_class(d, h) == 1) continue;
    if (close_rel(L, 0.5 * kSqrt3 * h) && lattice_direction_class(2.0 * d, h) == 3) {
      any_diag = true;
      continue;
    }
    if (close_rel(L, kSqrt2 * h) && lattice_direction_class(d, h) == 2) continue;
    return info;
  }
  info.ok = any_diag;
  info.h = h;
  return info;
}

BccClass bcc_class(const TissueModel& model, std::size_t s, double h) {
  const double L = model.spring_rest_length[s];
  if (close_rel(L, h)) return BccClass::kAxis;
  if (close_rel(L, 0.5 * kSqrt3 * h)) return BccClass::kDiag;
  return BccClass::kFace;
}

std::uint64_t edge_key(std::int32_t a, std::int32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

double tet_volume(const TissueModel& model, const Tetrahedron& t) {
  const auto& p = model.node_rest_pos;
  const Vec3 a = p[static_cast<std::size_t>(t.v[0])];
  const Vec3 b = p[static_cast<std::size_t>(t.v[1])];
  const Vec3 c = p[static_cast<std::size_t>(t.v[2])];
  const Vec3 d = p[static_cast<std::size_t>(t.v[3])];
  return std::abs(dot(b - a, cross(c - a, d - a))) / 6.0;
}

// Cube cells of a cubic lattice: a cell (origin grid index) exists if all 8 corners are nodes.
struct CellIndex {
  std::unordered_map<std::int64_t, std::int32_t> node_of;
  int nx = 0, ny = 0, nz = 0;
  std::int64_t key(int i, int j, int k) const {
    return (static_cast<std::int64_t>(k) * (ny + 2) + j) * (nx + 2) + i;
  }
  bool has_node(int i, int j, int k) const {
    if (i < 0 || j < 0 || k < 0 || i > nx || j > ny || k > nz) return false;
    return node_of.count(key(i, j, k)) > 0;
  }
  bool has_cell(int i, int j, int k) const {
    for (int c = 0; c < 8; ++c)
      if (!has_node(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1))) return false;
    return true;
  }
};

CellIndex make_cell_index(const CubicInfo& info) {
  CellIndex idx;
  for (const auto& g : info.grid) {
    idx.nx = std::max(idx.nx, g[0]);
    idx.ny = std::max(idx.ny, g[1]);
    idx.nz = std::max(idx.nz, g[2]);
  }
  for (std::size_t n = 0; n < info.grid.size(); ++n) {
    const auto& g = info.grid[n];
    idx.node_of[idx.key(g[0], g[1], g[2])] = static_cast<std::int32_t>(n);
  }
  return idx;
}

// Number of existing cells that contain both ends of a lattice spring.
int cells_containing(const CellIndex& idx, const std::array<int, 3>& ga,
                     const std::array<int, 3>& gb) {
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    if (ga[ua] != gb[ua]) {
      lo[a] = hi[a] = std::min(ga[ua], gb[ua]);
    } else {
      lo[a] = ga[ua] - 1;
      hi[a] = ga[ua];
    }
  }
  int count = 0;
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) count += idx.has_cell(i, j, k) ? 1 : 0;
  return count;
}

std::vector<double> cubic_node_volumes(const TissueModel& model, const CubicInfo& info,
                                       std::vector<bool>* boundary) {
  const CellIndex idx = make_cell_index(info);
  const double cell = info.h * info.h * info.h;
  std::vector<double> v(model.node_rest_pos.size(), 0.0);
  if (boundary) boundary->assign(v.size(), false);
  for (std::size_t n = 0; n < v.size(); ++n) {
    const auto& g = info.grid[n];
    int cells = 0;
    for (int c = 0; c < 8; ++c)
      cells += idx.has_cell(g[0] - (c & 1), g[1] - ((c >> 1) & 1), g[2] - ((c >> 2) & 1)) ? 1 : 0;
    v[n] = cell * cells / 8.0;
    if (boundary) (*boundary)[n] = cells < 8;
  }
  return v;
}

std::vector<double> tet_node_volumes(const TissueModel& model) {
  std::vector<double> v(model.node_rest_pos.size(), 0.0);
  for (const auto& t : model.tetrahedra) {
    const double vol = tet_volume(model, t) / 4.0;
    for (int c = 0; c < 4; ++c) v[static_cast<std::size_t>(t.v[c])] += vol;
  }
  return v;
}

std::vector<bool> surface_nodes(const TissueModel& model) {
  std::vector<bool> b(model.node_rest_pos.size(), false);
  for (const auto& t : model.surface_triangles)
    for (int c = 0; c < 3; ++c) b[static_cast<std::size_t>(t.v[c])] = true;
  return b;
}

void fill_cubic(TissueModel& model, const CubicInfo& info, double E, bool printed) {
  const CubicLatticeConstants k =
      cubic_lattice_constants(E, info.h, info.face_diagonals, info.body_diagonals, printed);
  const CellIndex idx = make_cell_index(info);
  for (std::size_t s = 0; s < model.spring_nodes.size(); ++s) {
    const auto [a, b] = model.spring_nodes[s];
    const auto& ga = info.grid[static_cast<std::size_t>(a)];
    const auto& gb = info.grid[static_cast<std::size_t>(b)];
    int cls = 0;
    for (int c = 0; c < 3; ++c) cls += ga[static_cast<std::size_t>(c)] != gb[static_cast<std::size_t>(c)] ? 1 : 0;
    const int cells = cells_containing(idx, ga, gb);
    double kk = 0.0;
    if (cls == 1) kk = k.k1 * cells / 4.0;
    if (cls == 2) kk = k.k2 * cells / 2.0;
    if (cls == 3) kk = k.k3 * cells;
    model.spring_stiffness[s] = kk;
  }
}

void fill_bcc(TissueModel& model, double h, double E, bool printed) {
  const BccLatticeConstants k = bcc_lattice_constants(E, h, printed);
  std::unordered_map<std::uint64_t, int> tets_of_edge;
  tets_of_edge.reserve(model.spring_nodes.size() * 2);
  for (const auto& t : model.tetrahedra)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) ++tets_of_edge[edge_key(t.v[i], t.v[j])];
  for (std::size_t s = 0; s < model.spring_nodes.size(); ++s) {
    const auto [a, b] = model.spring_nodes[s];
    const auto it = tets_of_edge.find(edge_key(a, b));
    const int count = it == tets_of_edge.end() ? 0 : it->second;
    switch (bcc_class(model, s, h)) {
      case BccClass::kAxis: model.spring_stiffness[s] = k.k_axis * count / 4.0; break;
      case BccClass::kDiag: model.spring_stiffness[s] = k.k_diag * count / 6.0; break;
      case BccClass::kFace: model.spring_stiffness[s] = 0.0; break;
    }
  }
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

CubicLatticeConstants cubic_lattice_constants(double E, double h, bool face_diagonals,
                                              bool body_diagonals, bool printed) {
  // Corrected: k1 + 4k2 + 4k3 = 2Eh; printed (7.70): 4Eh. Both with (7.69) 3k1 - 3k2 - 8k3 = 0.
  const double s = (printed ? 2.0 : 1.0) * E * h;
  CubicLatticeConstants k;
  if (face_diagonals && !body_diagonals) {
    k.k1 = k.k2 = 0.4 * s;  // (7.71)
  } else if (!face_diagonals && body_diagonals) {
    k.k1 = 0.8 * s;  // (7.72)
    k.k3 = 0.3 * s;  // (7.73)
  } else if (face_diagonals && body_diagonals) {
    k.k1 = 0.6 * s;  // midpoint of (7.71) and (7.72)-(7.73)
    k.k2 = 0.2 * s;
    k.k3 = 0.15 * s;
  } else {
    k.k1 = s;  // edges only: k1 = Eh matches uniaxial stiffness, nu = 0 (not isotropic)
  }
  return k;
}

BccLatticeConstants bcc_lattice_constants(double E, double h, bool printed) {
  // Interior BCC node: V_m = h^3/2; 6 axis neighbours (U = h), 8 diagonal (U^2 = 3h^2/4).
  // Isotropy of sum w e^(x4): 2 w_a + 8 w_d/9 = 3 (2 w_a + ... ) -> w_a : w_d relation
  // sum w e_x^4 = 2 k_a h^2 + 8 k_d (3h^2/4)(1/9) and sum w e_x^2 e_y^2 = 8 k_d (3h^2/4)(1/9);
  // the 4-tensor condition xxxx = 3 xxyy gives 2 k_a h^2 = (4/3) k_d h^2, k_d = 3 k_a / 2;
  // (7.59): 6 k_a h^2 + 6 k_d h^2 = 12 E h^3 / 2 = 6 E h^3 -> k_a + k_d = Eh -> k_a = 2Eh/5.
  const double s = (printed ? 2.0 : 1.0) * E * h;
  return {0.4 * s, 0.6 * s};
}

Result<std::vector<double>> node_volumes_3d(const TissueModel& model) {
  if (!model.tetrahedra.empty()) return tet_node_volumes(model);
  const CubicInfo info = detect_cubic(model);
  if (info.ok) return cubic_node_volumes(model, info, nullptr);
  return make_error(model.name.empty() ? std::string("tissue") : model.name,
                    "3D parameterization needs tetrahedra or a cubic lattice");
}

Isotropy3dResidual isotropy_residual_3d(const TissueModel& model, double E,
                                        const std::vector<double>& volume) {
  Isotropy3dResidual out;
  const std::size_t n = model.node_rest_pos.size();
  out.isotropy.assign(n, 0.0);
  out.stiffness.assign(n, 0.0);
  out.volume = volume;
  if (!model.tetrahedra.empty()) {
    out.boundary = surface_nodes(model);
  } else {
    const CubicInfo info = detect_cubic(model);
    if (info.ok) cubic_node_volumes(model, info, &out.boundary);
    else out.boundary.assign(n, false);
  }
  const param3d::NodeSprings adj = param3d::node_springs(model);
  for (std::size_t m = 0; m < n; ++m) {
    double t[15] = {};
    double sum_w = 0.0;
    for (auto p = adj.offset[m]; p < adj.offset[m + 1]; ++p) {
      const std::int32_t s = adj.spring[static_cast<std::size_t>(p)];
      const double U = model.spring_rest_length[static_cast<std::size_t>(s)];
      const double w = model.spring_stiffness[static_cast<std::size_t>(s)] * U * U;
      const Vec3 e = param3d::spring_direction(model, s, static_cast<std::int32_t>(m));
      for (int c = 0; c < 15; ++c) t[c] += w * param3d::monomial(kSymComponents[c], e);
      sum_w += w;
    }
    const double target = 12.0 * E * volume[m];
    if (!(target > 0.0)) continue;
    double frob2 = 0.0;
    for (int c = 0; c < 15; ++c) {
      const double dev = t[c] - sum_w / 15.0 * kSymComponents[c].delta_sym;
      frob2 += kSymComponents[c].multiplicity * dev * dev;
    }
    out.isotropy[m] = std::sqrt(frob2) / target;
    out.stiffness[m] = (sum_w - target) / target;
  }
  return out;
}

NodeElasticity node_elasticity_3d(const TissueModel& model, std::int32_t node, double volume) {
  // C_abcd = 1/(2 V_m) sum_i w_i e_a e_b e_c e_d (each node owns half of each spring's energy).
  static constexpr int kVoigt[6][2] = {{0, 0}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};
  Eigen::Matrix<double, 6, 6> C = Eigen::Matrix<double, 6, 6>::Zero();
  for (std::int32_t s = 0; s < model.spring_count(); ++s) {
    const auto e2 = model.spring_nodes[static_cast<std::size_t>(s)];
    if (e2.a != node && e2.b != node) continue;
    const double U = model.spring_rest_length[static_cast<std::size_t>(s)];
    const double w = model.spring_stiffness[static_cast<std::size_t>(s)] * U * U;
    const Vec3 e = param3d::spring_direction(model, s, node);
    for (int I = 0; I < 6; ++I)
      for (int J = 0; J < 6; ++J)
        C(I, J) += w * e[kVoigt[I][0]] * e[kVoigt[I][1]] * e[kVoigt[J][0]] * e[kVoigt[J][1]];
  }
  C /= 2.0 * volume;
  NodeElasticity out;
  Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(C);
  if (!lu.isInvertible()) return out;
  const Eigen::Matrix<double, 6, 6> S = lu.inverse();
  out.young_x = 1.0 / S(0, 0);
  out.young_y = 1.0 / S(1, 1);
  out.young_z = 1.0 / S(2, 2);
  out.nu_yx = -S(1, 0) / S(0, 0);
  out.nu_zx = -S(2, 0) / S(0, 0);
  return out;
}

namespace {

Result<ParameterizationReport> parameterize_3d_impl(TissueModel& model, const Material& material,
                                                    Scheme scheme, bool force_lsq) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string where = model.name.empty() ? std::string("tissue") : "tissue '" + model.name + "'";
  if (auto r = validate_material(material); !r) return r.error();
  model.conform_arrays();
  if (model.spring_nodes.empty()) return make_error(where, "has no springs to parameterize");

  const bool printed = scheme == Scheme::kWangCh7Printed;
  const bool tets = !model.tetrahedra.empty();
  const CubicInfo cubic = tets ? CubicInfo{} : detect_cubic(model);
  const BccInfo bcc = tets && !force_lsq ? detect_bcc(model) : BccInfo{};
  if (!tets && !cubic.ok)
    return make_error(where, std::string("scheme '") + scheme_name(scheme) +
                                 "' needs a 3D mesh: tetrahedra or a cubic lattice");

  std::vector<double> volume = tets ? tet_node_volumes(model) : cubic_node_volumes(model, cubic, nullptr);
  const double E = material.young_modulus;
  ParameterizationReport report;
  report.scheme = scheme_name(scheme);

  // Lumped masses, damping, zero preload, rest length = rest distance (Ch. 7 uses no preload).
  for (std::size_t m = 0; m < volume.size(); ++m) {
    model.node_mass[m] = material.density * volume[m];
    model.node_damping[m] = material.damping_ratio * model.node_mass[m];
    if (model.node_kind[m] == NodeKind::kFree && !(model.node_mass[m] > 0.0))
      return make_error(where, "node " + std::to_string(m) +
                                   " belongs to no tetrahedron or cell (zero influence volume)");
  }
  for (std::size_t s = 0; s < model.spring_nodes.size(); ++s) {
    const auto [a, b] = model.spring_nodes[s];
    model.spring_rest_length[s] = norm(model.node_rest_pos[static_cast<std::size_t>(b)] -
                                       model.node_rest_pos[static_cast<std::size_t>(a)]);
    model.spring_preload[s] = 0.0;
    model.spring_damping[s] = 0.0;
    model.spring_stiffness[s] = 0.0;
  }

  switch (scheme) {
    case Scheme::kNaive: {
      // One k for all springs: sum over nodes of sum k U^2 = 2 k sum_s U_s^2 = 12 E V.
      double sum_u2 = 0.0, vol = 0.0;
      for (double L : model.spring_rest_length) sum_u2 += L * L;
      for (double v : volume) vol += v;
      const double k = 6.0 * E * vol / sum_u2;
      std::fill(model.spring_stiffness.begin(), model.spring_stiffness.end(), k);
      break;
    }
    case Scheme::kWangCh7:
    case Scheme::kWangCh7Printed:
    case Scheme::kBccUniform: {
      if (cubic.ok) {
        if (scheme == Scheme::kBccUniform)
          return make_error(where, "scheme 'bcc-uniform' needs a BCC tet lattice, got a cubic lattice");
        fill_cubic(model, cubic, E, printed);
      } else if (bcc.ok) {
        fill_bcc(model, bcc.h, E, printed);
      } else if (scheme == Scheme::kBccUniform) {
        return make_error(where, "scheme 'bcc-uniform' needs a BCC lattice (build_bcc_lattice)");
      } else {
        std::vector<double> target(volume.size());
        for (std::size_t m = 0; m < volume.size(); ++m)
          target[m] = (printed ? 24.0 : 12.0) * E * volume[m];
        param3d::TetSolveStats stats;
        const std::string err = param3d::solve_tet_lsq(model, target, stats);
        if (!err.empty()) return make_error(where, err);
        report.iterations = stats.iterations;
        if (stats.failed_nodes > 0)
          report.warnings.push_back(std::to_string(stats.failed_nodes) +
                                    " node least-squares problems did not converge; their springs "
                                    "use the uniform stiffness-only fallback");
        if (stats.scaling_residual > 1e-10)
          report.warnings.push_back("stiffness condition (7.59) met only to " +
                                    fmt("%.3g", stats.scaling_residual) + " (relative)");
      }
      if (printed)
        report.warnings.push_back("wang-ch7-printed: (7.70) as printed, k1 + 4k2 + 4k3 = 4Eh; "
                                  "the model is twice as stiff as the material (E_eff = 2E)");
      break;
    }
    default:
      return make_error(where, std::string("scheme '") + scheme_name(scheme) +
                                   "' does not apply to a 3D mesh (use naive, wang-ch7, "
                                   "wang-ch7-printed or bcc-uniform)");
  }

  if (std::abs(material.poisson_ratio - 0.25) > 1e-9)
    report.warnings.push_back("3D spring networks are locked to nu = 1/4; material '" +
                              material.name + "' asks for nu = " +
                              fmt("%.4g", material.poisson_ratio) +
                              ", which the model cannot reproduce (lateral strains follow 1/4)");

  const Isotropy3dResidual res = isotropy_residual_3d(model, printed ? 2.0 * E : E, volume);
  report.node_residual.resize(volume.size());
  for (std::size_t m = 0; m < volume.size(); ++m) {
    report.node_residual[m] = std::hypot(res.isotropy[m], res.stiffness[m]);
    report.max_residual = std::max(report.max_residual, report.node_residual[m]);
  }
  report.rest_imbalance = 0.0;  // no preload: the rest state is an equilibrium by construction
  report.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace

Result<ParameterizationReport> parameterize_3d(TissueModel& model, const Material& material,
                                               Scheme scheme,
                                               const ParameterizationOptions& options) {
  (void)options;  // 3D schemes need no section geometry or weights beyond the documented ones
  return parameterize_3d_impl(model, material, scheme, false);
}

Result<ParameterizationReport> parameterize_3d_lsq(TissueModel& model, const Material& material) {
  if (model.tetrahedra.empty())
    return make_error(model.name.empty() ? std::string("tissue") : model.name,
                      "the least-squares solve needs a tetrahedral mesh");
  return parameterize_3d_impl(model, material, Scheme::kWangCh7, true);
}

}  // namespace trocar
