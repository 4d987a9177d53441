#include "codec/kmeans.h"

#include <algorithm>
#include <limits>

namespace ltmc {
namespace {

// splitmix64: tiny, and its output is the same on every platform (std:: distributions are not).
struct Random {
  uint64_t state;
  uint64_t next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
};

double distance2(const Point9& a, const Point9& b) {
  double s = 0;
  for (int i = 0; i < 9; ++i) {
    double d = a[i] - b[i];
    s += d * d;
  }
  return s;
}

}  // namespace

std::vector<Point9> kmeans_plus_plus_seeds(const std::vector<Point9>& points, uint32_t k, uint64_t seed) {
  std::vector<Point9> seeds;
  if (points.empty() || k == 0) return seeds;
  Random random{seed};
  seeds.push_back(points[random.next() % points.size()]);
  std::vector<double> nearest(points.size());
  for (size_t i = 0; i < points.size(); ++i) nearest[i] = distance2(points[i], seeds[0]);
  while (seeds.size() < k) {
    double total = 0;
    for (double d : nearest) total += d;
    size_t chosen = 0;
    if (total > 0) {
      double target = random.uniform() * total;
      double running = 0;
      chosen = points.size() - 1;
      for (size_t i = 0; i < points.size(); ++i) {
        running += nearest[i];
        if (running > target) {
          chosen = i;
          break;
        }
      }
    } else {
      chosen = seeds.size() % points.size();  // all points coincide with a seed
    }
    seeds.push_back(points[chosen]);
    for (size_t i = 0; i < points.size(); ++i) nearest[i] = std::min(nearest[i], distance2(points[i], seeds.back()));
  }
  return seeds;
}

KMeansResult kmeans(const std::vector<Point9>& points, uint32_t k, const std::vector<Point9>* warm_start,
                    int max_iterations, uint64_t seed) {
  KMeansResult result;
  k = uint32_t(std::min<size_t>(k, points.size()));
  if (k == 0) return result;
  if (warm_start && warm_start->size() == k)
    result.centroids = *warm_start;
  else
    result.centroids = kmeans_plus_plus_seeds(points, k, seed);
  result.labels.assign(points.size(), 0);
  std::vector<double> best_distance(points.size());
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    bool changed = false;
    for (size_t i = 0; i < points.size(); ++i) {
      double best = std::numeric_limits<double>::infinity();
      uint32_t label = 0;
      for (uint32_t c = 0; c < k; ++c) {
        double d = distance2(points[i], result.centroids[c]);
        if (d < best) best = d, label = c;
      }
      best_distance[i] = best;
      if (iteration == 0 || label != result.labels[i]) changed = true;
      result.labels[i] = label;
    }
    if (!changed) break;
    std::vector<Point9> sums(k, Point9{});
    std::vector<uint32_t> counts(k, 0);
    for (size_t i = 0; i < points.size(); ++i) {
      uint32_t c = result.labels[i];
      ++counts[c];
      for (int d = 0; d < 9; ++d) sums[c][d] += points[i][d];
    }
    for (uint32_t c = 0; c < k; ++c) {
      if (counts[c] == 0) {
        // Re-seed at the worst-served point so that all k clusters stay in use.
        size_t worst = size_t(std::max_element(best_distance.begin(), best_distance.end()) - best_distance.begin());
        result.centroids[c] = points[worst];
        best_distance[worst] = 0;
        continue;
      }
      for (int d = 0; d < 9; ++d) result.centroids[c][d] = sums[c][d] / counts[c];
    }
  }
  return result;
}

}  // namespace ltmc
