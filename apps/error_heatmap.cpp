#include "error_heatmap.h"

#include <algorithm>
#include <cmath>

#include "app_common.h"
#include "mesh_file.h"

namespace ltmc::app {

void heat_colour(double t, uint8_t rgb[3]) {
  static const double stops[5][3] = {{40, 60, 200}, {0, 190, 220}, {40, 200, 60}, {240, 220, 0}, {220, 20, 20}};
  t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) * 4 : 4;
  const int i = std::min(int(t), 3);
  const double f = t - i;
  for (int k = 0; k < 3; ++k) rgb[k] = uint8_t(std::lround(stops[i][k] + f * (stops[i + 1][k] - stops[i][k])));
}

void ErrorHeatmap::offer(uint32_t frame, const std::vector<double>& original, const std::vector<double>& decoded) {
  double error2 = 0;
  for (size_t i = 0; i < original.size(); ++i) error2 += (original[i] - decoded[i]) * (original[i] - decoded[i]);
  if (std::isnan(error2)) error2 = HUGE_VAL;  // a broken frame is the one to look at
  const bool take = wanted_ >= 0 ? int64_t(frame) == wanted_ : error2 > frame_error2_;
  if (!take) return;
  frame_ = frame;
  frame_error2_ = error2;
  original_ = original;
  decoded_ = decoded;
}

double ErrorHeatmap::write_ply(const std::string& path, const std::vector<uint32_t>& faces, double mean_edge) const {
  const size_t n = decoded_.size() / 3;
  std::vector<double> error(n);
  double largest = 0;
  for (size_t i = 0; i < n; ++i) {
    double e2 = 0;
    for (int k = 0; k < 3; ++k)
      e2 += (original_[3 * i + k] - decoded_[3 * i + k]) * (original_[3 * i + k] - decoded_[3 * i + k]);
    error[i] = std::sqrt(e2) / mean_edge;
    if (std::isfinite(error[i])) largest = std::max(largest, error[i]);
  }
  std::vector<uint8_t> rgb(3 * n);
  for (size_t i = 0; i < n; ++i) heat_colour(largest > 0 ? error[i] / largest : 0, &rgb[3 * i]);
  // A decoded frame that is not finite cannot be written as a mesh; show it on the original.
  std::vector<float> xyz(decoded_.size());
  bool finite = std::all_of(decoded_.begin(), decoded_.end(), [](double v) { return std::isfinite(v); });
  for (size_t i = 0; i < xyz.size(); ++i) xyz[i] = float(finite ? decoded_[i] : original_[i]);
  PendingOutput pending(path);
  meshio::write_ply(pending.temporary_path(), xyz.data(), n, faces, rgb.data());
  pending.commit(true);
  return largest;
}

}  // namespace ltmc::app
