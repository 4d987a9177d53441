#pragma once
// AᵀA for a tall A (a row per vertex or per point), its column blocks shared out over threads: the
// residual modes' EᵀE and the trajectories' covariance. The blocks are fixed, so each entry's sum
// is formed the same way for any number of threads.
#include <Eigen/Dense>
#include <cstdint>

namespace ltmc {

// Both triangles of AᵀA (the lower one computed, the upper one copied from it).
Eigen::MatrixXd gram_matrix(const Eigen::MatrixXd& a, uint32_t threads);

}  // namespace ltmc
