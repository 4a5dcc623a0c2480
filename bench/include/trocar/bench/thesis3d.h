// Helpers of the 3D (Ch. 7) validation cases: a small-displacement linear static solve of a spring
// network with per-DOF prescribed displacements (the uniaxial "free lateral faces" test needs
// roller conditions, which node-level pins cannot express), mesh loading and face measurements.
#pragma once

#include "trocar/bench/assets.h"

#include <cstdint>
#include <string>
#include <vector>

#include "trocar/result.h"
#include "trocar/tissue_model.h"
#include "trocar/vec3.h"

namespace trocar::bench::thesis3d {

/// One prescribed displacement component: u[node][axis] = value (m).
struct DofConstraint {
  std::int32_t node = 0;
  int axis = 0;
  double value = 0.0;
};

struct LinearStaticResult {
  bool ok = false;
  std::vector<Vec3> u;         // (nnode) m
  std::vector<Vec3> reaction;  // (nnode) N, force the constraints apply (zero on free DOFs)
};

/// Solves K u = f on the linearized spring network (K = sum_s k_s e_s e_s^T, rest geometry,
/// preloads ignored: the Ch. 7 models have none) with the given constraints.
LinearStaticResult solve_linear_static(const TissueModel& model,
                                       const std::vector<DofConstraint>& constraints,
                                       const std::vector<Vec3>& force = {});

/// Uniaxial test of a box-shaped model along `axis`: u_axis = 0 on the low face, strain * length
/// on the high face, lateral faces free, three single-DOF pins against rigid motion.
/// Returns E_eff (Pa) from the reaction and the two lateral Poisson ratios from the mean face
/// displacements (lateral axes in increasing order).
struct UniaxialResult {
  bool ok = false;
  double young = 0.0;
  double nu_lateral[2] = {0.0, 0.0};
};
UniaxialResult uniaxial_linear(const TissueModel& model, int axis, double strain);

/// Nonlinear static stretch (solve_static) of a prismatic model along `axis` by a total force
/// `force` (N, negative = compression) spread over the two end faces by tributary surface area;
/// lateral faces free. Rigid motion is removed by weak zero-length attachments of every node to
/// its rest position (stiffness 1e-7 of the mean spring k; their share of the load is below 1e-5).
/// Returns the axial stiffness F / dL (N/m, dL from area-weighted mean face displacements) and the
/// two lateral Poisson ratios fitted over the middle third of the length (away from the ends).
struct StretchResult {
  bool ok = false;
  double stiffness = 0.0;
  double nu_lateral[2] = {0.0, 0.0};
  double end_area = 0.0;  // m^2, area of the loaded face of the mesh
  int iterations = 0;
};
StretchResult stretch_static(const TissueModel& model, int axis, double force);

/// Nonlinear static torsion (solve_static) about the z axis through the centre of the bounding
/// box: the z = min face pinned, the z = max face kinematic and rotated by `angle` (rad).
/// Returns the torque the rotated end carries (N*m) and the twist rate angle / length (rad/m).
struct TorsionResult {
  bool ok = false;
  double torque = 0.0;
  double twist_rate = 0.0;
  int iterations = 0;
};
TorsionResult torsion_static(const TissueModel& model, double angle);

/// A BCC lattice of n x n x n corners (spacing h) whose inner nodes are moved by up to
/// `jitter` * h along each axis (deterministic seed), rebuilt as an unstructured tet mesh.
Result<TissueModel> jittered_bcc(int n, double h, double jitter, unsigned seed);

/// Loads a repository Gmsh tet mesh (relative path) as a TissueModel.
Result<TissueModel> load_asset_tets(const std::string& relative);

/// Absolute path of a repository asset (e.g. "assets/meshes/cube_10.msh"): $TROCAR_SOURCE_DIR
/// if set, else the source directory compiled in, else the working directory and its parents.
using trocar::bench::asset_path;  // bench/include/trocar/bench/assets.h

/// Bounding box of the rest positions.
void bounds(const TissueModel& model, Vec3* lo, Vec3* hi);

}  // namespace trocar::bench::thesis3d
