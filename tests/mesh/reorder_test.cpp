// Reverse Cuthill-McKee renumbering: bandwidth goes down, geometry and per-node data follow.
#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>
#include <random>

#include "mesh_test_util.h"
#include "trocar/mesh_builders.h"
#include "trocar/mesh_reorder.h"

using namespace trocar;
using namespace trocar::test;

namespace {

/// Renumbers nodes by a fixed pseudo-random permutation (simulates an unordered mesh file).
void shuffle_nodes(TissueModel& m, unsigned seed) {
  const auto n = static_cast<std::size_t>(m.node_count());
  std::vector<std::int32_t> perm(n);  // perm[old] = new
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937 rng(seed);
  std::shuffle(perm.begin(), perm.end(), rng);
  auto apply = [&](auto& array) {
    auto copy = array;
    for (std::size_t i = 0; i < n; ++i) array[static_cast<std::size_t>(perm[i])] = copy[i];
  };
  apply(m.node_rest_pos);
  apply(m.node_mass);
  apply(m.node_kind);
  apply(m.node_damping);
  for (auto& s : m.spring_nodes) {
    s.a = perm[static_cast<std::size_t>(s.a)];
    s.b = perm[static_cast<std::size_t>(s.b)];
  }
  for (auto& t : m.surface_triangles) {
    for (auto& v : t.v) v = perm[static_cast<std::size_t>(v)];
  }
  for (auto& t : m.tetrahedra) {
    for (auto& v : t.v) v = perm[static_cast<std::size_t>(v)];
  }
}

}  // namespace

TEST_CASE("rcm: a shuffled BCC lattice gets back a lattice-like bandwidth", "[mesh][reorder]") {
  BccLatticeDef def;
  def.nx = def.ny = def.nz = 8;
  def.spacing = 0.01;
  auto built = build_bcc_lattice(def);
  REQUIRE(built.ok());
  TissueModel m = *built;
  // Tag nodes with distinct masses and one pinned node so we can follow them.
  for (std::size_t i = 0; i < m.node_mass.size(); ++i) m.node_mass[i] = 1.0 + static_cast<double>(i);
  m.node_kind[5] = NodeKind::kPinned;
  const double vol_before = tet_volume_sum(m.node_rest_pos, m.tetrahedra);

  shuffle_nodes(m, 12345);
  const std::int32_t shuffled_bw = spring_bandwidth(m);
  const TissueModel before = m;
  const std::vector<std::int32_t> new_of_old = reorder_nodes_rcm(m);
  const std::int32_t rcm_bw = spring_bandwidth(m);
  INFO("bandwidth shuffled " << shuffled_bw << ", after RCM " << rcm_bw);
  CHECK(shuffled_bw > m.node_count() / 2);
  // The natural BCC numbering of an 8^3 block has bandwidth ~ nx*ny + cells-per-layer; RCM must do
  // at least as well as a small multiple of one layer (8*8 + 7*7 = 113 nodes).
  CHECK(rcm_bw < 2 * 113);

  // Per-node data moved with the nodes.
  REQUIRE(new_of_old.size() == before.node_rest_pos.size());
  for (std::size_t old = 0; old < new_of_old.size(); ++old) {
    const auto nw = static_cast<std::size_t>(new_of_old[old]);
    CHECK(m.node_rest_pos[nw] == before.node_rest_pos[old]);
    CHECK(m.node_mass[nw] == before.node_mass[old]);
    CHECK(m.node_kind[nw] == before.node_kind[old]);
  }
  // It is a permutation.
  std::vector<std::int32_t> sorted = new_of_old;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) REQUIRE(sorted[i] == static_cast<std::int32_t>(i));
  // Springs still match geometry, sorted by (a, b) with a < b; roles travelled with their springs.
  CHECK(rest_lengths_match_geometry(m));
  CHECK(m.spring_count() == before.spring_count());
  for (std::size_t s = 1; s < m.spring_nodes.size(); ++s) {
    CHECK(m.spring_nodes[s].a < m.spring_nodes[s].b);
    CHECK(std::make_pair(m.spring_nodes[s - 1].a, m.spring_nodes[s - 1].b) <
          std::make_pair(m.spring_nodes[s].a, m.spring_nodes[s].b));
  }
  CHECK(count_role(m, SpringRole::kBodyDiagonal) == count_role(before, SpringRole::kBodyDiagonal));
  CHECK(role_lengths_are(m, SpringRole::kBodyDiagonal, 0.01 * std::sqrt(3.0) / 2.0));
  // Elements still positive and outward.
  double min_vol = 0.0;
  CHECK(tet_volume_sum(m.node_rest_pos, m.tetrahedra, &min_vol) == Approx(vol_before).epsilon(1e-12));
  CHECK(min_vol > 0.0);
  CHECK(enclosed_volume(m.node_rest_pos, m.surface_triangles) == Approx(vol_before).epsilon(1e-12));
}

TEST_CASE("rcm: disconnected pieces and isolated nodes are all numbered", "[mesh][reorder]") {
  ChainDef def;
  def.node_count = 5;
  auto a = build_chain(def);
  REQUIRE(a.ok());
  TissueModel m = *a;
  // A second chain, joined to nothing, and an isolated node.
  const std::int32_t off = m.node_count();
  for (int i = 0; i < 3; ++i) {
    m.node_rest_pos.push_back({double(i), 1.0, 0.0});
  }
  m.node_rest_pos.push_back({9.0, 9.0, 9.0});
  m.node_mass.resize(m.node_rest_pos.size(), 0.0);
  m.node_kind.resize(m.node_rest_pos.size(), NodeKind::kFree);
  m.node_damping.resize(m.node_rest_pos.size(), 0.0);
  for (int i = 0; i < 2; ++i) {
    m.spring_nodes.push_back({off + i, off + i + 1});
    m.spring_rest_length.push_back(1.0);
    m.spring_stiffness.push_back(0.0);
    m.spring_preload.push_back(0.0);
    m.spring_damping.push_back(0.0);
    m.spring_role.push_back(SpringRole::kStructural);
  }
  const auto map = reorder_nodes_rcm(m);
  std::vector<std::int32_t> sorted = map;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) CHECK(sorted[i] == static_cast<std::int32_t>(i));
  CHECK(rest_lengths_match_geometry(m));
  CHECK(spring_bandwidth(m) <= 2);  // chains: neighbours and second neighbours
}
