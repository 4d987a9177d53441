#include "codec/encoder/principal_components.h"

#include <Eigen/Dense>
#include <algorithm>
#include <functional>

#include "codec/encoder/gram_matrix.h"
#include "codec/encoder/parallel_for.h"
#include "codec/encoder/splitmix64.h"

namespace ltmc {
namespace {

using RowMajorF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Up to this dimension the covariance's eigenvectors are all computed (a trajectory of 56
// frames); above it, the full decomposition's O(dim³) with a large constant was most of a long
// GOP's coding (crane's 175 frames: 1566 dimensions, 35 % of a default encode) and runs on one
// thread, so the leading ones alone are found by subspace iteration, which is matrix products.
constexpr size_t kMostFullyDecomposed = 512;
// Subspace iteration: components + kExtraDirections directions (at least), kIterations products
// with the covariance. Each iteration shrinks what lies outside the leading `components`
// directions by λ(p+1)/λ(r); trajectories' spectra fall fast, and k-means needs only the
// subspace (distances within it do not depend on its basis), not the eigenvectors themselves.
constexpr size_t kExtraDirections = 32;
constexpr int kIterations = 10;
// The blocks that the products with the covariance are shared out in: fixed, so that the sums in each entry are the
// same for any number of threads.
constexpr Eigen::Index kBlock = 64;

// c · q, in row blocks of c.
Eigen::MatrixXd times(const Eigen::MatrixXd& c, const Eigen::MatrixXd& q, uint32_t threads) {
  Eigen::MatrixXd z(c.rows(), q.cols());
  const size_t blocks = size_t((c.rows() + kBlock - 1) / kBlock);
  parallel_for(blocks, threads, [&](size_t b) {
    const Eigen::Index first = Eigen::Index(b) * kBlock, height = std::min(kBlock, c.rows() - first);
    z.middleRows(first, height).noalias() = c.middleRows(first, height) * q;
  });
  return z;
}

Eigen::MatrixXd orthonormal_columns(const Eigen::MatrixXd& z) {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(z);
  return qr.householderQ() * Eigen::MatrixXd::Identity(z.rows(), z.cols());
}

// The leading r eigenvectors of the symmetric c (over kMostFullyDecomposed dimensions), strongest
// first, a column each: by subspace iteration with Rayleigh–Ritz (see above), or all of them
// computed where the iteration's directions would span the whole space anyway.
Eigen::MatrixXd leading_eigenvectors(const Eigen::MatrixXd& c, Eigen::Index r, uint32_t threads) {
  const Eigen::Index dim = c.rows();
  const Eigen::Index p = std::min<Eigen::Index>(dim, r + std::max<Eigen::Index>(r, kExtraDirections));
  if (p >= dim) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(c);
    return eigen.eigenvectors().rightCols(r).rowwise().reverse();
  }
  uint64_t state = 0x50434131u;  // "PCA1": fixed, so that the start is the same every time
  Eigen::MatrixXd q(dim, p);
  for (Eigen::Index j = 0; j < p; ++j)
    for (Eigen::Index i = 0; i < dim; ++i) q(i, j) = double(splitmix64_next(state) >> 11) * 0x1p-52 - 1.0;
  for (int iteration = 0; iteration < kIterations; ++iteration) q = orthonormal_columns(times(c, q, threads));
  const Eigen::MatrixXd cq = times(c, q, threads);
  const Eigen::MatrixXd projected = q.transpose() * cq;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(projected);  // ascending
  return q * eigen.eigenvectors().rightCols(r).rowwise().reverse();
}

using RowSegments = std::function<void(size_t row, size_t first, size_t count, float* out)>;

// The projection for rows that `segment_of(row, first, count, out)` gives, `count` floats of a
// row from column `first` at a time: a GOP's trajectories are formed from its frames where they
// are read, in place of a copy of them (9 per face and frame).
std::vector<float> project_rows(size_t n, size_t dim, size_t components, size_t max_sample_points, uint32_t threads,
                                const RowSegments& segment_of) {
  const size_t r = std::min(components, dim);
  if (n == 0 || r == 0) return {};
  // The mean in column blocks, each column summed point after point whatever the threads.
  Eigen::VectorXd mean(Eigen::Index(dim), 1);
  constexpr Eigen::Index kMeanColumns = 64;
  parallel_for((dim + kMeanColumns - 1) / kMeanColumns, threads, [&](size_t b) {
    const Eigen::Index first = Eigen::Index(b) * kMeanColumns;
    const Eigen::Index width = std::min<Eigen::Index>(kMeanColumns, Eigen::Index(dim) - first);
    Eigen::VectorXf segment(width);
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(width);
    for (size_t i = 0; i < n; ++i) {
      segment_of(i, size_t(first), size_t(width), segment.data());
      sum += segment.cast<double>();
    }
    mean.segment(first, width) = sum / double(n);
  });

  const size_t stride = std::max<size_t>(1, (n + max_sample_points - 1) / std::max<size_t>(max_sample_points, 1));
  const size_t m = (n + stride - 1) / stride;
  Eigen::MatrixXd sample{Eigen::Index(m), Eigen::Index(dim)};
  parallel_for(m, threads, [&](size_t i) {
    Eigen::RowVectorXf row{Eigen::Index(dim)};
    segment_of(i * stride, 0, dim, row.data());
    sample.row(Eigen::Index(i)) = row.cast<double>() - mean.transpose();
  });
  Eigen::MatrixXf basis;
  if (dim <= kMostFullyDecomposed) {
    Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(Eigen::Index(dim), Eigen::Index(dim));
    covariance.selfadjointView<Eigen::Lower>().rankUpdate(sample.transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(covariance.selfadjointView<Eigen::Lower>());
    // Eigenvalues come in increasing order: the leading directions are the last columns.
    basis = eigen.eigenvectors().rightCols(Eigen::Index(r)).rowwise().reverse().cast<float>();
  } else {
    basis = leading_eigenvectors(gram_matrix(sample, threads), Eigen::Index(r), threads).cast<float>();
  }
  Eigen::RowVectorXf mean_f = mean.transpose().cast<float>();

  // Projected in runs of points, each with the same products whatever the threads.
  std::vector<float> projected(n * r);
  Eigen::Map<RowMajorF> y(projected.data(), Eigen::Index(n), Eigen::Index(r));
  constexpr size_t kPointsPerRun = 1024;
  parallel_for((n + kPointsPerRun - 1) / kPointsPerRun, threads, [&](size_t run) {
    const size_t first = run * kPointsPerRun, count = std::min(kPointsPerRun, n - first);
    RowMajorF x{Eigen::Index(count), Eigen::Index(dim)};
    for (size_t i = 0; i < count; ++i) segment_of(first + i, 0, dim, x.row(Eigen::Index(i)).data());
    y.middleRows(Eigen::Index(first), Eigen::Index(count)).noalias() = (x.rowwise() - mean_f) * basis;
  });
  return projected;
}

}  // namespace

std::vector<float> project_on_principal_components(const std::vector<float>& points, size_t dim, size_t components,
                                                   size_t max_sample_points, uint32_t threads) {
  const size_t n = dim ? points.size() / dim : 0;
  return project_rows(n, dim, components, max_sample_points, threads,
                      [&](size_t row, size_t first, size_t count, float* out) {
                        std::copy_n(&points[row * dim + first], count, out);
                      });
}

std::vector<float> project_trajectories_on_principal_components(size_t frames, const TransformOf& transform_of,
                                                                size_t points, size_t components, uint32_t threads,
                                                                size_t max_sample_points) {
  const size_t dim = 9 * frames;
  return project_rows(points, dim, components, max_sample_points, threads,
                      [&](size_t row, size_t first, size_t count, float* out) {
                        // Column 9m + i of row u is transform_of(u, m)[i].
                        float transform[9];
                        for (size_t c = first, end = first + count; c < end;) {
                          const size_t m = c / 9, i = c % 9, take = std::min<size_t>(9 - i, end - c);
                          if (i == 0 && take == 9) {
                            transform_of(row, m, out);
                          } else {
                            transform_of(row, m, transform);
                            std::copy_n(transform + i, take, out);
                          }
                          out += take;
                          c += take;
                        }
                      });
}

}  // namespace ltmc
