#pragma once
// Projection of points onto their leading principal components. A face's transform trajectory over
// a GOP has 9 numbers per frame (531 for 60 frames), but neighbouring frames move alike, so a few
// dozen directions hold nearly all of its variance; k-means in that space finds the same clusters
// at a small fraction of the cost.
#include <cstddef>
#include <cstdint>
#include <functional>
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

// The same for trajectories over a GOP of `frames` frames: point u is the 9 floats that
// `transform_of(u, 0, out)` gives, then those of `transform_of(u, 1, out)`, ... (9 per frame),
// formed where they are read rather than held (the encoder forms a face's transform from the
// frames again, which the projection reads twice: 9 floats per face and frame held would be three
// times the frames themselves).
using TransformOf = std::function<void(size_t point, size_t frame, float* out)>;
std::vector<float> project_trajectories_on_principal_components(size_t frames, const TransformOf& transform_of,
                                                                size_t points, size_t components, uint32_t threads,
                                                                size_t max_sample_points = 4096);

}  // namespace ltmc
