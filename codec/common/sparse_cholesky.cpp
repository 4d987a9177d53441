#include "codec/common/sparse_cholesky.h"

namespace ltmc {

std::unique_ptr<SparseCholesky> make_sparse_cholesky(SolverBackend backend) {
  if (backend == SolverBackend::kDefault) backend = LTMC_USE_CHOLMOD ? SolverBackend::kCholmod : SolverBackend::kEigen;
  if (backend == SolverBackend::kEigen) return make_eigen_cholesky();
#if LTMC_USE_CHOLMOD
  return make_cholmod_cholesky();
#else
  return nullptr;
#endif
}

}  // namespace ltmc
