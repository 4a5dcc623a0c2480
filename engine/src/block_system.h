// BlockSystem: a symmetric 3x3-block sparse matrix with the sparsity of a spring network,
// used by the implicit integrator and the static solver.
//
// The pattern (one diagonal block per node, one off-diagonal block per spring end pair) is built
// once per model; after that assembly, matrix-vector products and the preconditioned CG solve run
// without allocating. Blocks are stored in CSR order by block row.
#pragma once

#include <cstdint>
#include <vector>

#include "trocar/spring_jacobian.h"
#include "trocar/tissue_model.h"

namespace trocar::detail {

struct BlockSystem {
  std::int32_t n = 0;                     // block rows (nodes)
  std::vector<std::int32_t> row_begin;    // (n+1)
  std::vector<std::int32_t> col;          // (nblocks) block column of each stored block
  std::vector<Mat3> block;                // (nblocks)
  std::vector<std::int32_t> diag_slot;    // (n) slot of block (i,i)
  std::vector<std::int32_t> spring_ab;    // (nspring) slot of block (a,b)
  std::vector<std::int32_t> spring_ba;    // (nspring) slot of block (b,a)
  const TissueModel* model = nullptr;     // the model the pattern was built for
  std::size_t model_springs = 0, model_nodes = 0;

  /// Builds the pattern for `m` if it is not built for it already (allocates on first use only).
  void prepare(const TissueModel& m);
  void set_zero();
  /// y = A x over 3n-vectors.
  void multiply(const double* x, double* y) const;
};

/// Preconditioned CG on a BlockSystem. Rows flagged in `fixed` are treated as identity rows with
/// zero right-hand side (Dirichlet), which keeps the matrix SPD when the free part is.
struct BlockCg {
  std::vector<double> r, z, p, q;          // (3n) work vectors
  std::vector<Mat3> inv_diag;              // (n) block-Jacobi preconditioner
  void prepare(std::int32_t n);
  /// Solves A x = b in place of x (x holds the initial guess). Returns iterations; sets
  /// *converged and *relative_residual.
  int solve(const BlockSystem& a, const std::vector<std::uint8_t>& fixed, const double* b,
            double* x, int max_iterations, double tolerance, bool* converged,
            double* relative_residual);
};

/// Inverse of a 3x3 matrix; identity if singular.
Mat3 inverse3(const Mat3& m);

}  // namespace trocar::detail
