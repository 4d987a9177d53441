#include "codec/encoder/principal_components.h"

#include <Eigen/Dense>
#include <algorithm>

namespace ltmc {

std::vector<float> project_on_principal_components(const std::vector<float>& points, size_t dim, size_t components,
                                                   size_t max_sample_points) {
  const size_t n = dim ? points.size() / dim : 0;
  const size_t r = std::min(components, dim);
  if (n == 0 || r == 0) return {};
  using RowMajorF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<const RowMajorF> x(points.data(), Eigen::Index(n), Eigen::Index(dim));
  Eigen::VectorXd mean = x.cast<double>().colwise().sum().transpose() / double(n);

  const size_t stride = std::max<size_t>(1, (n + max_sample_points - 1) / std::max<size_t>(max_sample_points, 1));
  const size_t m = (n + stride - 1) / stride;
  Eigen::MatrixXd sample{Eigen::Index(m), Eigen::Index(dim)};
  for (size_t i = 0; i < m; ++i) sample.row(Eigen::Index(i)) = x.row(Eigen::Index(i * stride)).cast<double>() - mean.transpose();
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(Eigen::Index(dim), Eigen::Index(dim));
  covariance.selfadjointView<Eigen::Lower>().rankUpdate(sample.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(covariance.selfadjointView<Eigen::Lower>());
  // Eigenvalues come in increasing order: the leading directions are the last columns.
  Eigen::MatrixXf basis = eigen.eigenvectors().rightCols(Eigen::Index(r)).rowwise().reverse().cast<float>();
  Eigen::RowVectorXf mean_f = mean.transpose().cast<float>();

  std::vector<float> projected(n * r);
  Eigen::Map<RowMajorF> y(projected.data(), Eigen::Index(n), Eigen::Index(r));
  y.noalias() = (x.rowwise() - mean_f) * basis;
  return projected;
}

}  // namespace ltmc
