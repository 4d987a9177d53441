#include "codec/common/sparse_cholesky.h"

#include <algorithm>
#include <utility>

namespace ltmc {

LowerTriangle lower_triangle_of(uint32_t n, const std::vector<MatrixEntry>& entries) {
  // Counted into columns in the order given, then each column's rows sorted (stably: duplicates
  // keep their order) and summed.
  std::vector<uint32_t> start(size_t(n) + 1, 0);
  for (const MatrixEntry& e : entries) ++start[size_t(e.col) + 1];
  for (uint32_t j = 0; j < n; ++j) start[j + 1] += start[j];
  std::vector<std::pair<uint32_t, double>> by_column(entries.size());
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (const MatrixEntry& e : entries) by_column[fill[e.col]++] = {e.row, e.value};
  LowerTriangle a;
  a.n = n;
  a.column_start.reserve(size_t(n) + 1);
  a.column_start.push_back(0);
  for (uint32_t j = 0; j < n; ++j) {
    auto first = by_column.begin() + start[j], last = by_column.begin() + start[j + 1];
    std::stable_sort(first, last, [](const auto& x, const auto& y) { return x.first < y.first; });
    for (auto it = first; it != last; ++it) {
      if (a.row.size() > a.column_start.back() && a.row.back() == it->first) {
        a.value.back() += it->second;
      } else {
        a.row.push_back(it->first);
        a.value.push_back(it->second);
      }
    }
    a.column_start.push_back(uint32_t(a.row.size()));
  }
  return a;
}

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
