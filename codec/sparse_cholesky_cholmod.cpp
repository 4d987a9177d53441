// CHOLMOD backend of SparseCholesky: supernodal or simplicial as CHOLMOD chooses, with its default
// fill-reducing ordering. One cholmod_common per instance, so separate decoders share no state.
#include <cholmod.h>

#include <cstring>

#include "codec/sparse_cholesky.h"

namespace ltmc {
namespace {

class CholmodCholesky : public SparseCholesky {
 public:
  CholmodCholesky() {
    cholmod_start(&common_);
    common_.print = 0;
    common_.error_handler = nullptr;
  }
  ~CholmodCholesky() override {
    if (factor_) cholmod_free_factor(&factor_, &common_);
    cholmod_finish(&common_);
  }

  bool factor(uint32_t n, const std::vector<MatrixEntry>& lower) override {
    if (factor_) cholmod_free_factor(&factor_, &common_);
    n_ = n;
    cholmod_triplet* t = cholmod_allocate_triplet(n, n, lower.size(), -1, CHOLMOD_REAL, &common_);
    if (!t) return fail("out of memory for the system matrix");
    auto* ri = static_cast<int*>(t->i);
    auto* ci = static_cast<int*>(t->j);
    auto* x = static_cast<double*>(t->x);
    for (size_t k = 0; k < lower.size(); ++k) {
      ri[k] = int(lower[k].row);
      ci[k] = int(lower[k].col);
      x[k] = lower[k].value;
    }
    t->nnz = lower.size();
    cholmod_sparse* a = cholmod_triplet_to_sparse(t, lower.size(), &common_);
    cholmod_free_triplet(&t, &common_);
    if (!a) return fail("out of memory for the system matrix");
    factor_ = cholmod_analyze(a, &common_);
    bool ok = factor_ && cholmod_factorize(a, factor_, &common_);
    cholmod_free_sparse(&a, &common_);
    if (!ok || common_.status != CHOLMOD_OK || factor_->minor < n)
      return fail("the reconstruction system is not positive definite");
    return true;
  }

  bool solve(std::vector<double>& rhs, int columns) override {
    if (!factor_) return fail("no factorisation");
    cholmod_dense* b = cholmod_allocate_dense(n_, columns, n_, CHOLMOD_REAL, &common_);
    if (!b) return fail("out of memory for the right-hand side");
    std::memcpy(b->x, rhs.data(), sizeof(double) * n_ * columns);
    cholmod_dense* x = cholmod_solve(CHOLMOD_A, factor_, b, &common_);
    cholmod_free_dense(&b, &common_);
    if (!x) return fail("solve failed");
    std::memcpy(rhs.data(), x->x, sizeof(double) * n_ * columns);
    cholmod_free_dense(&x, &common_);
    return true;
  }

  const std::string& error() const override { return error_; }

 private:
  bool fail(const char* message) {
    error_ = message;
    return false;
  }
  cholmod_common common_;
  cholmod_factor* factor_ = nullptr;
  size_t n_ = 0;
  std::string error_;
};

}  // namespace

std::unique_ptr<SparseCholesky> make_cholmod_cholesky() { return std::make_unique<CholmodCholesky>(); }

}  // namespace ltmc
