#include "codec/encoder/cluster_matrices.h"

#include <cmath>

#include "codec/common/local_frame.h"

namespace ltmc {

std::vector<Eigen::Matrix3d> fit_cluster_matrices(uint32_t clusters, const std::vector<uint32_t>& labels,
                                                  const std::vector<uint32_t>& used_faces,
                                                  const std::vector<uint32_t>& faces,
                                                  const std::vector<Eigen::Matrix3d>& key_frames,
                                                  const std::vector<double>& target) {
  // The normal equations M · Σ V·Vᵀ = Σ W·Vᵀ, summed per cluster.
  std::vector<Eigen::Matrix3d> cross(clusters, Eigen::Matrix3d::Zero()), gram(clusters, Eigen::Matrix3d::Zero());
  for (size_t u = 0; u < used_faces.size(); ++u) {
    const uint32_t c = labels[u];
    const uint32_t* f = &faces[3 * size_t(used_faces[u])];
    const Eigen::Matrix3d& v = key_frames[used_faces[u]];
    cross[c] += local_frame(&target[3 * f[0]], &target[3 * f[1]], &target[3 * f[2]]) * v.transpose();
    gram[c] += v * v.transpose();
  }
  std::vector<Eigen::Matrix3d> matrices(clusters, Eigen::Matrix3d::Identity());
  for (uint32_t c = 0; c < clusters; ++c) {
    Eigen::FullPivLU<Eigen::Matrix3d> lu(gram[c]);
    if (lu.isInvertible()) matrices[c] = cross[c] * lu.inverse();
  }
  return matrices;
}

bool ClusterMatrixCoder::code(const std::vector<Eigen::Matrix3d>& matrices, std::vector<int32_t>& residuals,
                              std::vector<Eigen::Matrix3d>* decoded, std::string& error) {
  const uint32_t k = uint32_t(matrices.size());
  if (track_.previous.size() != size_t(k) * 9) track_.start(quantised_identity(k, step_log2_));
  std::vector<int64_t> quantised(size_t(k) * 9);
  for (uint32_t c = 0; c < k; ++c)
    for (int i = 0; i < 9; ++i) {
      const double scaled = std::ldexp(matrices[c](i / 3, i % 3), step_log2_);
      if (!std::isfinite(scaled) || !quantised_in_range(scaled) || std::fabs(scaled) > 1e9)
        return error = "a cluster matrix is out of range", false;
      // The residual against the prediction, rounded towards zero by the dead zone: a value within
      // (0.5 + dead zone) steps of the prediction is sent as "as predicted", the commonest and
      // cheapest symbol, and no coded value is off by more than that. The prediction runs on the
      // coded values, so the error does not build up.
      const int64_t predicted = track_.predict(9 * c + i);
      const double offset = scaled - double(predicted);
      const double magnitude = std::floor(std::fabs(offset) + 0.5 - dead_zone_);
      const int64_t residual = magnitude > 0 ? int64_t(std::copysign(magnitude, offset)) : 0;
      if (residual < INT32_MIN || residual > INT32_MAX)
        return error = "a cluster matrix changed too fast to code", false;
      quantised[9 * c + i] = predicted + residual;
      residuals.push_back(int32_t(residual));
    }
  if (decoded) {
    decoded->clear();
    for (uint32_t c = 0; c < k; ++c) decoded->push_back(dequantise_matrix(&quantised[9 * c], step_log2_));
  }
  track_.push(std::move(quantised));
  return true;
}

}  // namespace ltmc
