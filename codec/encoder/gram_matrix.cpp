#include "codec/encoder/gram_matrix.h"

#include <algorithm>

#include "codec/encoder/parallel_for.h"

namespace ltmc {

Eigen::MatrixXd gram_matrix(const Eigen::MatrixXd& a, uint32_t threads) {
  constexpr Eigen::Index kBlock = 64;
  const Eigen::Index columns = a.cols();
  Eigen::MatrixXd gram(columns, columns);
  const size_t blocks = size_t((columns + kBlock - 1) / kBlock);
  parallel_for(blocks, threads, [&](size_t b) {
    const Eigen::Index first = Eigen::Index(b) * kBlock, width = std::min(kBlock, columns - first);
    gram.block(first, first, columns - first, width).noalias() =
        a.rightCols(columns - first).transpose() * a.middleCols(first, width);
  });
  gram.triangularView<Eigen::StrictlyUpper>() = gram.transpose();
  return gram;
}

}  // namespace ltmc
