#pragma once
// k-means on the faces' transforms, seeded by k-means++ with a fixed seed or warm-started from
// given centroids. Points are rows of `dim` floats: 9 for one frame's transform, 9 per frame for
// a face's trajectory over a GOP. Deterministic: the random numbers come from our own generator,
// and ties always go to the lowest index.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ltmc {

struct KMeansResult {
  std::vector<uint32_t> labels;  // per point
  std::vector<float> centroids;  // k rows of dim
  uint32_t k = 0;
};

// k is capped at the number of points. With warm_start (k rows) no seeding is done. A cluster that
// ends up empty is re-seeded at the point farthest from its centroid. Each iteration's assignment
// of points to centroids runs on up to `threads` threads; the result does not depend on them.
KMeansResult kmeans(const std::vector<float>& points, size_t dim, uint32_t k, const std::vector<float>* warm_start,
                    int max_iterations, uint64_t seed, uint32_t threads = 1);

// k-means++ seeding alone (exposed for tests): k rows of dim.
std::vector<float> kmeans_plus_plus_seeds(const std::vector<float>& points, size_t dim, uint32_t k, uint64_t seed);

}  // namespace ltmc
