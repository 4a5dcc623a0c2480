// Assembly of the linearised system  a_m M + a_c C + a_k K  of a tissue at (pos, vel), where
// K = -df/dx (spring stiffness with geometric preload term, plus attachments) and C = -df/dv
// (axial spring damping, node damping, attachment damping). Shared by the implicit integrator
// and the static solver.
#pragma once

#include <span>
#include <vector>

#include <Eigen/SparseCore>

#include "block_system.h"
#include "trocar/step.h"

namespace trocar::detail {

void assemble_system(const TissueModel& model, std::span<const Vec3> pos,
                     const StepInputs& inputs, double mass_coef, double damping_coef,
                     double stiffness_coef, bool clamp_compression, BlockSystem& sys);

/// Copies a BlockSystem into an Eigen sparse matrix, replacing the rows and columns of fixed
/// nodes by identity.
void to_eigen(const BlockSystem& sys, const std::vector<std::uint8_t>& fixed,
              Eigen::SparseMatrix<double>& out, std::vector<Eigen::Triplet<double>>& triplets);

}  // namespace trocar::detail
