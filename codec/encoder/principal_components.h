#pragma once
// Projection of points onto their leading principal components. A face's transform trajectory over
// a GOP has 9 numbers per frame (531 for 60 frames), but neighbouring frames move alike, so a few
// dozen directions hold nearly all of its variance; k-means in that space finds the same clusters
// at a small fraction of the cost.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ltmc {

// Rows of `dim` floats in, rows of min(components, dim) floats out: each point minus the mean,
// times the covariance's leading eigenvectors. The covariance is estimated from at most
// `max_sample_points` points taken at an even stride. Up to 512 dimensions all its eigenvectors
// are computed; above, its leading `components` directions are found by subspace iteration (any
// basis of them keeps the distances within them). Deterministic: the products are shared out
// over up to `threads` threads in fixed blocks, so the result does not depend on the threads.
std::vector<float> project_on_principal_components(const std::vector<float>& points, size_t dim, size_t components,
                                                   size_t max_sample_points = 4096, uint32_t threads = 1);

// The same for trajectories over a GOP: point u is transforms[0][9u .. 9u+8], transforms[1][9u ..],
// ... (9 per frame), read in place rather than copied into rows first.
std::vector<float> project_trajectories_on_principal_components(const std::vector<std::vector<float>>& transforms,
                                                                 size_t points, size_t components, uint32_t threads,
                                                                 size_t max_sample_points = 4096);

}  // namespace ltmc
