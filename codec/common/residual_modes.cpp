#include "codec/common/residual_modes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "codec/common/frame_prediction.h"

namespace ltmc {

// The neighbours' mean, rounded half away from zero, in integers so that every decoder forms the
// same prediction.
int64_t predicted_coefficient(const std::vector<int64_t>& q, uint32_t modes, const LowerNeighbours& n, uint32_t v, uint32_t i) {
  const uint32_t begin = n.start[v], end = n.start[v + 1];
  if (begin == end) return 0;
  // |q| ≤ 2^40 and a vertex may have up to 2^25 neighbours: the sum needs more than 64 bits.
  __int128 sum = 0;
  for (uint32_t e = begin; e < end; ++e) sum += q[size_t(n.index[e]) * modes + i];
  const __int128 count = end - begin;
  if (sum > -(__int128(1) << 62) && sum < (__int128(1) << 62)) {  // as always in practice: a 64-bit division,
    const int64_t s = int64_t(sum), c = int64_t(count);           // far cheaper than a 128-bit one, same result
    return s >= 0 ? (s + c / 2) / c : -((-s + c / 2) / c);
  }
  return int64_t(sum >= 0 ? (sum + count / 2) / count : -((-sum + count / 2) / count));
}


LowerNeighbours LowerNeighbours::of(const std::vector<uint32_t>& faces, uint32_t vertex_count) {
  // Each corner pair once per face, as (higher, lower); sorted and deduplicated.
  std::vector<uint64_t> pairs;
  pairs.reserve(faces.size() * 2);
  for (size_t f = 0; f + 2 < faces.size(); f += 3)
    for (int c = 0; c < 3; ++c) {
      uint32_t a = faces[f + c], b = faces[f + (c + 1) % 3];
      if (a == b || a >= vertex_count || b >= vertex_count) continue;
      pairs.push_back(uint64_t(std::max(a, b)) << 32 | std::min(a, b));
    }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  LowerNeighbours n;
  n.start.assign(size_t(vertex_count) + 1, 0);
  n.index.reserve(pairs.size());
  for (uint64_t p : pairs) {
    ++n.start[(p >> 32) + 1];
    n.index.push_back(uint32_t(p));
  }
  for (uint32_t v = 0; v < vertex_count; ++v) n.start[v + 1] += n.start[v];
  return n;
}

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

bool reconstruct_coefficients(const std::vector<int32_t>& residuals, uint32_t modes, const LowerNeighbours& neighbours,
                              std::vector<int64_t>& q) {
  const uint32_t vertex_count = uint32_t(neighbours.start.size() - 1);
  q.assign(residuals.size(), 0);
  std::vector<int64_t> one;
  for (uint32_t i = 0; i < modes; ++i) {
    if (!reconstruct_one_mode(&residuals[size_t(i) * vertex_count], neighbours, one)) return false;
    for (uint32_t v = 0; v < vertex_count; ++v) q[size_t(v) * modes + i] = one[v];
  }
  return true;
}

bool coefficient_residuals(const std::vector<int64_t>& q, uint32_t modes, const LowerNeighbours& neighbours,
                           std::vector<int32_t>& residuals) {
  const uint32_t vertex_count = uint32_t(neighbours.start.size() - 1);
  residuals.resize(q.size());
  for (uint32_t i = 0; i < modes; ++i)
    for (uint32_t v = 0; v < vertex_count; ++v) {
      const int64_t r = q[size_t(v) * modes + i] - predicted_coefficient(q, modes, neighbours, v, i);
      if (r < INT32_MIN || r > INT32_MAX) return false;
      residuals[size_t(i) * vertex_count + v] = int32_t(r);
    }
  return true;
}

bool reconstruct_mode_values(const std::vector<int32_t>& residuals, uint32_t modes, std::vector<int64_t>& values) {
  const size_t per_frame = size_t(modes) * 3;
  values.resize(residuals.size());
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

bool mode_value_residuals(const std::vector<int64_t>& values, uint32_t modes, std::vector<int32_t>& residuals) {
  const size_t per_frame = size_t(modes) * 3;
  residuals.resize(values.size());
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
// lanes instead of SSE2's two) and picked at run time where the processor has it. Without FMA:
// every product and sum is rounded as in the scalar code, so the frames are bit for bit the same.
// Not under GCC's ThreadSanitizer: it instruments the clones' resolver, which the dynamic loader
// runs while it relocates libltmc (an IRELATIVE relocation), before the sanitizer has started, and
// its __tsan_func_entry then reads a thread state that does not exist yet: every program linking
// the library crashed while it loaded.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__gnu_linux__) && \
    !defined(__SANITIZE_THREAD__)
#define LTMC_MODE_PASS_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define LTMC_MODE_PASS_CLONES
#endif
LTMC_MODE_PASS_CLONES void mode_pass_of(const int16_t* c, size_t n, double bx, double by, double bz, double* dx,
                                        double* dy, double* dz) {
  mode_pass(c, n, bx, by, bz, dx, dy, dz);
}
LTMC_MODE_PASS_CLONES void mode_pass_of(const int32_t* c, size_t n, double bx, double by, double bz, double* dx,
                                        double* dy, double* dz) {
  mode_pass(c, n, bx, by, bz, dx, dy, dz);
}
LTMC_MODE_PASS_CLONES void mode_pass_of(const double* c, size_t n, double bx, double by, double bz, double* dx,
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
                                   const LowerNeighbours& neighbours) {
  // Mode by mode: one mode's 64-bit coefficients at a time, then stored in their narrowest type.
  const size_t vertex_count = neighbours.start.size() - 1;
  columns_.clear();
  columns_.reserve(modes);
  std::vector<int64_t> one;
  for (uint32_t i = 0; i < modes; ++i) {
    if (!reconstruct_one_mode(&residuals[i * vertex_count], neighbours, one)) {
      columns_.clear();
      return false;
    }
    columns_.push_back(column_of(one));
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
