// Private helpers shared by the mesh builders (mesh_builders.cpp, mesh_unstructured.cpp).
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "trocar/result.h"
#include "trocar/tissue_model.h"

namespace trocar::mesh_detail {

/// Undirected edge key: smaller index in the high 32 bits, so sorted keys group by first node.
inline std::uint64_t edge_key(std::int32_t a, std::int32_t b) {
  const auto lo = static_cast<std::uint32_t>(a < b ? a : b);
  const auto hi = static_cast<std::uint32_t>(a < b ? b : a);
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}
inline std::int32_t edge_first(std::uint64_t key) { return static_cast<std::int32_t>(key >> 32); }
inline std::int32_t edge_second(std::uint64_t key) {
  return static_cast<std::int32_t>(key & 0xffffffffu);
}

/// Starts a model with `nodes` as rest positions, all free, mass 0, damping 0.
void init_nodes(TissueModel& model, std::vector<Vec3> nodes);

/// Appends a spring with k = P = c = 0 and rest length = rest distance of the ends.
void push_spring(TissueModel& model, std::int32_t a, std::int32_t b, SpringRole role);

/// Reserves room for `count` springs in every per-spring array.
void reserve_springs(TissueModel& model, std::int64_t count);

/// Fails if any spring has a zero (or non-finite) rest length; names `where` and the spring.
Result<void> check_spring_lengths(const TissueModel& model, const std::string& where);

/// Tet assembly shared by build_tet_mesh and build_bcc_lattice: one kStructural spring per unique
/// edge (sorted by first node) and the boundary faces as outward CCW triangles. Tets must already
/// be positively oriented. Fails on a face shared by more than two tets.
Result<void> add_tet_topology(TissueModel& model, const std::string& where);

/// Finds pairs of coincident nodes (distance <= 1e-10 of the bounding-box diagonal). Returns
/// true and the pair if one exists.
bool find_coincident_nodes(const std::vector<Vec3>& nodes, std::int32_t* first,
                           std::int32_t* second);

/// Checks a structured count/spacing definition: counts >= minimum, spacing finite and > 0, total
/// node count within int32.
Result<void> check_counts(const std::string& where, std::int64_t nodes_total,
                          std::initializer_list<std::int32_t> counts, std::int32_t minimum);
Result<void> check_spacing(const std::string& where, const char* field, double value);

/// Bytes one tissue node costs at run time, as an upper estimate: model, state, guard rollback
/// copies, ~14 springs with their parameters, contact and solver scratch (docs/security.md).
inline constexpr std::int64_t kTissueBytesPerNode = 4096;
/// Bytes one tissue may take: half the physical memory, at most 8 GiB.
std::int64_t tissue_memory_budget();
/// Fails (before anything is allocated) when `nodes_total` nodes exceed tissue_memory_budget().
Result<void> check_memory_estimate(const std::string& where, std::int64_t nodes_total);

std::string node_list(std::initializer_list<std::int32_t> ids);

}  // namespace trocar::mesh_detail
