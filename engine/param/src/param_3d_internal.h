// Internals shared by the 3D parameterization files (param_3d*.cpp). Not a public header.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "trocar/param_3d.h"
#include "trocar/tissue_model.h"

namespace trocar::param3d {

/// Node -> incident springs, compressed rows: springs of node m are
/// spring[offset[m] .. offset[m+1]).
struct NodeSprings {
  std::vector<std::int32_t> offset;  // (nnode + 1)
  std::vector<std::int32_t> spring;  // (2 nspring)
};
NodeSprings node_springs(const TissueModel& model);

/// Unit direction of spring s seen from node m (from m to the other end); rest geometry.
Vec3 spring_direction(const TissueModel& model, std::int32_t s, std::int32_t m);

/// The 15 distinct components of a symmetric 4th-order tensor in 3D: index quadruple, multiplicity
/// (how many of the 81 entries share it) and the value of sym(delta delta) =
/// d_ab d_cd + d_ac d_bd + d_ad d_bc for that component (3 for aaaa, 1 for aabb, else 0).
struct SymComponent {
  int idx[4];
  double multiplicity;
  double delta_sym;
};
extern const SymComponent kSymComponents[15];

/// e_a e_b e_c e_d for component c.
double monomial(const SymComponent& c, const Vec3& e);

/// Least-squares solve for unstructured tet meshes (param_3d_tet.cpp): fills spring_stiffness.
/// `target` is the per-node stiffness target sum k U^2 (N*m). Returns an error text or empty.
struct TetSolveStats {
  int iterations = 0;     // summed active-set iterations over the node problems
  int failed_nodes = 0;   // node problems the solver could not finish (fallback used)
  int refine_sweeps = 0;  // block Gauss-Seidel sweeps over node stars
  int scaling_sweeps = 0; // symmetric scaling sweeps to meet the stiffness condition
  double scaling_residual = 0.0;  // max relative stiffness residual after scaling
};
std::string solve_tet_lsq(TissueModel& model, const std::vector<double>& target,
                          TetSolveStats& stats);

/// Symmetric scaling k_ab <- s_a s_b k_ab so that sum_i k_i U_i^2 = target_m at every node
/// (nodes with target 0 are left alone). Returns sweeps used; `residual` the final max relative
/// error.
int scale_to_stiffness_targets(TissueModel& model, const NodeSprings& adj,
                               const std::vector<double>& target, double* residual);

}  // namespace trocar::param3d
