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

// A symmetric n×n matrix by its lower triangle in compressed columns: column j's entries are rows
// row[column_start[j] .. column_start[j + 1]), ascending, each once, with their values. Held so
// rather than as triplets, which take three times the room on a mesh (each edge comes from two
// faces and each diagonal entry from about six).
struct LowerTriangle {
  uint32_t n = 0;
  std::vector<uint32_t> column_start;  // n + 1 offsets
  std::vector<uint32_t> row;
  std::vector<double> value;
};

class SparseCholesky {
 public:
  virtual ~SparseCholesky() = default;
  // Factors the matrix with a fill-reducing ordering. False (with error()) if it is not
  // numerically positive definite. The matrix is taken by value and freed as soon as the library
  // no longer reads it: the factorisation needs the most memory of all the decoder does.
  virtual bool factor(LowerTriangle a, LdltFactor& out) = 0;
  virtual const std::string& error() const = 0;
  // The fill-reducing ordering for the next factor(): row_order[k] is the row eliminated k-th (a
  // permutation of the n rows), in place of the library's own choice. Backends without a use for
  // it (Eigen's) ignore it.
  virtual void set_ordering(std::vector<uint32_t> row_order) { (void)row_order; }
};

enum class SolverBackend { kDefault, kCholmod, kEigen };

// kDefault is the build's choice (LTMC_SOLVER). Returns nullptr for kCholmod in a build without CHOLMOD.
std::unique_ptr<SparseCholesky> make_sparse_cholesky(SolverBackend backend = SolverBackend::kDefault);
std::unique_ptr<SparseCholesky> make_cholmod_cholesky();  // defined only in CHOLMOD builds
std::unique_ptr<SparseCholesky> make_eigen_cholesky();

}  // namespace ltmc
