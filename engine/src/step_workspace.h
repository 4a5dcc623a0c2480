// StepWorkspace::Impl: the scratch buffers of step(), sized on first use for a model.
#pragma once

#include <vector>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "block_system.h"
#include "trocar/step.h"

namespace trocar {

struct StepWorkspace::Impl {
  std::vector<Vec3> force;        // (n) N
  std::vector<Vec3> x_new;        // (n) m, Newton iterate positions
  std::vector<Vec3> v_new;        // (n) m/s, Newton iterate velocities
  std::vector<double> rhs;        // (3n)
  std::vector<double> delta;      // (3n)
  std::vector<std::uint8_t> fixed;  // (n) 1 for pinned and kinematic nodes
  detail::BlockSystem system;
  detail::BlockCg cg;
  // sparse Cholesky path (allocates in factorisation; the CG path does not)
  Eigen::SparseMatrix<double> sparse;
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  bool ldlt_analyzed = false;
  Eigen::VectorXd eigen_rhs, eigen_sol;

  /// Sizes every buffer for `model` (no-op when already sized).
  void prepare(const TissueModel& model);
};

}  // namespace trocar
