// Internals shared by the FEM sources (not a public header).
#pragma once

#include <Eigen/Dense>
#include <span>
#include <vector>

#include "trocar/fem.h"

namespace trocar::fem_detail {

Eigen::Matrix3d deformation_gradient(const FemModel& m, std::size_t e, std::span<const Vec3> pos);
/// Rotation of the polar decomposition of F (SVD, reflection fixed so det R = +1).
Eigen::Matrix3d element_rotation(const FemModel& m, std::size_t e, std::span<const Vec3> pos);
/// Per-element rotations (identity for the linear formulation).
void element_rotations(const FemModel& m, FemFormulation f, std::span<const Vec3> pos,
                       std::vector<Eigen::Matrix3d>* rot);
/// force += -R K (R^T x - X) for every element.
void accumulate_forces(const FemModel& m, const std::vector<Eigen::Matrix3d>& rot,
                       std::span<const Vec3> pos, std::span<Vec3> force);

}  // namespace trocar::fem_detail
