// Unstructured mesh builders (triangle and tet meshes from a loader or a caller) and the checks they
// share with the loaders: coincident nodes, degenerate elements, non-manifold edges and faces.
#include <unistd.h>

#include <cstdio>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include "mesh_common.h"
#include "trocar/mesh_builders.h"

namespace trocar {

namespace mesh_detail {

void init_nodes(TissueModel& model, std::vector<Vec3> nodes) {
  const std::size_t n = nodes.size();
  model.node_rest_pos = std::move(nodes);
  model.node_mass.assign(n, 0.0);
  model.node_kind.assign(n, NodeKind::kFree);
  model.node_damping.assign(n, 0.0);
}

void push_spring(TissueModel& model, std::int32_t a, std::int32_t b, SpringRole role) {
  const Vec3 d = model.node_rest_pos[static_cast<std::size_t>(b)] -
                 model.node_rest_pos[static_cast<std::size_t>(a)];
  model.spring_nodes.push_back({a, b});
  model.spring_rest_length.push_back(norm(d));
  model.spring_stiffness.push_back(0.0);
  model.spring_preload.push_back(0.0);
  model.spring_damping.push_back(0.0);
  model.spring_role.push_back(role);
}

void reserve_springs(TissueModel& model, std::int64_t count) {
  const auto n = static_cast<std::size_t>(count);
  model.spring_nodes.reserve(n);
  model.spring_rest_length.reserve(n);
  model.spring_stiffness.reserve(n);
  model.spring_preload.reserve(n);
  model.spring_damping.reserve(n);
  model.spring_role.reserve(n);
}

std::string node_list(std::initializer_list<std::int32_t> ids) {
  std::string s;
  for (std::int32_t id : ids) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return s;
}

Result<void> check_spring_lengths(const TissueModel& model, const std::string& where) {
  for (std::size_t s = 0; s < model.spring_nodes.size(); ++s) {
    const double len = model.spring_rest_length[s];
    if (!(len > 0.0) || !std::isfinite(len)) {
      return make_error(where, "spring " + std::to_string(s) + " (nodes " +
                                   node_list({model.spring_nodes[s].a, model.spring_nodes[s].b}) +
                                   ") has zero rest length");
    }
  }
  return {};
}

Result<void> check_counts(const std::string& where, std::int64_t nodes_total,
                          std::initializer_list<std::int32_t> counts, std::int32_t minimum) {
  for (std::int32_t c : counts) {
    if (c < minimum) {
      return make_error(where, "node count " + std::to_string(c) + " along an axis is below " +
                                   std::to_string(minimum));
    }
  }
  // Every builder creates at most ~14 springs per node; keep spring indices in int32 as well.
  if (nodes_total > std::numeric_limits<std::int32_t>::max() / 16) {
    return make_error(where, "too many nodes (" + std::to_string(nodes_total) + ")");
  }
  return check_memory_estimate(where, nodes_total);
}

std::int64_t tissue_memory_budget() {
  constexpr std::int64_t kCap = std::int64_t{8} << 30;  // never more than 8 GiB for one tissue
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return std::int64_t{2} << 30;
  const std::int64_t half = static_cast<std::int64_t>(pages) / 2 * page;
  return std::min(half, kCap);
}

Result<void> check_memory_estimate(const std::string& where, std::int64_t nodes_total) {
  const std::int64_t budget = tissue_memory_budget();
  if (nodes_total < 0 || nodes_total > budget / kTissueBytesPerNode) {
    const double gib = static_cast<double>(nodes_total) * kTissueBytesPerNode / double(1 << 30);
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "%lld nodes would need about %.1f GiB (estimate), more than the %.1f GiB one tissue "
                  "may use on this machine; use a coarser lattice or mesh",
                  static_cast<long long>(nodes_total), gib, static_cast<double>(budget) / double(1 << 30));
    return make_error(where, buf);
  }
  return {};
}

Result<void> check_spacing(const std::string& where, const char* field, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    return make_error(where, std::string(field) + " must be a finite positive length in m, got " +
                                 std::to_string(value));
  }
  return {};
}

bool find_coincident_nodes(const std::vector<Vec3>& nodes, std::int32_t* first,
                           std::int32_t* second) {
  if (nodes.size() < 2) return false;
  Vec3 lo = nodes[0], hi = nodes[0];
  for (const Vec3& p : nodes) {
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], p[c]);
      hi[c] = std::max(hi[c], p[c]);
    }
  }
  const double diag = norm(hi - lo);
  const double tol = diag > 0.0 ? 1e-10 * diag : 0.0;
  // Bucket nodes on a grid of cell size `tol` (at most 1e10 cells per axis, so keys fit int64);
  // coincident nodes then lie in the same or a neighbouring bucket.
  const double cell = tol > 0.0 ? tol : 1.0;
  using Key = std::array<std::int64_t, 3>;
  auto key_of = [&](const Vec3& p) {
    return Key{static_cast<std::int64_t>(std::floor((p.x - lo.x) / cell)),
               static_cast<std::int64_t>(std::floor((p.y - lo.y) / cell)),
               static_cast<std::int64_t>(std::floor((p.z - lo.z) / cell))};
  };
  std::vector<std::pair<Key, std::int32_t>> keyed(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    keyed[i] = {key_of(nodes[i]), static_cast<std::int32_t>(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  for (const auto& [key, i] : keyed) {
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const Key k{key[0] + dx, key[1] + dy, key[2] + dz};
          auto it = std::lower_bound(keyed.begin(), keyed.end(), std::make_pair(k, std::int32_t{0}));
          for (; it != keyed.end() && it->first == k; ++it) {
            const std::int32_t j = it->second;
            if (j == i) continue;
            const double d = norm(nodes[static_cast<std::size_t>(i)] - nodes[static_cast<std::size_t>(j)]);
            if (d <= tol) {
              *first = std::min(i, j);
              *second = std::max(i, j);
              return true;
            }
          }
        }
      }
    }
  }
  return false;
}

Result<void> add_tet_topology(TissueModel& model, const std::string& where) {
  // Unique edges, sorted by first node for memory order in the force pass.
  std::vector<std::uint64_t> edges;
  edges.reserve(model.tetrahedra.size() * 6);
  for (const Tetrahedron& t : model.tetrahedra) {
    for (int a = 0; a < 4; ++a) {
      for (int b = a + 1; b < 4; ++b) edges.push_back(edge_key(t.v[a], t.v[b]));
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  reserve_springs(model, static_cast<std::int64_t>(model.spring_nodes.size() + edges.size()));
  for (std::uint64_t e : edges) push_spring(model, edge_first(e), edge_second(e), SpringRole::kStructural);

  // Faces of a positively oriented tet (0,1,2,3) with outward CCW order.
  static constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  struct FaceRef {
    std::array<std::int32_t, 3> key;  // sorted node ids
    std::int32_t tet;
    std::int32_t face;
  };
  std::vector<FaceRef> faces;
  faces.reserve(model.tetrahedra.size() * 4);
  for (std::size_t t = 0; t < model.tetrahedra.size(); ++t) {
    for (int f = 0; f < 4; ++f) {
      std::array<std::int32_t, 3> k{model.tetrahedra[t].v[kFace[f][0]], model.tetrahedra[t].v[kFace[f][1]],
                                    model.tetrahedra[t].v[kFace[f][2]]};
      std::sort(k.begin(), k.end());
      faces.push_back({k, static_cast<std::int32_t>(t), f});
    }
  }
  std::sort(faces.begin(), faces.end(), [](const FaceRef& x, const FaceRef& y) {
    return std::tie(x.key, x.tet, x.face) < std::tie(y.key, y.tet, y.face);
  });
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i;
    while (j < faces.size() && faces[j].key == faces[i].key) ++j;
    if (j - i > 2) {
      return make_error(where, "face (nodes " +
                                   node_list({faces[i].key[0], faces[i].key[1], faces[i].key[2]}) +
                                   ") is shared by " + std::to_string(j - i) +
                                   " tetrahedra (overlapping or non-manifold tets, e.g. tets " +
                                   std::to_string(faces[i].tet) + " and " +
                                   std::to_string(faces[i + 2].tet) + ")");
    }
    if (j - i == 1) {
      const Tetrahedron& t = model.tetrahedra[static_cast<std::size_t>(faces[i].tet)];
      const int* f = kFace[faces[i].face];
      model.surface_triangles.push_back({{t.v[f[0]], t.v[f[1]], t.v[f[2]]}});
    }
    i = j;
  }
  return {};
}

}  // namespace mesh_detail

using mesh_detail::edge_key;
using mesh_detail::init_nodes;
using mesh_detail::node_list;

double tet_signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return dot(b - a, cross(c - a, d - a)) / 6.0;
}

namespace {

Result<void> check_nodes(const std::vector<Vec3>& nodes, const std::string& where) {
  if (nodes.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max() / 16)) {
    return make_error(where, "too many nodes (" + std::to_string(nodes.size()) + ")");
  }
  if (auto r = mesh_detail::check_memory_estimate(where, static_cast<std::int64_t>(nodes.size())); !r)
    return r.error();
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!is_finite(nodes[i])) {
      return make_error(where, "node " + std::to_string(i) + " has a NaN or infinite coordinate");
    }
  }
  std::int32_t a = 0, b = 0;
  if (mesh_detail::find_coincident_nodes(nodes, &a, &b)) {
    return make_error(where, "nodes " + node_list({a, b}) +
                                 " are coincident (duplicate node; merge them or fix the mesh)");
  }
  return {};
}

Result<void> check_used(const std::vector<bool>& used, const std::string& where, const char* element) {
  for (std::size_t i = 0; i < used.size(); ++i) {
    if (!used[i]) {
      return make_error(where, "node " + std::to_string(i) + " is used by no " + element +
                                   " (it would be a loose mass)");
    }
  }
  return {};
}

/// Index range, repeated nodes and zero area for each triangle.
Result<void> check_triangles(const std::vector<Vec3>& nodes, const std::vector<Triangle>& triangles,
                             const std::string& where) {
  if (triangles.empty()) return make_error(where, "the mesh has no triangles");
  const auto n = static_cast<std::int32_t>(nodes.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const auto& v = triangles[t].v;
    const std::string name = "triangle " + std::to_string(t) + " (nodes " + node_list({v[0], v[1], v[2]}) + ")";
    for (std::int32_t id : v) {
      if (id < 0 || id >= n) return make_error(where, name + " refers to a node that does not exist");
    }
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
      return make_error(where, name + " uses a node twice (degenerate triangle)");
    }
    const Vec3& p0 = nodes[static_cast<std::size_t>(v[0])];
    const Vec3& p1 = nodes[static_cast<std::size_t>(v[1])];
    const Vec3& p2 = nodes[static_cast<std::size_t>(v[2])];
    const double lmax2 = std::max({norm2(p1 - p0), norm2(p2 - p1), norm2(p0 - p2)});
    const double area2 = norm(cross(p1 - p0, p2 - p0));  // twice the area
    if (!(area2 > 1e-10 * lmax2)) {
      return make_error(where, name + " is degenerate (zero area)");
    }
  }
  return {};
}

struct DirectedEdge {
  std::uint64_t key;
  std::int32_t tri;
  std::int32_t from;  // start node as the triangle traverses the edge
};

/// Sorted directed edges of all triangles; fails on an edge used by more than two triangles.
Result<std::vector<DirectedEdge>> triangle_edges(const std::vector<Triangle>& triangles,
                                                 const std::string& where) {
  std::vector<DirectedEdge> edges;
  edges.reserve(triangles.size() * 3);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const auto& v = triangles[t].v;
    for (int e = 0; e < 3; ++e) {
      edges.push_back({edge_key(v[e], v[(e + 1) % 3]), static_cast<std::int32_t>(t), v[e]});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const DirectedEdge& x, const DirectedEdge& y) {
    return std::tie(x.key, x.tri) < std::tie(y.key, y.tri);
  });
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    if (j - i > 2) {
      return make_error(where, "edge (nodes " +
                                   node_list({mesh_detail::edge_first(edges[i].key),
                                              mesh_detail::edge_second(edges[i].key)}) +
                                   ") is shared by " + std::to_string(j - i) +
                                   " triangles (non-manifold edge)");
    }
    i = j;
  }
  return edges;
}

}  // namespace

Result<void> check_triangle_surface(const std::vector<Vec3>& nodes,
                                    const std::vector<Triangle>& triangles,
                                    const std::string& source_name) {
  if (auto r = check_nodes(nodes, source_name); !r) return r;
  if (auto r = check_triangles(nodes, triangles, source_name); !r) return r;
  if (auto r = triangle_edges(triangles, source_name); !r) return r.error();
  return {};
}

Result<TissueModel> build_triangle_mesh(const std::vector<Vec3>& nodes,
                                        const std::vector<Triangle>& triangles,
                                        const std::string& source_name,
                                        const TriangleMeshOptions& options) {
  const std::string& where = source_name;
  if (auto r = check_nodes(nodes, where); !r) return r.error();
  if (auto r = check_triangles(nodes, triangles, where); !r) return r.error();
  std::vector<bool> used(nodes.size(), false);
  for (const Triangle& t : triangles) {
    for (std::int32_t id : t.v) used[static_cast<std::size_t>(id)] = true;
  }
  if (auto r = check_used(used, where, "triangle"); !r) return r.error();

  TissueModel model;
  model.name = source_name;
  init_nodes(model, nodes);
  model.surface_triangles = triangles;

  // A planar mesh (all z equal) is stored counter-clockwise seen from +z.
  double zmin = nodes[0].z, zmax = nodes[0].z, extent = 0.0;
  for (const Vec3& p : nodes) {
    zmin = std::min(zmin, p.z);
    zmax = std::max(zmax, p.z);
    extent = std::max({extent, std::abs(p.x - nodes[0].x), std::abs(p.y - nodes[0].y)});
  }
  const bool planar = zmax - zmin <= 1e-12 * extent;
  if (planar) {
    for (Triangle& t : model.surface_triangles) {
      const Vec3& p0 = nodes[static_cast<std::size_t>(t.v[0])];
      const Vec3 n = cross(nodes[static_cast<std::size_t>(t.v[1])] - p0,
                           nodes[static_cast<std::size_t>(t.v[2])] - p0);
      if (n.z < 0.0) std::swap(t.v[1], t.v[2]);
    }
  }
  auto edges_r = triangle_edges(model.surface_triangles, where);
  if (!edges_r) return edges_r.error();
  const std::vector<DirectedEdge>& edges = *edges_r;

  std::vector<std::uint64_t> structural;
  std::vector<std::uint64_t> flexion;
  auto opposite = [&model](std::int32_t tri, std::uint64_t key) {
    const auto& v = model.surface_triangles[static_cast<std::size_t>(tri)].v;
    for (std::int32_t id : v) {
      if (id != mesh_detail::edge_first(key) && id != mesh_detail::edge_second(key)) return id;
    }
    return v[0];  // unreachable for a non-degenerate triangle
  };
  for (std::size_t i = 0; i < edges.size();) {
    const bool shared = i + 1 < edges.size() && edges[i + 1].key == edges[i].key;
    structural.push_back(edges[i].key);
    if (shared) {
      if (edges[i].from == edges[i + 1].from) {
        return make_error(where, "triangles " + std::to_string(edges[i].tri) + " and " +
                                     std::to_string(edges[i + 1].tri) +
                                     " disagree in orientation across their shared edge (nodes " +
                                     node_list({mesh_detail::edge_first(edges[i].key),
                                                mesh_detail::edge_second(edges[i].key)}) +
                                     ")");
      }
      if (options.flexion_springs) {
        flexion.push_back(edge_key(opposite(edges[i].tri, edges[i].key),
                                   opposite(edges[i + 1].tri, edges[i].key)));
      }
    }
    i += shared ? 2 : 1;
  }
  for (std::uint64_t e : structural) {
    mesh_detail::push_spring(model, mesh_detail::edge_first(e), mesh_detail::edge_second(e),
                             SpringRole::kStructural);
  }
  // Flexion: once per node pair (valence-4 vertices stride two edges to the same pair) and never
  // on top of a mesh edge (valence-3 vertices).
  std::sort(flexion.begin(), flexion.end());
  flexion.erase(std::unique(flexion.begin(), flexion.end()), flexion.end());
  for (std::uint64_t e : flexion) {
    if (std::binary_search(structural.begin(), structural.end(), e)) continue;
    mesh_detail::push_spring(model, mesh_detail::edge_first(e), mesh_detail::edge_second(e),
                             SpringRole::kFlexion);
  }
  if (auto r = mesh_detail::check_spring_lengths(model, where); !r) return r.error();
  return model;
}

Result<TissueModel> build_tet_mesh(const std::vector<Vec3>& nodes,
                                   const std::vector<Tetrahedron>& tets,
                                   const std::string& source_name) {
  const std::string& where = source_name;
  if (auto r = check_nodes(nodes, where); !r) return r.error();
  if (tets.empty()) return make_error(where, "the mesh has no tetrahedra");
  const auto n = static_cast<std::int32_t>(nodes.size());
  std::vector<bool> used(nodes.size(), false);
  for (std::size_t t = 0; t < tets.size(); ++t) {
    const auto& v = tets[t].v;
    const std::string name = "tetrahedron " + std::to_string(t) + " (nodes " +
                             node_list({v[0], v[1], v[2], v[3]}) + ")";
    for (std::int32_t id : v) {
      if (id < 0 || id >= n) return make_error(where, name + " refers to a node that does not exist");
    }
    for (int a = 0; a < 4; ++a) {
      for (int b = a + 1; b < 4; ++b) {
        if (v[a] == v[b]) return make_error(where, name + " uses a node twice (zero volume)");
      }
    }
    auto at = [&nodes](std::int32_t id) { return nodes[static_cast<std::size_t>(id)]; };
    double lmax = 0.0;
    for (int a = 0; a < 4; ++a) {
      for (int b = a + 1; b < 4; ++b) lmax = std::max(lmax, norm(at(v[a]) - at(v[b])));
    }
    const double vol = tet_signed_volume(at(v[0]), at(v[1]), at(v[2]), at(v[3]));
    // Relative to the regular tet of the same longest edge (volume l^3 / (6 sqrt 2)).
    const double rel = vol * 6.0 * std::sqrt(2.0) / (lmax * lmax * lmax);
    if (!(std::abs(rel) > 1e-9)) return make_error(where, name + " has zero volume");
    if (rel < 0.0) {
      return make_error(where, name + " is inverted (negative volume " + std::to_string(vol) +
                                   " m^3; expected (v1-v0, v2-v0, v3-v0) right-handed)");
    }
    for (std::int32_t id : v) used[static_cast<std::size_t>(id)] = true;
  }
  if (auto r = check_used(used, where, "tetrahedron"); !r) return r.error();

  TissueModel model;
  model.name = source_name;
  init_nodes(model, nodes);
  model.tetrahedra = tets;
  if (auto r = mesh_detail::add_tet_topology(model, where); !r) return r.error();
  if (auto r = mesh_detail::check_spring_lengths(model, where); !r) return r.error();
  return model;
}

}  // namespace trocar
