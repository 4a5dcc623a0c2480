// Node renumbering for cache locality. The spring-force pass gathers and scatters node data per
// spring; when spring ends have nearby indices those accesses stay in cache (see
// docs/performance.md and physics-references §4: shuffled labels cost up to ~2x). Unstructured
// meshes from Gmsh or assimp arrive in arbitrary order, so a model is renumbered once after it is
// built and before it is stepped.
#pragma once

#include <cstdint>
#include <vector>

#include "trocar/tissue_model.h"

namespace trocar {

/// Renumbers the nodes of `model` by reverse Cuthill-McKee on the spring graph (each connected
/// component from a pseudo-peripheral start node), permutes every per-node array, remaps springs,
/// surface triangles and tetrahedra, and sorts the springs by (lower end, upper end) with the
/// lower index stored as `a`. Geometry and physics are unchanged. Returns, for each old node
/// index, its new index (use it to remap node ids a caller holds, e.g. pinned-node lists).
std::vector<std::int32_t> reorder_nodes_rcm(TissueModel& model);

/// Largest |a - b| over the springs: the bandwidth of the stiffness matrix in nodes (0 without
/// springs). A locality measure for tests and benchmarks.
std::int32_t spring_bandwidth(const TissueModel& model);

}  // namespace trocar
