#include "codec/encoder/encoder_memory.h"

#include <algorithm>
#include <cstdio>

#include "codec/encoder/gop_placement.h"

namespace ltmc {
namespace {

// Per vertex and frame of a GOP: its frames as read (in double, or in float: gop_frames.h), and
// the residuals the modes are fitted to.
constexpr uint64_t kFrameBytes = 24, kFloatFrameBytes = 12, kResidualBytes = 24;
// Per face and intermediate frame: with labels per frame, each frame's labels and label changes;
// with whole trajectories (no principal components), 9 floats.
constexpr uint64_t kFrameLabelBytes = 12, kTrajectoryBytes = 36;
// Per vertex of a GOP being coded, whatever its length: the key frame's factorisation, its faces'
// local frames, the projected trajectories, Draco's coder, the modes' coefficients; and per
// thread beyond the first inside the GOP, a copy of the factorisation for its solves. Measured
// with one thread at one GOP of 48 frames of elephant-gallop and its subdivisions, beside the
// frames and residuals and the fixed part: 0.7 KiB per vertex from 42 k to 169 k vertices,
// 1.1 KiB from 169 k to 677 k (the factorisation's fill grows faster than the vertices), and
// 0.19 KiB more with two threads at 677 k; the estimate keeps a margin above.
constexpr uint64_t kBytesPerVertex = 1280, kBytesPerVertexPerThread = 256;
// Per vertex and level trial coded at once (two with threads, else one), with a target: the
// trial's modes fitted and its candidates' coefficients. Measured on elephant-gallop at
// --target kg=0.5: 4.0 KiB with one thread, 7.8 with two.
constexpr uint64_t kTargetTrialBytesPerVertex = 6144;
// Per intermediate frame, whatever the mesh, with labels per GOP: the trajectories' sample for
// their principal components (4096 faces, 9 doubles each per frame) and its products.
constexpr uint64_t kSampleBytesPerFrame = 512 << 10;
// The process itself: code, libraries, the mesh's faces as read, thread stacks.
constexpr uint64_t kFixedBytes = 64ull << 20;

// The longest GOP and the GOP count of `frame_count` frames at `gop_length` with these cuts.
void gop_shape(uint32_t frame_count, uint32_t gop_length, const std::vector<uint32_t>& cuts, uint32_t& longest,
               uint32_t& count) {
  const std::vector<uint32_t> boundaries = gop_boundaries(frame_count, gop_length, cuts);
  longest = 0;
  for (size_t g = 0; g + 1 < boundaries.size(); ++g) longest = std::max(longest, boundaries[g + 1] - boundaries[g]);
  count = uint32_t(boundaries.size() - 1);
}

}  // namespace

uint64_t estimated_encoder_memory(const EncoderOptions& options, uint32_t vertex_count, uint32_t face_count,
                                  uint32_t longest_gop, uint32_t gops_at_once, bool measured, bool float_frames) {
  const uint64_t v = vertex_count, f = face_count, frames = std::max<uint32_t>(longest_gop, 1);
  const uint64_t intermediate = frames - 1;
  const bool with_target = options.target.measure != EncoderTarget::Measure::kNone;
  const uint64_t frame_bytes = float_frames ? kFloatFrameBytes : kFrameBytes;
  const uint64_t threads_per_gop = std::max<uint64_t>(1, options.threads / std::max<uint32_t>(gops_at_once, 1));
  uint64_t gop = frame_bytes * v * frames + (kBytesPerVertex + kBytesPerVertexPerThread * (threads_per_gop - 1)) * v;
  if (options.residual_modes > 0 || measured || with_target) {
    // A target's search holds the best setting's residuals beside those of the one (two, with
    // threads) it tries.
    const uint64_t trials = options.threads > 1 ? 2 : 1;
    gop += (with_target ? 1 + trials : 1) * kResidualBytes * v * intermediate;
    if (with_target && intermediate > 0) gop += trials * kTargetTrialBytesPerVertex * v;
  }
  if (!options.labels_per_gop) gop += kFrameLabelBytes * f * intermediate;
  if (options.labels_per_gop &&
      (options.trajectory_components == 0 || options.trajectory_components >= 9 * intermediate))
    gop += kTrajectoryBytes * f * intermediate;
  else if (options.labels_per_gop)
    gop += kSampleBytesPerFrame * intermediate;
  return kFixedBytes + gop * std::max<uint32_t>(gops_at_once, 1);
}

bool fit_memory_limit(EncoderOptions& options, uint32_t vertex_count, uint32_t face_count, uint32_t frame_count,
                      const std::vector<uint32_t>& cuts, bool measured, bool float_frames, uint32_t& gops_at_once,
                      std::string& error) {
  const uint64_t limit = options.memory_limit;
  if (limit == 0) return true;
  auto notify = [&](const std::string& note) {
    if (options.notify) options.notify(note);
  };
  uint32_t longest = 0, count = 0;
  gop_shape(frame_count, options.gop_length, cuts, longest, count);
  const uint32_t threads_at_once = std::max<uint32_t>(1, std::min(gops_at_once, count));
  auto need = [&](uint32_t at_once) {
    return estimated_encoder_memory(options, vertex_count, face_count, longest, at_once, measured, float_frames);
  };
  uint32_t at_once = threads_at_once;
  while (at_once > 1 && need(at_once) > limit) --at_once;
  gops_at_once = at_once;
  if (need(at_once) <= limit) {
    if (at_once < threads_at_once)
      notify(std::to_string(threads_at_once) + " GOPs at once would need about " +
             memory_size_text(need(threads_at_once)) + ", more than the memory limit of " + memory_size_text(limit) +
             ": coding " + std::to_string(at_once) + " at a time (the same bytes)");
    return true;
  }
  const uint32_t asked = options.gop_length, asked_longest = longest;
  const uint64_t asked_need = need(1);
  // The longest GOPs that fit, one at a time: GOP lengths from the asked one down.
  for (uint32_t gop_length = std::min(asked, frame_count); gop_length >= 1; --gop_length) {
    gop_shape(frame_count, gop_length, cuts, longest, count);
    if (need(1) > limit) continue;
    options.gop_length = gop_length;
    notify("GOPs of up to " + std::to_string(asked_longest) + " frames (--gop " + std::to_string(asked) +
           ") would need about " + memory_size_text(asked_need) + ", more than the memory limit of " +
           memory_size_text(limit) + ": coding GOPs of " + std::to_string(gop_length) +
           (gop_length == 1 ? " frame" : " frames") + " instead (--gop " + std::to_string(gop_length) + ", about " +
           memory_size_text(need(1)) + ")");
    return true;
  }
  return memory_limit_allows_any_gop(options, vertex_count, face_count, frame_count, measured, error);
}

bool memory_limit_allows_any_gop(const EncoderOptions& options, uint32_t vertex_count, uint32_t face_count,
                                 uint32_t frame_count, bool measured, std::string& error) {
  const uint64_t limit = options.memory_limit;
  const uint64_t least = estimated_encoder_memory(options, vertex_count, face_count, 1, 1, measured, false);
  if (limit == 0 || least <= limit) return true;
  uint32_t longest = 0, count = 0;
  gop_shape(frame_count, options.gop_length, {}, longest, count);
  const uint64_t asked = estimated_encoder_memory(options, vertex_count, face_count, longest, 1, measured, false);
  error = "encoding " + std::to_string(vertex_count) + " vertices and " + std::to_string(face_count) +
          " faces needs about " + memory_size_text(least) + " even in GOPs of 1 frame (" + memory_size_text(asked) +
          " at --gop " + std::to_string(options.gop_length) + "), more than the memory limit of " +
          memory_size_text(limit);
  return false;
}

std::string memory_size_text(uint64_t bytes) {
  char text[32];
  if (bytes >= (1ull << 30))
    std::snprintf(text, sizeof text, "%.1f GiB", double(bytes) / double(1ull << 30));
  else
    std::snprintf(text, sizeof text, "%.0f MiB", double(bytes) / double(1ull << 20));
  return text;
}

}  // namespace ltmc
