#include "codec/common/residual_modes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "codec/common/avx2_clones.h"
#include "codec/common/frame_prediction.h"

namespace ltmc {

namespace {

// One mode's quantised coefficients, vertex by vertex, from its residuals (vertex_count of them):
// a coefficient's prediction reads only its own mode's, so one mode needs no other.
bool reconstruct_one_mode(const int32_t* residuals, const LowerNeighbours& neighbours, std::vector<int64_t>& q) {
  const uint32_t vertex_count = uint32_t(neighbours.start.size() - 1);
  q.assign(vertex_count, 0);
  for (uint32_t v = 0; v < vertex_count; ++v) {
    const int64_t value = predicted_coefficient(q, 1, neighbours, v, 0) + residuals[v];
    if (value < -kMaxQuantised || value > kMaxQuantised) return false;
    q[v] = value;
  }
  return true;
}

}  // namespace

bool reconstruct_coefficients(const std::vector<int32_t>& residuals, uint32_t modes, const CoefficientOrder& order,
                              std::vector<int64_t>& q) {
  const uint32_t vertex_count = order.vertex_count();
  q.assign(residuals.size(), 0);
  std::vector<int64_t> one;
  for (uint32_t i = 0; i < modes; ++i) {
    if (!reconstruct_one_mode(&residuals[size_t(i) * vertex_count], order.earlier, one)) return false;
    for (uint32_t k = 0; k < vertex_count; ++k) q[size_t(order.vertex(k)) * modes + i] = one[k];
  }
  return true;
}

bool coefficient_residuals(const std::vector<int64_t>& q, uint32_t modes, const CoefficientOrder& order,
                           std::vector<int32_t>& residuals) {
  const uint32_t vertex_count = order.vertex_count();
  // The coefficients by position, as the decoder forms them, so that a prediction reads positions.
  std::vector<int64_t> by_position(q.size());
  for (uint32_t k = 0; k < vertex_count; ++k)
    for (uint32_t i = 0; i < modes; ++i)
      by_position[size_t(k) * modes + i] = q[size_t(order.vertex(k)) * modes + i];
  residuals.resize(q.size());
  for (uint32_t i = 0; i < modes; ++i)
    for (uint32_t k = 0; k < vertex_count; ++k) {
      const int64_t r = by_position[size_t(k) * modes + i] - predicted_coefficient(by_position, modes, order.earlier, k, i);
      if (r < INT32_MIN || r > INT32_MAX) return false;
      residuals[size_t(i) * vertex_count + k] = int32_t(r);
    }
  return true;
}

bool reconstruct_mode_values(const std::vector<int32_t>& residuals, uint32_t modes, bool by_mode,
                             std::vector<int64_t>& values) {
  const size_t per_frame = size_t(modes) * 3;
  values.resize(residuals.size());
  if (by_mode) {
    const size_t frames = per_frame ? residuals.size() / per_frame : 0;
    for (size_t i = 0; i < per_frame; ++i) {  // a mode's x, y or z through the frames
      int64_t previous = 0;
      for (size_t frame = 0; frame < frames; ++frame) {
        const int64_t value = previous + residuals[i * frames + frame];  // |residual| < 2^31: no overflow
        if (value < -kMaxQuantised || value > kMaxQuantised) return false;
        values[frame * per_frame + i] = previous = value;
      }
    }
    return true;
  }
  ConstantVelocityTrack track;
  track.start(std::vector<int64_t>(per_frame, 0));
  for (size_t frame = 0; frame * per_frame < residuals.size(); ++frame) {
    std::vector<int64_t> current(per_frame);
    for (size_t i = 0; i < per_frame; ++i)
      if (!track.reconstruct(i, residuals[frame * per_frame + i], current[i])) return false;
    std::copy(current.begin(), current.end(), values.begin() + frame * per_frame);
    track.push(std::move(current));
  }
  return true;
}

bool mode_value_residuals(const std::vector<int64_t>& values, uint32_t modes, bool by_mode,
                          std::vector<int32_t>& residuals) {
  const size_t per_frame = size_t(modes) * 3;
  residuals.resize(values.size());
  if (by_mode) {
    const size_t frames = per_frame ? values.size() / per_frame : 0;
    for (size_t i = 0; i < per_frame; ++i) {
      int64_t previous = 0;
      for (size_t frame = 0; frame < frames; ++frame) {
        const int64_t r = values[frame * per_frame + i] - previous;
        if (r < INT32_MIN || r > INT32_MAX) return false;
        residuals[i * frames + frame] = int32_t(r);
        previous = values[frame * per_frame + i];
      }
    }
    return true;
  }
  ConstantVelocityTrack track;
  track.start(std::vector<int64_t>(per_frame, 0));
  for (size_t frame = 0; frame * per_frame < values.size(); ++frame) {
    for (size_t i = 0; i < per_frame; ++i) {
      const int64_t r = values[frame * per_frame + i] - track.predict(i);
      if (r < INT32_MIN || r > INT32_MAX) return false;
      residuals[frame * per_frame + i] = int32_t(r);
    }
    track.push(std::vector<int64_t>(values.begin() + frame * per_frame, values.begin() + (frame + 1) * per_frame));
  }
  return true;
}

namespace {

// One mode's pass: d += c · b over the vertices, for x, y and z.
template <typename T>
inline void mode_pass(const T* c, size_t n, double bx, double by, double bz, double* dx, double* dy, double* dz) {
  for (size_t v = 0; v < n; ++v) {
    const double coefficient = double(c[v]);
    dx[v] += coefficient * bx;
    dy[v] += coefficient * by;
    dz[v] += coefficient * bz;
  }
}

// The pass is most of the decoder's time on a GOP with modes, so it is also built for AVX2 (four
// lanes instead of SSE2's two; avx2_clones.h).
LTMC_AVX2_CLONES void mode_pass_of(const int16_t* c, size_t n, double bx, double by, double bz, double* dx,
                                        double* dy, double* dz) {
  mode_pass(c, n, bx, by, bz, dx, dy, dz);
}
LTMC_AVX2_CLONES void mode_pass_of(const int32_t* c, size_t n, double bx, double by, double bz, double* dx,
                                        double* dy, double* dz) {
  mode_pass(c, n, bx, by, bz, dx, dy, dz);
}
LTMC_AVX2_CLONES void mode_pass_of(const double* c, size_t n, double bx, double by, double bz, double* dx,
                                        double* dy, double* dz) {
  mode_pass(c, n, bx, by, bz, dx, dy, dz);
}

}  // namespace

ModeCoefficients::Column ModeCoefficients::column_of(const std::vector<int64_t>& mode) {
  int64_t largest = 0;
  for (int64_t q : mode) largest = std::max(largest, q < 0 ? -q : q);
  Column column;
  if (largest <= INT16_MAX) {
    column.narrow.assign(mode.begin(), mode.end());
  } else if (largest <= INT32_MAX) {
    column.medium.assign(mode.begin(), mode.end());
  } else {
    column.wide.assign(mode.begin(), mode.end());  // a double holds ±2^40 exactly
  }
  return column;
}

void ModeCoefficients::assign(const std::vector<int64_t>& vertex_major, uint32_t modes) {
  columns_.clear();
  const size_t vertex_count = modes ? vertex_major.size() / modes : 0;
  std::vector<int64_t> one(vertex_count);
  for (uint32_t i = 0; i < modes; ++i) {
    for (size_t v = 0; v < vertex_count; ++v) one[v] = vertex_major[v * modes + i];
    columns_.push_back(column_of(one));
  }
}

bool ModeCoefficients::reconstruct(const std::vector<int32_t>& residuals, uint32_t modes,
                                   const CoefficientOrder& order) {
  // Mode by mode: one mode's 64-bit coefficients at a time, then stored in their narrowest type.
  const size_t vertex_count = order.vertex_count();
  columns_.clear();
  columns_.reserve(modes);
  std::vector<int64_t> one, by_vertex(order.vertex_at.empty() ? 0 : vertex_count);
  for (uint32_t i = 0; i < modes; ++i) {
    if (!reconstruct_one_mode(&residuals[i * vertex_count], order.earlier, one)) {
      columns_.clear();
      return false;
    }
    if (order.vertex_at.empty()) {
      columns_.push_back(column_of(one));
    } else {
      for (size_t k = 0; k < vertex_count; ++k) by_vertex[order.vertex_at[k]] = one[k];
      columns_.push_back(column_of(by_vertex));
    }
  }
  return true;
}

void ModeCoefficients::add_to(const double* values, std::vector<double>& positions,
                              std::vector<double>& scratch) const {
  const size_t n = positions.size() / 3;
  // Three sums per vertex, built mode after mode: each pass is a plain multiply-add over the
  // vertices, which the compiler vectorises, and every vertex still sums its modes in order.
  scratch.assign(3 * n, 0.0);
  double* dx = scratch.data();
  double* dy = dx + n;
  double* dz = dy + n;
  for (size_t i = 0; i < columns_.size(); ++i) {
    const Column& c = columns_[i];
    const double bx = values[3 * i], by = values[3 * i + 1], bz = values[3 * i + 2];
    if (!c.narrow.empty()) {
      mode_pass_of(c.narrow.data(), n, bx, by, bz, dx, dy, dz);
    } else if (!c.medium.empty()) {
      mode_pass_of(c.medium.data(), n, bx, by, bz, dx, dy, dz);
    } else if (!c.wide.empty()) {
      mode_pass_of(c.wide.data(), n, bx, by, bz, dx, dy, dz);
    }
  }
  for (size_t v = 0; v < n; ++v) {
    positions[3 * v] += dx[v];
    positions[3 * v + 1] += dy[v];
    positions[3 * v + 2] += dz[v];
  }
}

}  // namespace ltmc
