// CHOLMOD backend of SparseCholesky: CHOLMOD's fill-reducing ordering and its simplicial LDLᵀ,
// which the LdltFactor reads in place. One cholmod_common per factor, so separate decoders share
// no state.
#include <cholmod.h>

#include <memory>

#include "codec/common/sparse_cholesky.h"

namespace ltmc {
namespace {

// A cholmod_common and the factor computed with it, freed together: an LdltFactor reads the
// factor's arrays in place (library_storage), so they live as long as it does.
struct CholmodState {
  cholmod_common common;
  cholmod_factor* factor = nullptr;
  CholmodState() {
    cholmod_start(&common);
    common.print = 0;
    common.error_handler = nullptr;
    // The per-frame solve reads a simplicial LDLᵀ (unit L and D apart); ask for that form directly.
    common.supernodal = CHOLMOD_SIMPLICIAL;
    common.final_ll = false;
  }
  ~CholmodState() {
    if (factor) cholmod_free_factor(&factor, &common);
    cholmod_finish(&common);
  }
  CholmodState(const CholmodState&) = delete;
  CholmodState& operator=(const CholmodState&) = delete;
};

class CholmodCholesky : public SparseCholesky {
 public:
  bool factor(LowerTriangle lower, LdltFactor& out) override {
    const uint32_t n = lower.n;
    auto state = std::make_shared<CholmodState>();
    cholmod_common* common = &state->common;
    // CHOLMOD reads the matrix where it is: a header over our arrays (its int indices are our
    // uint32 ones, all below 2^31), never given to CHOLMOD to free.
    cholmod_sparse matrix{};
    matrix.nrow = matrix.ncol = n;
    matrix.nzmax = lower.row.size();
    matrix.p = lower.column_start.data();
    matrix.i = lower.row.data();
    matrix.x = lower.value.data();
    matrix.stype = -1;  // the lower triangle of a symmetric matrix
    matrix.itype = CHOLMOD_INT;
    matrix.xtype = CHOLMOD_REAL;
    matrix.dtype = CHOLMOD_DOUBLE;
    matrix.sorted = true;
    matrix.packed = true;
    cholmod_sparse* a = &matrix;
    cholmod_factor*& f = state->factor;
    if (row_order_.size() == n) {
      common->nmethods = 1;
      common->method[0].ordering = CHOLMOD_GIVEN;
      f = cholmod_analyze_p(a, reinterpret_cast<int*>(row_order_.data()), nullptr, 0, common);
    } else {
      f = cholmod_analyze(a, common);
    }
    std::vector<uint32_t>().swap(row_order_);
    bool ok = f && cholmod_factorize(a, f, common) && common->status == CHOLMOD_OK && f->minor >= n;
    lower = {};
    // Make sure of the layout read below: simplicial, LDLᵀ, packed, columns in order.
    ok = ok && cholmod_change_factor(CHOLMOD_REAL, false, false, true, true, f, common) && !f->is_ll && !f->is_super;
    if (!ok) return fail("the reconstruction system is not positive definite");
    adopt(state, n, out);
    // What the solve does not read goes now: CHOLMOD's workspace (kept in `common` for the next
    // factorisation, which never comes: one state per factor) and the factor's other arrays, whose
    // permutation and column starts adopt() copied (cholmod_free_factor skips null arrays).
    cholmod_free_work(common);
    free_unread_arrays(*f, common);
    for (double d : out.diagonal)
      if (!(d > 0)) return fail("the reconstruction system is not positive definite");
    return true;
  }

  const std::string& error() const override { return error_; }
  void set_ordering(std::vector<uint32_t> row_order) override { row_order_ = std::move(row_order); }

 private:
  // Column j of a packed simplicial LDLᵀ holds D(j,j) first, then L's entries below the diagonal.
  // D is taken out, and L's entries are moved down over the gaps it leaves, in place: the row
  // indices and values are then LdltFactor's column layout, read where CHOLMOD put them, and
  // grouped into its panels there.
  static void adopt(const std::shared_ptr<CholmodState>& state, uint32_t n, LdltFactor& out) {
    const cholmod_factor& f = *state->factor;
    const int* p = static_cast<const int*>(f.p);
    int* i = static_cast<int*>(f.i);
    double* x = static_cast<double*>(f.x);
    const int* perm = static_cast<const int*>(f.Perm);
    out = LdltFactor{};
    out.n = n;
    out.permutation.assign(perm, perm + n);
    out.column_start.resize(size_t(n) + 1);
    out.diagonal.resize(n);
    uint32_t kept = 0;
    for (uint32_t j = 0; j < n; ++j) {
      out.column_start[j] = kept;
      out.diagonal[j] = x[p[j]];
      for (int k = p[j] + 1; k < p[j + 1]; ++k, ++kept) i[kept] = i[k], x[kept] = x[k];
    }
    out.column_start[n] = kept;
    out.library_rows = reinterpret_cast<uint32_t*>(i);  // non-negative ints, read as their unsigned type
    out.library_values = x;
    out.library_storage = state;
    out.group_into_panels();
  }
  static void free_unread_arrays(cholmod_factor& f, cholmod_common* common) {
    const size_t n = f.n;
    f.Perm = cholmod_free(n, sizeof(int), f.Perm, common);
    f.IPerm = cholmod_free(n, sizeof(int), f.IPerm, common);
    f.ColCount = cholmod_free(n, sizeof(int), f.ColCount, common);
    f.p = cholmod_free(n + 1, sizeof(int), f.p, common);
    f.nz = cholmod_free(n, sizeof(int), f.nz, common);
    f.next = cholmod_free(n + 2, sizeof(int), f.next, common);
    f.prev = cholmod_free(n + 2, sizeof(int), f.prev, common);
  }
  bool fail(const char* message) {
    error_ = message;
    return false;
  }
  std::string error_;
  std::vector<uint32_t> row_order_;  // set_ordering's, for the next factor()
};

}  // namespace

std::unique_ptr<SparseCholesky> make_cholmod_cholesky() { return std::make_unique<CholmodCholesky>(); }

}  // namespace ltmc
