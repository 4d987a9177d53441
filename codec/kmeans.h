#pragma once
// k-means on the faces' transforms (9 numbers each), seeded by k-means++ with a fixed seed or
// warm-started from the previous frame's centroids. Deterministic: the random numbers come from
// our own generator, and ties always go to the lowest index.
#include <array>
#include <cstdint>
#include <vector>

namespace ltmc {

using Point9 = std::array<double, 9>;

struct KMeansResult {
  std::vector<uint32_t> labels;     // per point
  std::vector<Point9> centroids;    // k of them
};

// k is capped at the number of points. With warm_start (k centroids) no seeding is done; clusters
// that end up empty are re-seeded at the point farthest from its centroid.
KMeansResult kmeans(const std::vector<Point9>& points, uint32_t k, const std::vector<Point9>* warm_start,
                    int max_iterations, uint64_t seed);

// k-means++ seeding alone (exposed for tests).
std::vector<Point9> kmeans_plus_plus_seeds(const std::vector<Point9>& points, uint32_t k, uint64_t seed);

}  // namespace ltmc
