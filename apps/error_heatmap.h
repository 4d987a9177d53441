#pragma once
// ltmc-eval --heatmap: one decoded frame as a PLY whose vertex colours show each vertex's error,
// for a look in MeshLab or Blender at where the codec loses detail.
#include <cstdint>
#include <string>
#include <vector>

namespace ltmc::app {

// Blue (0) through cyan, green and yellow to red (1); `t` is clamped to 0..1.
void heat_colour(double t, uint8_t rgb[3]);

// Keeps the one frame to show while ltmc-eval streams through the sequence: a chosen frame, or
// (frame < 0) the one with the largest Eq. 12 error, i.e. the largest sum of squared vertex errors.
class ErrorHeatmap {
 public:
  explicit ErrorHeatmap(int64_t frame = -1) : wanted_(frame) {}
  // Called for every frame in order, with 3 values per vertex for the original and decoded frame.
  void offer(uint32_t frame, const std::vector<double>& original, const std::vector<double>& decoded);
  bool has_frame() const { return frame_ >= 0; }
  int64_t frame() const { return frame_; }
  // Writes the decoded frame with vertex colours for |decoded − original| / mean_edge, red at the
  // frame's largest vertex error; returns that error in mean edges. Atomic; throws std::runtime_error.
  double write_ply(const std::string& path, const std::vector<uint32_t>& faces, double mean_edge) const;

 private:
  int64_t wanted_;
  int64_t frame_ = -1;
  double frame_error2_ = -1;
  std::vector<double> original_, decoded_;
};

}  // namespace ltmc::app
