// Reverse Cuthill-McKee node renumbering (George & Liu's pseudo-peripheral start node).
#include "trocar/mesh_reorder.h"

#include <algorithm>
#include <cstdlib>
#include <numeric>
#include <utility>

namespace trocar {

namespace {

struct Graph {
  std::vector<std::int32_t> start;  // (n+1) CSR offsets
  std::vector<std::int32_t> adj;    // neighbours, each list sorted by degree then index
  std::int32_t degree(std::int32_t v) const { return start[v + 1] - start[v]; }
};

Graph spring_graph(const TissueModel& model) {
  const std::int32_t n = model.node_count();
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  pairs.reserve(model.spring_nodes.size() * 2);
  for (const SpringEnds& s : model.spring_nodes) {
    if (s.a == s.b) continue;
    pairs.emplace_back(s.a, s.b);
    pairs.emplace_back(s.b, s.a);
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  Graph g;
  g.start.assign(static_cast<std::size_t>(n) + 1, 0);
  for (const auto& p : pairs) ++g.start[static_cast<std::size_t>(p.first) + 1];
  std::partial_sum(g.start.begin(), g.start.end(), g.start.begin());
  g.adj.resize(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) g.adj[i] = pairs[i].second;
  for (std::int32_t v = 0; v < n; ++v) {
    std::sort(g.adj.begin() + g.start[v], g.adj.begin() + g.start[v + 1],
              [&g](std::int32_t x, std::int32_t y) {
                return std::make_pair(g.degree(x), x) < std::make_pair(g.degree(y), y);
              });
  }
  return g;
}

/// Breadth-first levels from `root`; returns the last level's nodes and the depth.
std::pair<std::vector<std::int32_t>, std::int32_t> last_level(const Graph& g, std::int32_t root,
                                                              std::vector<std::int32_t>& mark,
                                                              std::int32_t stamp) {
  std::vector<std::int32_t> level{root}, next;
  mark[static_cast<std::size_t>(root)] = stamp;
  std::int32_t depth = 0;
  for (;;) {
    next.clear();
    for (std::int32_t v : level) {
      for (std::int32_t i = g.start[v]; i < g.start[v + 1]; ++i) {
        const std::int32_t w = g.adj[static_cast<std::size_t>(i)];
        if (mark[static_cast<std::size_t>(w)] != stamp) {
          mark[static_cast<std::size_t>(w)] = stamp;
          next.push_back(w);
        }
      }
    }
    if (next.empty()) return {level, depth};
    level.swap(next);
    ++depth;
  }
}

}  // namespace

std::vector<std::int32_t> reorder_nodes_rcm(TissueModel& model) {
  const std::int32_t n = model.node_count();
  const Graph g = spring_graph(model);
  std::vector<std::int32_t> order;  // Cuthill-McKee order: order[new] = old
  order.reserve(static_cast<std::size_t>(n));
  std::vector<bool> placed(static_cast<std::size_t>(n), false);
  std::vector<std::int32_t> mark(static_cast<std::size_t>(n), -1);
  std::int32_t stamp = 0;
  for (std::int32_t seed = 0; seed < n; ++seed) {
    if (placed[static_cast<std::size_t>(seed)]) continue;
    // Pseudo-peripheral node: walk to a minimum-degree node of the deepest BFS level while the
    // depth keeps growing (a handful of sweeps at most).
    std::int32_t root = seed;
    auto [level, depth] = last_level(g, root, mark, stamp++);
    for (int sweep = 0; sweep < 8; ++sweep) {
      const std::int32_t cand = *std::min_element(
          level.begin(), level.end(), [&g](std::int32_t x, std::int32_t y) {
            return std::make_pair(g.degree(x), x) < std::make_pair(g.degree(y), y);
          });
      auto [level2, depth2] = last_level(g, cand, mark, stamp++);
      if (depth2 <= depth) break;
      root = cand;
      level = std::move(level2);
      depth = depth2;
    }
    const std::size_t head0 = order.size();
    order.push_back(root);
    placed[static_cast<std::size_t>(root)] = true;
    for (std::size_t head = head0; head < order.size(); ++head) {
      const std::int32_t v = order[head];
      for (std::int32_t i = g.start[v]; i < g.start[v + 1]; ++i) {
        const std::int32_t w = g.adj[static_cast<std::size_t>(i)];
        if (!placed[static_cast<std::size_t>(w)]) {
          placed[static_cast<std::size_t>(w)] = true;
          order.push_back(w);
        }
      }
    }
  }
  std::reverse(order.begin(), order.end());
  std::vector<std::int32_t> new_of_old(static_cast<std::size_t>(n));
  for (std::int32_t i = 0; i < n; ++i) new_of_old[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] = i;

  auto permute_nodes = [&order, n](auto& array) {
    if (array.size() != static_cast<std::size_t>(n)) return;  // leave unconformed arrays alone
    auto copy = array;
    for (std::int32_t i = 0; i < n; ++i) array[static_cast<std::size_t>(i)] = copy[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])];
  };
  permute_nodes(model.node_rest_pos);
  permute_nodes(model.node_mass);
  permute_nodes(model.node_kind);
  permute_nodes(model.node_damping);
  auto remap = [&new_of_old](std::int32_t& id) { id = new_of_old[static_cast<std::size_t>(id)]; };
  for (Triangle& t : model.surface_triangles) {
    for (std::int32_t& id : t.v) remap(id);
  }
  for (Tetrahedron& t : model.tetrahedra) {
    for (std::int32_t& id : t.v) remap(id);
  }
  for (SpringEnds& s : model.spring_nodes) {
    remap(s.a);
    remap(s.b);
    if (s.a > s.b) std::swap(s.a, s.b);
  }

  // Springs in (a, b) order so the force pass walks the node arrays forward.
  const std::size_t ns = model.spring_nodes.size();
  std::vector<std::size_t> sorder(ns);
  std::iota(sorder.begin(), sorder.end(), std::size_t{0});
  std::stable_sort(sorder.begin(), sorder.end(), [&model](std::size_t x, std::size_t y) {
    const SpringEnds& p = model.spring_nodes[x];
    const SpringEnds& q = model.spring_nodes[y];
    return std::make_pair(p.a, p.b) < std::make_pair(q.a, q.b);
  });
  auto permute_springs = [&sorder, ns](auto& array) {
    if (array.size() != ns) return;
    auto copy = array;
    for (std::size_t i = 0; i < ns; ++i) array[i] = copy[sorder[i]];
  };
  permute_springs(model.spring_nodes);
  permute_springs(model.spring_rest_length);
  permute_springs(model.spring_stiffness);
  permute_springs(model.spring_preload);
  permute_springs(model.spring_damping);
  permute_springs(model.spring_role);
  return new_of_old;
}

std::int32_t spring_bandwidth(const TissueModel& model) {
  std::int32_t bw = 0;
  for (const SpringEnds& s : model.spring_nodes) bw = std::max(bw, std::abs(s.a - s.b));
  return bw;
}

}  // namespace trocar
