#pragma once
// The one factorisation the decoder needs: a sparse symmetric positive definite matrix, factored
// once per key frame into an LdltFactor that every frame of the GOP then solves with. Kept behind
// this interface so that the library computing it (CHOLMOD, or Eigen) can be swapped without
// touching the reconstruction; the per-frame solve is ours (ldlt_factor.h) and the same for both.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "codec/common/ldlt_factor.h"

namespace ltmc {

struct MatrixEntry {
  uint32_t row, col;  // lower triangle: row >= col; duplicates are summed
  double value;
};

class SparseCholesky {
 public:
  virtual ~SparseCholesky() = default;
  // Factors the n×n matrix given by its lower-triangle entries, with a fill-reducing ordering.
  // False (with error()) if it is not numerically positive definite. The entries are taken by value
  // and freed once the library holds the matrix, before the factorisation, which needs the most
  // memory of all the decoder does (the library's factor and its copy into `out`).
  virtual bool factor(uint32_t n, std::vector<MatrixEntry> lower, LdltFactor& out) = 0;
  virtual const std::string& error() const = 0;
};

enum class SolverBackend { kDefault, kCholmod, kEigen };

// kDefault is the build's choice (LTMC_SOLVER). Returns nullptr for kCholmod in a build without CHOLMOD.
std::unique_ptr<SparseCholesky> make_sparse_cholesky(SolverBackend backend = SolverBackend::kDefault);
std::unique_ptr<SparseCholesky> make_cholmod_cholesky();  // defined only in CHOLMOD builds
std::unique_ptr<SparseCholesky> make_eigen_cholesky();

}  // namespace ltmc
