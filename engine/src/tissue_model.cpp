#include "trocar/tissue_model.h"

#include <cmath>
#include <string>

namespace trocar {

std::int32_t TissueModel::add_node(const Vec3& rest_pos, double mass, NodeKind kind,
                                   double damping) {
  node_rest_pos.push_back(rest_pos);
  node_mass.push_back(mass);
  node_kind.push_back(kind);
  node_damping.push_back(damping);
  return node_count() - 1;
}

std::int32_t TissueModel::add_spring(std::int32_t a, std::int32_t b, double stiffness,
                                     double preload, double damping, SpringRole role) {
  spring_nodes.push_back({a, b});
  spring_rest_length.push_back(norm(node_rest_pos[static_cast<std::size_t>(b)] -
                                    node_rest_pos[static_cast<std::size_t>(a)]));
  spring_stiffness.push_back(stiffness);
  spring_preload.push_back(preload);
  spring_damping.push_back(damping);
  spring_role.push_back(role);
  return spring_count() - 1;
}

void TissueModel::conform_arrays() {
  const std::size_t n = node_rest_pos.size();
  node_mass.resize(n, 0.0);
  node_kind.resize(n, NodeKind::kFree);
  node_damping.resize(n, 0.0);
  const std::size_t s = spring_nodes.size();
  spring_rest_length.resize(s, 0.0);
  spring_stiffness.resize(s, 0.0);
  spring_preload.resize(s, 0.0);
  spring_damping.resize(s, 0.0);
  spring_role.resize(s, SpringRole::kStructural);
}

namespace {
std::string where_of(const TissueModel& m) {
  return m.name.empty() ? std::string("tissue") : "tissue '" + m.name + "'";
}
}  // namespace

Result<void> validate_model(const TissueModel& m) {
  const std::string where = where_of(m);
  const std::size_t n = m.node_rest_pos.size();
  if (m.node_mass.size() != n || m.node_kind.size() != n || m.node_damping.size() != n)
    return make_error(where, "per-node arrays differ in length from node_rest_pos (" +
                                 std::to_string(n) + " nodes)");
  const std::size_t s = m.spring_nodes.size();
  if (m.spring_rest_length.size() != s || m.spring_stiffness.size() != s ||
      m.spring_preload.size() != s || m.spring_damping.size() != s || m.spring_role.size() != s)
    return make_error(where, "per-spring arrays differ in length from spring_nodes (" +
                                 std::to_string(s) + " springs)");
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_finite(m.node_rest_pos[i]))
      return make_error(where, "node " + std::to_string(i) + " has a non-finite rest position");
    const double mass = m.node_mass[i];
    if (!std::isfinite(mass) || mass < 0.0 ||
        (m.node_kind[i] == NodeKind::kFree && !(mass > 0.0)))
      return make_error(where, "node " + std::to_string(i) + " has non-positive mass " +
                                   std::to_string(mass) + " kg (free nodes need mass > 0)");
    if (!std::isfinite(m.node_damping[i]) || m.node_damping[i] < 0.0)
      return make_error(where, "node " + std::to_string(i) + " has negative or non-finite damping");
  }
  const auto nn = static_cast<std::int32_t>(n);
  for (std::size_t e = 0; e < s; ++e) {
    const auto [a, b] = m.spring_nodes[e];
    const std::string sp = "spring " + std::to_string(e);
    if (a < 0 || b < 0 || a >= nn || b >= nn)
      return make_error(where, sp + " refers to a node outside 0.." + std::to_string(nn - 1));
    if (a == b) return make_error(where, sp + " joins node " + std::to_string(a) + " to itself");
    if (!(m.spring_rest_length[e] > 0.0) || !std::isfinite(m.spring_rest_length[e]))
      return make_error(where, sp + " has zero or invalid rest length (nodes " + std::to_string(a) +
                                   ", " + std::to_string(b) + ")");
    if (!std::isfinite(m.spring_stiffness[e]) || m.spring_stiffness[e] < 0.0)
      return make_error(where, sp + " has negative or non-finite stiffness");
    if (!std::isfinite(m.spring_preload[e]))
      return make_error(where, sp + " has a non-finite preload");
    if (!std::isfinite(m.spring_damping[e]) || m.spring_damping[e] < 0.0)
      return make_error(where, sp + " has negative or non-finite damping");
  }
  for (std::size_t t = 0; t < m.surface_triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (m.surface_triangles[t].v[k] < 0 || m.surface_triangles[t].v[k] >= nn)
        return make_error(where, "triangle " + std::to_string(t) + " refers to a missing node");
  for (std::size_t t = 0; t < m.tetrahedra.size(); ++t)
    for (int k = 0; k < 4; ++k)
      if (m.tetrahedra[t].v[k] < 0 || m.tetrahedra[t].v[k] >= nn)
        return make_error(where, "tetrahedron " + std::to_string(t) + " refers to a missing node");
  return {};
}

std::vector<Vec3> rest_preload_imbalance(const TissueModel& m) {
  std::vector<Vec3> net(m.node_rest_pos.size());
  for (std::size_t e = 0; e < m.spring_nodes.size(); ++e) {
    const auto [a, b] = m.spring_nodes[e];
    const Vec3 d = m.node_rest_pos[static_cast<std::size_t>(b)] -
                   m.node_rest_pos[static_cast<std::size_t>(a)];
    const double l = norm(d);
    if (l <= 0.0) continue;
    const Vec3 f = d * (m.spring_preload[e] / l);  // force on a: P pulls a toward b
    net[static_cast<std::size_t>(a)] += f;
    net[static_cast<std::size_t>(b)] -= f;
  }
  return net;
}

double total_mass(const TissueModel& m) {
  double s = 0.0;
  for (double v : m.node_mass) s += v;
  return s;
}

}  // namespace trocar
