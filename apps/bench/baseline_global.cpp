#include "baseline_global.h"

#include <Eigen/Dense>
#include <algorithm>

#include "codec/encoder/kmeans.h"
#include "paper_rate.h"
#include "run_timer.h"

namespace ltmc::bench {

MethodResult run_global_baseline(const BenchSequence& sequence, uint32_t clusters, int kmeans_iterations) {
  const uint32_t n = sequence.vertex_count, frames = sequence.frame_count();
  MethodResult result;
  result.rate_from_accounting = true;

  Stopwatch encode_watch;
  std::vector<float> trajectories(size_t(n) * 3 * frames);
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t t = 0; t < frames; ++t)
      for (int c = 0; c < 3; ++c) trajectories[(size_t(i) * frames + t) * 3 + c] = float(sequence.frames[t][3 * i + c]);
  KMeansResult groups = kmeans(trajectories, size_t(3) * frames, clusters, nullptr, kmeans_iterations, 1);
  trajectories = {};
  const uint32_t k = groups.k;
  result.key = "global-" + std::to_string(k);
  result.label = "global affine, " + std::to_string(k) + " cl.";

  // Per cluster the pseudo-inverse of Σ h hᵀ over its key-frame points h = (x, 1): the same for
  // every frame. The pseudo-inverse gives the least-norm fit for clusters too small or too flat
  // to fix an affine map.
  const std::vector<double>& key = sequence.frames[0];
  std::vector<Eigen::Matrix4d> gram(k, Eigen::Matrix4d::Zero());
  for (uint32_t i = 0; i < n; ++i) {
    Eigen::Vector4d h(key[3 * i], key[3 * i + 1], key[3 * i + 2], 1.0);
    gram[groups.labels[i]] += h * h.transpose();
  }
  std::vector<Eigen::Matrix4d> gram_inverse(k);
  for (uint32_t c = 0; c < k; ++c) gram_inverse[c] = gram[c].completeOrthogonalDecomposition().pseudoInverse();
  double encode_seconds = encode_watch.seconds(), decode_seconds = 0;

  ErrorAccumulator errors(sequence.faces);
  std::vector<double> rebuilt(3 * size_t(n));
  std::vector<Eigen::Matrix<double, 3, 4>> cross(k), transforms(k);
  for (uint32_t t = 0; t < frames; ++t) {
    Stopwatch fit_watch;
    std::fill(cross.begin(), cross.end(), Eigen::Matrix<double, 3, 4>::Zero());
    const std::vector<double>& target = sequence.frames[t];
    for (uint32_t i = 0; i < n; ++i) {
      Eigen::Vector4d h(key[3 * i], key[3 * i + 1], key[3 * i + 2], 1.0);
      cross[groups.labels[i]] += Eigen::Vector3d(target[3 * i], target[3 * i + 1], target[3 * i + 2]) * h.transpose();
    }
    for (uint32_t c = 0; c < k; ++c) transforms[c] = cross[c] * gram_inverse[c];  // what is sent
    encode_seconds += fit_watch.seconds();
    Stopwatch rebuild_watch;
    for (uint32_t i = 0; i < n; ++i) {
      Eigen::Vector4d h(key[3 * i], key[3 * i + 1], key[3 * i + 2], 1.0);
      Eigen::Vector3d y = transforms[groups.labels[i]] * h;
      for (int a = 0; a < 3; ++a) rebuilt[3 * i + a] = y[a];
    }
    decode_seconds += rebuild_watch.seconds();
    errors.add_frame(target, rebuilt);
  }
  result.errors = errors.summary();
  const double matrix_bpvf = 12.0 * 64.0 * k / n;
  const double label_bpvf = double(fixed_label_bits(k)) / std::max<uint32_t>(1, frames);
  result.bpvf = matrix_bpvf + label_bpvf;
  result.encode_fps = frames / encode_seconds;
  result.decode_fps = frames / std::max(decode_seconds, 1e-9);
  result.figures = {
      {"clusters", k}, {"matrices_bpvf", matrix_bpvf}, {"labels_bpvf", label_bpvf}, {"encode_seconds", encode_seconds}};
  return result;
}

}  // namespace ltmc::bench
