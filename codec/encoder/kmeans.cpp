#include "codec/encoder/kmeans.h"

#include <algorithm>
#include <limits>

#include "codec/encoder/parallel_for.h"
#include "codec/encoder/splitmix64.h"

namespace ltmc {
namespace {

struct Random {
  uint64_t state;
  uint64_t next() { return splitmix64_next(state); }
  double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
};

// Eight independent partial sums, added in a fixed order: the compiler can keep them in one SIMD
// register, and the result does not depend on how it vectorises.
float distance2(const float* a, const float* b, size_t dim) {
  float lane[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  size_t i = 0;
  for (; i + 8 <= dim; i += 8)
    for (int l = 0; l < 8; ++l) {
      float d = a[i + l] - b[i + l];
      lane[l] += d * d;
    }
  float s = ((lane[0] + lane[4]) + (lane[1] + lane[5])) + ((lane[2] + lane[6]) + (lane[3] + lane[7]));
  for (; i < dim; ++i) {
    float d = a[i] - b[i];
    s += d * d;
  }
  return s;
}

}  // namespace

std::vector<float> kmeans_plus_plus_seeds(const std::vector<float>& points, size_t dim, uint32_t k, uint64_t seed) {
  const size_t n = dim ? points.size() / dim : 0;
  std::vector<float> seeds;
  if (n == 0 || k == 0) return seeds;
  Random random{seed};
  auto add_seed = [&](size_t i) { seeds.insert(seeds.end(), points.begin() + i * dim, points.begin() + (i + 1) * dim); };
  add_seed(random.next() % n);
  std::vector<double> nearest(n);
  for (size_t i = 0; i < n; ++i) nearest[i] = distance2(&points[i * dim], seeds.data(), dim);
  for (uint32_t s = 1; s < k; ++s) {
    double total = 0;
    for (double d : nearest) total += d;
    size_t chosen = s % n;  // all points coincide with a seed: any will do
    if (total > 0) {
      double target = random.uniform() * total, running = 0;
      chosen = n - 1;
      for (size_t i = 0; i < n; ++i) {
        running += nearest[i];
        if (running > target) {
          chosen = i;
          break;
        }
      }
    }
    add_seed(chosen);
    const float* latest = &seeds[s * dim];
    for (size_t i = 0; i < n; ++i) nearest[i] = std::min<double>(nearest[i], distance2(&points[i * dim], latest, dim));
  }
  return seeds;
}

KMeansResult kmeans(const std::vector<float>& points, size_t dim, uint32_t k, const std::vector<float>* warm_start,
                    int max_iterations, uint64_t seed, uint32_t threads) {
  KMeansResult result;
  const size_t n = dim ? points.size() / dim : 0;
  k = uint32_t(std::min<size_t>(k, n));
  result.k = k;
  if (k == 0) return result;
  if (warm_start && warm_start->size() == size_t(k) * dim)
    result.centroids = *warm_start;
  else
    result.centroids = kmeans_plus_plus_seeds(points, dim, k, seed);
  result.labels.assign(n, 0);
  std::vector<float> best_distance(n);
  std::vector<double> sums(size_t(k) * dim);
  std::vector<uint32_t> counts(k);
  constexpr size_t kPointsPerRun = 512;
  const size_t runs = (n + kPointsPerRun - 1) / kPointsPerRun;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    // Each point's nearest centroid, in runs of points shared out over the threads.
    std::vector<uint8_t> run_changed(runs, 0);
    parallel_for(runs, threads, [&](size_t run) {
      for (size_t i = run * kPointsPerRun, end = std::min(n, i + kPointsPerRun); i < end; ++i) {
        const float* p = &points[i * dim];
        float best = std::numeric_limits<float>::infinity();
        uint32_t label = 0;
        for (uint32_t c = 0; c < k; ++c) {
          float d = distance2(p, &result.centroids[c * dim], dim);
          if (d < best) best = d, label = c;
        }
        best_distance[i] = best;
        if (iteration == 0 || label != result.labels[i]) run_changed[run] = 1;
        result.labels[i] = label;
      }
    });
    const bool changed = std::find(run_changed.begin(), run_changed.end(), 1) != run_changed.end();
    if (!changed || iteration + 1 == max_iterations) break;  // labels always match the centroids returned
    std::fill(sums.begin(), sums.end(), 0.0);
    std::fill(counts.begin(), counts.end(), 0u);
    for (size_t i = 0; i < n; ++i) {
      uint32_t c = result.labels[i];
      ++counts[c];
      for (size_t d = 0; d < dim; ++d) sums[c * dim + d] += points[i * dim + d];
    }
    for (uint32_t c = 0; c < k; ++c) {
      float* centroid = &result.centroids[c * dim];
      if (counts[c] == 0) {
        // Re-seed at the worst-served point so that all k clusters stay in use.
        size_t worst = size_t(std::max_element(best_distance.begin(), best_distance.end()) - best_distance.begin());
        std::copy(points.begin() + worst * dim, points.begin() + (worst + 1) * dim, centroid);
        best_distance[worst] = 0;
        continue;
      }
      for (size_t d = 0; d < dim; ++d) centroid[d] = float(sums[c * dim + d] / counts[c]);
    }
  }
  return result;
}

}  // namespace ltmc
