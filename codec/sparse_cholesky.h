#pragma once
// The one linear solver the decoder needs: factor a sparse symmetric positive definite matrix
// once, then solve for many right-hand sides. Kept behind this interface so that the backend
// (CHOLMOD today) can be swapped without touching the reconstruction.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace ltmc {

struct MatrixEntry {
  uint32_t row, col;  // lower triangle: row >= col; duplicates are summed
  double value;
};

class SparseCholesky {
 public:
  virtual ~SparseCholesky() = default;
  // Factors the n×n matrix given by its lower-triangle entries. False (with error()) if it is not
  // numerically positive definite.
  virtual bool factor(uint32_t n, const std::vector<MatrixEntry>& lower) = 0;
  // Solves A X = B in place for `columns` right-hand sides stored column after column (n each).
  virtual bool solve(std::vector<double>& rhs, int columns) = 0;
  virtual const std::string& error() const = 0;
};

enum class SolverBackend { kDefault, kCholmod, kEigen };

// kDefault is the build's choice (LTMC_SOLVER). Returns nullptr for kCholmod in a build without CHOLMOD.
std::unique_ptr<SparseCholesky> make_sparse_cholesky(SolverBackend backend = SolverBackend::kDefault);
std::unique_ptr<SparseCholesky> make_cholmod_cholesky();  // defined only in CHOLMOD builds
std::unique_ptr<SparseCholesky> make_eigen_cholesky();

}  // namespace ltmc
