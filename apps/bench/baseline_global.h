#pragma once
// Reference [12] of the paper (Boulfani-Cuisinaud and Antonini): vertices clustered by their
// trajectories, one homogeneous (affine 3×4) transform per cluster and frame, applied to the key
// frame in global coordinates.
#include "bench_types.h"

namespace ltmc::bench {

// The key frame is the sequence's first frame, as given (uncoded). Clusters: k-means (seeded
// k-means++, fixed seed) of each vertex's positions over all frames. Each frame's matrices are
// the least-squares fits over their clusters. The rate is the paper's accounting: 12 doubles per
// cluster per frame, plus one fixed-length label per vertex once for the sequence; the key frame
// is not counted.
MethodResult run_global_baseline(const BenchSequence& sequence, uint32_t clusters, int kmeans_iterations);

}  // namespace ltmc::bench
