// Eigen backend of SparseCholesky: simplicial LLᵀ with Eigen's AMD ordering (MPL-2.0), for builds
// that must not link CHOLMOD (a permissive licence, WebAssembly). Chosen with -DLTMC_SOLVER=eigen.
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "codec/sparse_cholesky.h"

namespace ltmc {
namespace {

class EigenCholesky : public SparseCholesky {
 public:
  bool factor(uint32_t n, const std::vector<MatrixEntry>& lower) override {
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(lower.size());
    for (const auto& e : lower) triplets.emplace_back(int(e.row), int(e.col), e.value);
    Eigen::SparseMatrix<double> a(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    a.setFromTriplets(triplets.begin(), triplets.end());  // sums duplicates
    llt_.compute(a);
    n_ = n;
    if (llt_.info() != Eigen::Success) return fail("the reconstruction system is not positive definite");
    return true;
  }

  bool solve(std::vector<double>& rhs, int columns) override {
    for (int c = 0; c < columns; ++c) {
      Eigen::Map<Eigen::VectorXd> b(rhs.data() + size_t(c) * n_, Eigen::Index(n_));
      Eigen::VectorXd x = llt_.solve(b);
      if (llt_.info() != Eigen::Success) return fail("solve failed");
      b = x;
    }
    return true;
  }

  const std::string& error() const override { return error_; }

 private:
  bool fail(const char* message) {
    error_ = message;
    return false;
  }
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> llt_;
  size_t n_ = 0;
  std::string error_;
};

}  // namespace

std::unique_ptr<SparseCholesky> make_eigen_cholesky() { return std::make_unique<EigenCholesky>(); }

}  // namespace ltmc
