#pragma once
// The error measures that ltmc-eval reports, and the encoder's targets steer by: KG error
// (100·‖A − Â‖/‖A − E(A)‖ over the whole sequence, E(A) each frame's centroid), the paper's Eq. 12
// per frame (RMS vertex error over the mean edge length L̄ of the original over all frames), the
// largest vertex error in L̄, and the area-weighted mean angle between face normals (a face of
// zero original area carries no weight; a decoded face that collapsed counts as 90°).
#include <cstdint>
#include <vector>

namespace ltmc {

struct ErrorSummary {
  uint32_t frames = 0;
  double kg_percent = 0;
  double eq12_mean = 0, eq12_max = 0;  // per frame, in mean edge lengths
  double max_vertex_error = 0;         // in mean edge lengths
  double mean_edge = 1;                // the unit: the original's mean edge length over all frames
  double normal_error_deg = 0;         // area-weighted mean angle between face normals
  bool finite = true;                  // false if any decoded coordinate was NaN or Inf
  std::vector<double> eq12_per_frame;
  std::vector<double> max_vertex_error_per_frame;  // in mean edge lengths
  std::vector<double> normal_error_per_frame;      // degrees
};

class ErrorAccumulator {
 public:
  // Without normals, the normal error is not measured (it reads as 0): an encoder searching for a
  // KG, vertex or size target measures many candidates, and the normals are most of the cost.
  explicit ErrorAccumulator(const std::vector<uint32_t>& faces, bool with_normals = true);
  // Both 3 values per vertex, the input's vertex order.
  void add_frame(const std::vector<double>& original, const std::vector<double>& decoded);
  // Frames measured apart (a GOP each, say) and joined in frame order: the summary is then that
  // of all frames fed to one accumulator.
  void append(const ErrorAccumulator& later);
  ErrorSummary summary() const;
  // KG's two sums so far, Σ‖A − Â‖² and Σ‖A − E(A)‖²: an encoder that knows how a change moves
  // the first can form KG without measuring again.
  double squared_error() const { return error2_; }
  double squared_spread() const { return spread2_; }

 private:
  std::vector<uint32_t> faces_;
  bool with_normals_;
  std::vector<std::pair<uint32_t, uint32_t>> edges_;
  double error2_ = 0, spread2_ = 0, edge_sum_ = 0, max_error_ = 0;
  double normal_angle_area_ = 0, normal_area_ = 0;
  uint64_t edge_count_ = 0, vertex_count_ = 0;
  bool finite_ = true;
  std::vector<double> frame_error2_, frame_max_error_, frame_normal_error_;
};

}  // namespace ltmc
