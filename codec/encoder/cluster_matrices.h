#pragma once
// An intermediate frame's cluster matrices: one 3×3 matrix per cluster, fitted to its faces (the
// paper's Eq. 10), then coded on the matrix step against the GOP's previous frames (spec §3.4).
#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "codec/common/frame_prediction.h"

namespace ltmc {

// For each cluster c of `clusters`, the matrix M minimising Σ ‖M·V_u − W_u‖² over its faces u,
// where V_u is face u's local frame in the key frame (`key_frames`, per face) and W_u its local
// frame in `target` (3 per vertex). used_faces[u] is the face whose label is labels[u]. A cluster
// whose Gram matrix Σ V_u·V_uᵀ is singular (no faces, or none spanning space) gets the identity.
std::vector<Eigen::Matrix3d> fit_cluster_matrices(uint32_t clusters, const std::vector<uint32_t>& labels,
                                                  const std::vector<uint32_t>& used_faces,
                                                  const std::vector<uint32_t>& faces,
                                                  const std::vector<Eigen::Matrix3d>& key_frames,
                                                  const std::vector<double>& target);

// A GOP's cluster matrices, frame after frame: each entry quantised to 2^-step_log2 and sent as
// its residual against the constant-velocity prediction from the two frames before (the identity
// at the GOP's start and whenever the cluster count changes).
class ClusterMatrixCoder {
 public:
  // Residuals within 0.5 + dead_zone steps of the prediction are sent as zero.
  ClusterMatrixCoder(int step_log2, double dead_zone) : step_log2_(step_log2), dead_zone_(dead_zone) {}

  // Appends 9 residuals per matrix, row by row, to `residuals`; fills `decoded`, if given, with
  // the matrices the decoder will form. False with `error` if a value cannot be coded.
  bool code(const std::vector<Eigen::Matrix3d>& matrices, std::vector<int32_t>& residuals,
            std::vector<Eigen::Matrix3d>* decoded, std::string& error);

 private:
  int step_log2_;
  double dead_zone_;
  ConstantVelocityTrack track_;
};

}  // namespace ltmc
