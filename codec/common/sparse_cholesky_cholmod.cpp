// CHOLMOD backend of SparseCholesky: CHOLMOD's fill-reducing ordering and its simplicial LDLᵀ,
// copied into an LdltFactor. One cholmod_common per instance, so separate decoders share no state.
#include <cholmod.h>

#include <cstring>

#include "codec/common/sparse_cholesky.h"

namespace ltmc {
namespace {

class CholmodCholesky : public SparseCholesky {
 public:
  CholmodCholesky() {
    cholmod_start(&common_);
    common_.print = 0;
    common_.error_handler = nullptr;
    // The per-frame solve reads a simplicial LDLᵀ (unit L and D apart); ask for that form directly.
    common_.supernodal = CHOLMOD_SIMPLICIAL;
    common_.final_ll = false;
  }
  ~CholmodCholesky() override { cholmod_finish(&common_); }

  bool factor(uint32_t n, std::vector<MatrixEntry> lower, LdltFactor& out) override {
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
    std::vector<MatrixEntry>().swap(lower);
    cholmod_sparse* a = cholmod_triplet_to_sparse(t, t->nnz, &common_);
    cholmod_free_triplet(&t, &common_);
    if (!a) return fail("out of memory for the system matrix");
    cholmod_factor* f = cholmod_analyze(a, &common_);
    bool ok = f && cholmod_factorize(a, f, &common_) && common_.status == CHOLMOD_OK && f->minor >= n;
    cholmod_free_sparse(&a, &common_);
    // Make sure of the layout read below: simplicial, LDLᵀ, packed, columns in order.
    ok = ok && cholmod_change_factor(CHOLMOD_REAL, false, false, true, true, f, &common_) && !f->is_ll && !f->is_super;
    if (ok) copy(*f, n, out);
    if (f) cholmod_free_factor(&f, &common_);
    if (!ok) return fail("the reconstruction system is not positive definite");
    for (double d : out.diagonal)
      if (!(d > 0)) return fail("the reconstruction system is not positive definite");
    return true;
  }

  const std::string& error() const override { return error_; }

 private:
  // Column j of a simplicial LDLᵀ holds D(j,j) first, then L's entries below the diagonal.
  static void copy(const cholmod_factor& f, uint32_t n, LdltFactor& out) {
    const int* p = static_cast<const int*>(f.p);
    const int* i = static_cast<const int*>(f.i);
    const int* nz = static_cast<const int*>(f.nz);
    const double* x = static_cast<const double*>(f.x);
    const int* perm = static_cast<const int*>(f.Perm);
    out = LdltFactor{};
    out.n = n;
    out.permutation.assign(perm, perm + n);
    out.column_start.reserve(size_t(n) + 1);
    out.diagonal.resize(n);
    size_t below_diagonal = 0;  // reserved exactly: grown by doubling, L's copy took up to twice its size
    for (uint32_t j = 0; j < n; ++j) below_diagonal += size_t(nz[j] - 1);
    out.row_index.reserve(below_diagonal);
    out.value.reserve(below_diagonal);
    out.column_start.push_back(0);
    for (uint32_t j = 0; j < n; ++j) {
      out.diagonal[j] = x[p[j]];
      for (int k = p[j] + 1; k < p[j] + nz[j]; ++k) {
        out.row_index.push_back(uint32_t(i[k]));
        out.value.push_back(x[k]);
      }
      out.column_start.push_back(uint32_t(out.row_index.size()));
    }
  }
  bool fail(const char* message) {
    error_ = message;
    return false;
  }
  cholmod_common common_;
  std::string error_;
};

}  // namespace

std::unique_ptr<SparseCholesky> make_cholmod_cholesky() { return std::make_unique<CholmodCholesky>(); }

}  // namespace ltmc
