// Eigen backend of SparseCholesky: simplicial LDLᵀ with Eigen's AMD ordering (MPL-2.0), for builds
// that must not link CHOLMOD (a permissive licence, WebAssembly). Chosen with -DLTMC_SOLVER=eigen.
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <memory>

#include "codec/common/sparse_cholesky.h"

namespace ltmc {
namespace {

using Ldlt = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>>;

// True if every stored entry of L lies below the diagonal (Eigen's LDLᵀ stores none on it).
bool below_diagonal_only(const Eigen::SparseMatrix<double>& l) {
  for (Eigen::Index j = 0; j < l.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(l, j); it; ++it)
      if (it.row() <= j) return false;
  return true;
}

class EigenCholesky : public SparseCholesky {
 public:
  bool factor(LowerTriangle lower, LdltFactor& out) override {
    const uint32_t n = lower.n;
    // Eigen's own copy of the matrix (its indices are ints, ours uint32 below 2^31), then ours freed.
    Eigen::SparseMatrix<double> a = Eigen::Map<const Eigen::SparseMatrix<double>>(
        Eigen::Index(n), Eigen::Index(n), Eigen::Index(lower.row.size()),
        reinterpret_cast<const int*>(lower.column_start.data()), reinterpret_cast<const int*>(lower.row.data()),
        lower.value.data());
    lower = {};
    auto ldlt = std::make_shared<Ldlt>(a);
    Eigen::SparseMatrix<double>().swap(a);
    if (ldlt->info() != Eigen::Success) return fail("the reconstruction system is not positive definite");
    out = LdltFactor{};
    out.n = n;
    // Eigen solves x = P⁻¹ L⁻ᵀ D⁻¹ L⁻¹ P b, with (P b)[P.indices()[i]] = b[i]: row k of the factored
    // matrix is row i of A where P.indices()[i] = k, which is P⁻¹'s index k.
    const auto& inverse = ldlt->permutationPinv().indices();
    out.permutation.assign(inverse.data(), inverse.data() + n);
    const Eigen::VectorXd d = ldlt->vectorD();  // returned by value
    out.diagonal.assign(d.data(), d.data() + n);
    const auto& l = ldlt->matrixL().nestedExpression();  // unit lower, diagonal not stored
    out.column_start.assign(l.outerIndexPtr(), l.outerIndexPtr() + n + 1);
    if (l.isCompressed() && below_diagonal_only(l)) {
      // Read in place, as with CHOLMOD: a copy beside Eigen's would double the peak. The
      // decomposition is this factor's alone, so its arrays may be regrouped into panels; Eigen
      // hands them out only as const.
      out.library_rows = reinterpret_cast<uint32_t*>(const_cast<int*>(l.innerIndexPtr()));  // non-negative ints
      out.library_values = const_cast<double*>(l.valuePtr());
      out.library_storage = ldlt;
    } else {
      out.column_start.assign(1, 0);
      out.row_index.reserve(size_t(l.nonZeros()));  // exactly, not grown by doubling
      out.value.reserve(size_t(l.nonZeros()));
      for (Eigen::Index j = 0; j < Eigen::Index(n); ++j) {
        for (Eigen::SparseMatrix<double>::InnerIterator it(l, j); it; ++it)
          if (it.row() > j) {
            out.row_index.push_back(uint32_t(it.row()));
            out.value.push_back(it.value());
          }
        out.column_start.push_back(uint32_t(out.row_index.size()));
      }
    }
    out.group_into_panels();
    for (double d : out.diagonal)
      if (!(d > 0)) return fail("the reconstruction system is not positive definite");
    return true;
  }

  const std::string& error() const override { return error_; }

 private:
  bool fail(const char* message) {
    error_ = message;
    return false;
  }
  std::string error_;
};

}  // namespace

std::unique_ptr<SparseCholesky> make_eigen_cholesky() { return std::make_unique<EigenCholesky>(); }

}  // namespace ltmc
