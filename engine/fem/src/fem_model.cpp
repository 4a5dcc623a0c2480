// FemModel construction (linear 4-node tets): element orientation, rest gradients, element
// stiffness, lumped mass; loads (both orders). The 10-node builder is in fem_quadratic.cpp.
#include <algorithm>
#include <cmath>
#include <string>

#include "fem_internal.h"
#include "trocar/fem.h"

namespace trocar {

namespace fem_detail {

double signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return dot(b - a, cross(c - a, d - a)) / 6.0;
}

// Rest gradients of the four linear shape functions of a tet (1/m): g_i = grad N_i.
std::array<Vec3, 4> shape_gradients(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                                    double volume) {
  // grad N_i = (area-weighted inward normal of the opposite face) / (3 V); N_a's face is (b, c, d).
  const double s = 1.0 / (6.0 * volume);
  std::array<Vec3, 4> g;
  g[1] = cross(c - a, d - a) * s;  // ∝ normal of face (a,c,d) pointing towards b
  g[2] = cross(d - a, b - a) * s;
  g[3] = cross(b - a, c - a) * s;
  g[0] = -(g[1] + g[2] + g[3]);
  return g;
}

FemModel model_with_nodes(const std::vector<Vec3>& nodes, const Material& material,
                          const std::string& name) {
  FemModel m;
  m.name = name;
  m.material = material;
  const double E = material.young_modulus, nu = material.poisson_ratio;
  m.lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  m.mu = E / (2.0 * (1.0 + nu));
  m.node_rest_pos = nodes;
  m.node_mass.assign(nodes.size(), 0.0);
  m.node_kind.assign(nodes.size(), NodeKind::kFree);
  m.node_fixed_axes.assign(nodes.size(), 0);
  return m;
}

double bbox_diagonal(const std::vector<Vec3>& nodes) {
  Vec3 lo = nodes[0], hi = nodes[0];
  for (const Vec3& p : nodes) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  }
  return norm(hi - lo);
}

std::vector<Triangle> boundary_faces(const std::vector<Tetrahedron>& tets) {
  struct Face {
    std::array<std::int32_t, 3> key;
    Triangle tri;
  };
  std::vector<Face> faces;
  faces.reserve(tets.size() * 4);
  static const int kFaceOf[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  for (const Tetrahedron& t : tets) {
    for (const auto& fo : kFaceOf) {
      Face f;
      f.tri = Triangle{{t.v[fo[0]], t.v[fo[1]], t.v[fo[2]]}};
      f.key = {f.tri.v[0], f.tri.v[1], f.tri.v[2]};
      std::sort(f.key.begin(), f.key.end());
      faces.push_back(f);
    }
  }
  std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) { return a.key < b.key; });
  std::vector<Triangle> out;
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i + 1;
    while (j < faces.size() && faces[j].key == faces[i].key) ++j;
    if (j - i == 1) out.push_back(faces[i].tri);
    i = j;
  }
  return out;
}

}  // namespace fem_detail

using fem_detail::bbox_diagonal;
using fem_detail::boundary_faces;
using fem_detail::shape_gradients;
using fem_detail::signed_volume;

const char* fem_formulation_name(FemFormulation f) {
  return f == FemFormulation::kLinear ? "linear" : "corotational";
}

bool parse_fem_formulation(const std::string& name, FemFormulation* out) {
  if (name == "linear") { *out = FemFormulation::kLinear; return true; }
  if (name == "corotational") { *out = FemFormulation::kCorotational; return true; }
  return false;
}

Result<FemModel> build_fem_model(const std::vector<Vec3>& nodes,
                                 const std::vector<Tetrahedron>& tets, const Material& material,
                                 const std::vector<std::int32_t>& fixed_nodes,
                                 const std::string& name) {
  if (auto v = validate_material(material); !v) return make_error(name, v.error().message());
  if (nodes.empty() || tets.empty()) return make_error(name, "FEM model needs nodes and tetrahedra");
  const auto nn = static_cast<std::int32_t>(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!is_finite(nodes[i])) return make_error(name, "node " + std::to_string(i) + " is not finite");
  }
  FemModel m = fem_detail::model_with_nodes(nodes, material, name);
  m.tets = tets;
  m.tet_volume.resize(tets.size());
  m.tet_grad.resize(tets.size());
  m.tet_stiffness.resize(tets.size());

  // Scale for the degenerate-volume test: a tet far thinner than the mesh is an error.
  const double bbox = bbox_diagonal(nodes);
  for (std::size_t e = 0; e < m.tets.size(); ++e) {
    Tetrahedron& t = m.tets[e];
    for (int k = 0; k < 4; ++k) {
      if (t.v[k] < 0 || t.v[k] >= nn) {
        return make_error(name, "tetrahedron " + std::to_string(e) + " has a bad node index");
      }
    }
    double vol = signed_volume(nodes[t.v[0]], nodes[t.v[1]], nodes[t.v[2]], nodes[t.v[3]]);
    if (vol < 0.0) { std::swap(t.v[2], t.v[3]); vol = -vol; }
    if (!(vol > 1e-15 * bbox * bbox * bbox)) {
      return make_error(name, "tetrahedron " + std::to_string(e) + " has zero volume");
    }
    m.tet_volume[e] = vol;
    const auto g = shape_gradients(nodes[t.v[0]], nodes[t.v[1]], nodes[t.v[2]], nodes[t.v[3]], vol);
    m.tet_grad[e] = g;
    // K_ij^{ab} = V (lambda g_i^a g_j^b + mu g_i^b g_j^a + mu delta_ab g_i.g_j)
    auto& K = m.tet_stiffness[e];
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        const double gg = dot(g[i], g[j]);
        for (int a = 0; a < 3; ++a) {
          for (int b = 0; b < 3; ++b) {
            double v = m.lambda * g[i][a] * g[j][b] + m.mu * g[i][b] * g[j][a];
            if (a == b) v += m.mu * gg;
            K[(3 * j + b) * 12 + (3 * i + a)] = vol * v;  // row 3i+a, column 3j+b
          }
        }
      }
    }
    const double quarter = 0.25 * material.density * vol;
    for (int k = 0; k < 4; ++k) m.node_mass[t.v[k]] += quarter;
  }
  for (std::int32_t f : fixed_nodes) {
    if (f < 0 || f >= nn) return make_error(name, "fixed node " + std::to_string(f) + " out of range");
    m.node_kind[f] = NodeKind::kPinned;
  }

  m.surface_triangles = boundary_faces(m.tets);  // outward
  return m;
}

Result<FemModel> fem_model_from_tissue(const TissueModel& tissue, const Material& material) {
  auto r = build_fem_model(tissue.node_rest_pos, tissue.tetrahedra, material, {}, tissue.name);
  if (!r) return r;
  for (std::size_t i = 0; i < tissue.node_kind.size() && i < r->node_kind.size(); ++i) {
    r->node_kind[i] = tissue.node_kind[i];
  }
  return r;
}

FemState make_fem_rest_state(const FemModel& model) {
  FemState s;
  s.pos = model.node_rest_pos;
  s.vel.assign(model.node_rest_pos.size(), Vec3{});
  s.force.assign(model.node_rest_pos.size(), Vec3{});
  s.external_force.assign(model.node_rest_pos.size(), Vec3{});
  return s;
}

std::vector<Vec3> fem_load_vector(const FemModel& model, const FemLoads& loads) {
  std::vector<Vec3> f(model.node_rest_pos.size());
  const auto nn = model.node_count();
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = loads.body_acceleration * model.node_mass[i];
  for (const FemPointLoad& p : loads.point_loads) {
    if (p.node >= 0 && p.node < nn) f[p.node] += p.force;
  }
  if (model.element_order == FemElementOrder::kQuadratic) {
    // 6-node faces: consistent integration over the (possibly curved) face
    for (const FemFaceTraction& t : loads.tractions) {
      const Vec3 tr = t.traction;
      const double p = t.pressure;
      fem_add_face_load(
          model, t.face, [tr, p](const Vec3&, const Vec3& n) { return tr - n * p; }, f);
    }
    return f;
  }
  for (const FemFaceTraction& t : loads.tractions) {
    const auto& v = t.face.v;
    if (v[0] < 0 || v[1] < 0 || v[2] < 0 || v[0] >= nn || v[1] >= nn || v[2] >= nn) continue;
    const Vec3& a = model.node_rest_pos[v[0]];
    const Vec3 n2 = cross(model.node_rest_pos[v[1]] - a, model.node_rest_pos[v[2]] - a);  // 2 A n
    const double area = 0.5 * norm(n2);
    const Vec3 total = t.traction * area - n2 * (0.5 * t.pressure);
    for (int k = 0; k < 3; ++k) f[v[k]] += total / 3.0;
  }
  return f;
}

std::size_t fem_model_bytes(const FemModel& m) {
  return m.node_rest_pos.capacity() * sizeof(Vec3) + m.node_mass.capacity() * sizeof(double) +
         m.node_kind.capacity() + m.node_fixed_axes.capacity() +
         m.tets.capacity() * sizeof(Tetrahedron) +
         m.surface_triangles.capacity() * sizeof(Triangle) +
         m.tet_volume.capacity() * sizeof(double) + m.tet_grad.capacity() * sizeof(m.tet_grad[0]) +
         m.tet_stiffness.capacity() * sizeof(m.tet_stiffness[0]) +
         m.tet10.capacity() * sizeof(m.tet10[0]) +
         m.tet10_stiffness.capacity() * sizeof(m.tet10_stiffness[0]) +
         m.tet10_centroid_grad.capacity() * sizeof(m.tet10_centroid_grad[0]) +
         m.edge_nodes.capacity() * sizeof(FemEdgeNode);
}

// ---- structured meshes ----

namespace {
// Splits the prism (bottom triangle t, top = t + offset) into three tets with diagonals chosen by
// global index, so neighbouring prisms agree on their shared quad faces.
void split_prism(std::array<std::int32_t, 3> t, std::int32_t offset, std::vector<Tetrahedron>* out) {
  std::sort(t.begin(), t.end());
  const std::int32_t a = t[0], b = t[1], c = t[2];
  const std::int32_t A = a + offset, B = b + offset, C = c + offset;
  out->push_back(Tetrahedron{{a, b, c, A}});
  out->push_back(Tetrahedron{{b, c, A, B}});
  out->push_back(Tetrahedron{{c, A, B, C}});
}

void orient(const std::vector<Vec3>& nodes, std::vector<Tetrahedron>* tets) {
  for (Tetrahedron& t : *tets) {
    if (signed_volume(nodes[t.v[0]], nodes[t.v[1]], nodes[t.v[2]], nodes[t.v[3]]) < 0.0) {
      std::swap(t.v[2], t.v[3]);
    }
  }
}
}  // namespace

TetMesh build_box_tets(double lx, double ly, double lz, int nx, int ny, int nz) {
  TetMesh m;
  auto id = [&](int i, int j, int k) { return static_cast<std::int32_t>(i + (nx + 1) * (j + (ny + 1) * k)); };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) m.nodes.push_back({lx * i / nx, ly * j / ny, lz * k / nz});
  // Kuhn (Freudenthal) split: 6 tets around the main diagonal 000-111 of every cube; conforming.
  static const int kPerm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& p : kPerm) {
          int c[3] = {i, j, k};
          Tetrahedron t;
          t.v[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[p[s]];
            t.v[s + 1] = id(c[0], c[1], c[2]);
          }
          m.tets.push_back(t);
        }
  orient(m.nodes, &m.tets);
  return m;
}

TetMesh build_cylinder_tets(double radius, double length, int n_r, int n_theta, int n_z) {
  // Disc: centre node, then rings r = radius * q / n_r (q = 1..n_r) with n_theta * q nodes each
  // would be nicer but needs transition triangles; a fixed n_theta per ring keeps it simple.
  const double pi = std::acos(-1.0);
  std::vector<Vec3> disc;
  std::vector<std::array<std::int32_t, 3>> tris;
  disc.push_back({0, 0, 0});
  auto ring = [&](int q, int s) { return static_cast<std::int32_t>(1 + (q - 1) * n_theta + (s % n_theta)); };
  for (int q = 1; q <= n_r; ++q)
    for (int s = 0; s < n_theta; ++s) {
      const double r = radius * q / n_r, th = 2.0 * pi * s / n_theta;
      disc.push_back({r * std::cos(th), r * std::sin(th), 0.0});
    }
  for (int s = 0; s < n_theta; ++s) tris.push_back({0, ring(1, s), ring(1, s + 1)});
  for (int q = 1; q < n_r; ++q)
    for (int s = 0; s < n_theta; ++s) {
      const std::int32_t a = ring(q, s), b = ring(q, s + 1), c = ring(q + 1, s), d = ring(q + 1, s + 1);
      if ((q + s) % 2 == 0) { tris.push_back({a, c, d}); tris.push_back({a, d, b}); }
      else { tris.push_back({a, c, b}); tris.push_back({b, c, d}); }
    }
  TetMesh m;
  const auto per_layer = static_cast<std::int32_t>(disc.size());
  for (int k = 0; k <= n_z; ++k)
    for (const Vec3& p : disc) m.nodes.push_back({p.x, p.y, length * k / n_z});
  for (int k = 0; k < n_z; ++k)
    for (const auto& t : tris) {
      split_prism({t[0] + k * per_layer, t[1] + k * per_layer, t[2] + k * per_layer}, per_layer, &m.tets);
    }
  orient(m.nodes, &m.tets);
  return m;
}

}  // namespace trocar
