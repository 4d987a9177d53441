#pragma once
// Integer prediction shared by encoder and decoder, so both sides form exactly the same values:
// cluster matrices against the previous frame's (identity at a GOP's start), anchors by constant
// velocity from the two previous frames.
#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <vector>

namespace ltmc {

// Every quantised value (matrix entry, anchor coordinate) stays within ±2^40, so that predictions
// and residuals can never overflow 64 bits, whatever the bytes say (spec §3.4).
constexpr int64_t kMaxQuantised = int64_t(1) << 40;

inline bool quantised_in_range(double scaled) { return std::fabs(scaled) <= double(kMaxQuantised); }

inline std::vector<int64_t> quantised_identity(uint32_t clusters, int step_log2) {
  std::vector<int64_t> q(size_t(clusters) * 9, 0);
  for (uint32_t k = 0; k < clusters; ++k) q[9 * k] = q[9 * k + 4] = q[9 * k + 8] = int64_t(1) << step_log2;
  return q;
}

inline Eigen::Matrix3d dequantise_matrix(const int64_t* q, int step_log2) {
  Eigen::Matrix3d m;
  double step = std::ldexp(1.0, -step_log2);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = double(q[3 * r + c]) * step;
  return m;
}

// Anchor positions on the anchor step, x y z per anchor: round(position / step) in binary64,
// halves away from zero (spec §3.4). False if one leaves ±kMaxQuantised.
inline bool quantise_anchor_positions(const std::vector<double>& positions, const std::vector<uint32_t>& anchors,
                                      double step, std::vector<int64_t>& q) {
  q.clear();
  q.reserve(anchors.size() * 3);
  for (uint32_t a : anchors)
    for (int k = 0; k < 3; ++k) {
      const double scaled = positions[3 * size_t(a) + k] / step;
      if (!quantised_in_range(scaled)) return false;
      q.push_back(std::llround(scaled));
    }
  return true;
}

// The two previous frames' quantised values (anchor coordinates, matrix entries), predicting the
// next by constant velocity. At a GOP's start both are the key frame's values.
struct ConstantVelocityTrack {
  std::vector<int64_t> previous, before_previous;
  void start(std::vector<int64_t> key) {
    previous = key;
    before_previous = std::move(key);
  }
  int64_t predict(size_t i) const { return 2 * previous[i] - before_previous[i]; }
  // The decoder's step: prediction plus residual, false if it leaves ±kMaxQuantised.
  bool reconstruct(size_t i, int64_t residual, int64_t& value) const {
    value = predict(i) + residual;
    return value >= -kMaxQuantised && value <= kMaxQuantised;
  }
  void push(std::vector<int64_t> current) {
    before_previous = std::move(previous);
    previous = std::move(current);
  }
};

}  // namespace ltmc
