// TissueModel: the static description of one deformable body as flat arrays (structure of arrays).
//
// A model is built once (by a mesh builder plus a parameterization, or by a loader) and is const
// while it is stepped; everything that changes lives in TissueState. One model can drive many
// states (replay, rollback, side-by-side runs). SI units throughout: m, kg, N, s.
//
// The spring law is the dissertation's preloaded linear spring (Wang 2005, Ch. 4-7):
//   tension T = P + k * (l - L) + c * (relative speed along the axis)
// where l is the current length, L the rest length, k the Hooke constant, P the preload (the
// tension the spring carries at rest length) and c the axial damping. T > 0 pulls the two ends
// together. A spring at rest length therefore already pulls with P; the model is in equilibrium at
// rest when the preloads meeting at every free node sum to zero.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "trocar/result.h"
#include "trocar/vec3.h"

namespace trocar {

/// How a node moves.
enum class NodeKind : std::uint8_t {
  kFree = 0,       ///< integrated from forces
  kPinned = 1,     ///< never moves; its velocity is zero
  kKinematic = 2,  ///< moved by the host: position advances by the velocity the host sets
};

/// What a spring represents; informational (reports, parameterization), not used by the kernel.
enum class SpringRole : std::uint8_t {
  kStructural = 0,    ///< nearest-neighbour edge (grid/lattice axis edge, mesh edge)
  kShear = 1,         ///< face diagonal of a grid cell or lattice cube
  kBodyDiagonal = 2,  ///< body diagonal of a lattice cube
  kFlexion = 3,       ///< second-neighbour spring that carries bending (Ch. 5 "flexion spring")
  kAttachment = 4,    ///< joins two bodies or a body to the world
  kOther = 5,
};

struct SpringEnds {
  std::int32_t a = 0, b = 0;  // node indices, a != b
};
struct Triangle {
  std::int32_t v[3] = {0, 0, 0};  // node indices, counter-clockwise seen from outside
};
struct Tetrahedron {
  std::int32_t v[4] = {0, 0, 0, 0};  // node indices, positive volume orientation
};

struct TissueModel {
  std::string name;  // for messages and reports

  // nodes
  std::vector<Vec3> node_rest_pos;     // (nnode) m, the undeformed configuration
  std::vector<double> node_mass;       // (nnode) kg, lumped; > 0 for free nodes
  std::vector<NodeKind> node_kind;     // (nnode)
  std::vector<double> node_damping;    // (nnode) N*s/m, gamma_i: drag against the surroundings

  // springs
  std::vector<SpringEnds> spring_nodes;     // (nspring)
  std::vector<double> spring_rest_length;   // (nspring) m, L > 0
  std::vector<double> spring_stiffness;     // (nspring) N/m, Hooke constant k
  std::vector<double> spring_preload;       // (nspring) N, tension P at rest length (may be < 0)
  std::vector<double> spring_damping;       // (nspring) N*s/m, axial relative damping c
  std::vector<SpringRole> spring_role;      // (nspring)

  // topology kept for collision, rendering, FEM and tet-based parameterization
  std::vector<Triangle> surface_triangles;  // (ntri)
  std::vector<Tetrahedron> tetrahedra;      // (ntet)

  std::int32_t node_count() const { return static_cast<std::int32_t>(node_rest_pos.size()); }
  std::int32_t spring_count() const { return static_cast<std::int32_t>(spring_nodes.size()); }

  /// Appends a spring whose rest length is the rest distance of its ends.
  /// Returns the new spring's index.
  std::int32_t add_spring(std::int32_t a, std::int32_t b, double stiffness, double preload = 0.0,
                          double damping = 0.0, SpringRole role = SpringRole::kStructural);
  /// Appends a node; returns its index.
  std::int32_t add_node(const Vec3& rest_pos, double mass, NodeKind kind = NodeKind::kFree,
                        double damping = 0.0);
  /// Resizes every per-spring array to spring_nodes.size() and every per-node array to
  /// node_rest_pos.size(), filling new entries with neutral values (mass 0, k 0, ...).
  void conform_arrays();
};

/// Checks array sizes and values: finite rest positions, positive mass on free nodes,
/// positive rest lengths, valid node indices, finite and non-negative k, finite P, c >= 0.
/// The error names the model and the first bad entry.
Result<void> validate_model(const TissueModel& model);

/// Net preload force on every node at rest: sum over springs of P * (unit vector to the other end).
/// A model whose free nodes all have zero net preload stays at rest (without gravity).
std::vector<Vec3> rest_preload_imbalance(const TissueModel& model);

/// Sum of node masses, kg.
double total_mass(const TissueModel& model);

}  // namespace trocar
