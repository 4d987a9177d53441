#include "format/sequence_header.h"

#include <cmath>

#include "bitstream/byte_reader.h"
#include "bitstream/byte_writer.h"

namespace ltmc::format {

SequenceHeader chunk_bounds(const SequenceHeader& header, const DecodeLimits& limits) {
  SequenceHeader bounds = header;
  if (bounds.frame_count == 0) bounds.frame_count = limits.max_frames;
  return bounds;
}

std::vector<uint8_t> serialize(const SequenceHeader& h) {
  ByteWriter w;
  w.u32(h.vertex_count);
  w.u32(h.face_count);
  w.u32(h.frame_count);
  w.f32(h.frames_per_second);
  w.u32(h.gop_length);
  w.u32(h.max_clusters);
  w.u8(h.key_frame_qp);
  w.u8(h.matrix_step_log2);
  w.u16(h.segmented ? 1 : 0);  // flags
  w.f64(h.anchor_step);
  return w.take();
}

uint64_t estimated_decoder_memory(uint32_t vertex_count, uint32_t face_count, uint32_t clusters) {
  // Per vertex: positions, the solver's factor with its fill, right-hand sides. Per face: its
  // connectivity, label, and the 3×3 map from target matrices to the right-hand side.
  return 1024 * uint64_t(vertex_count) + 256 * uint64_t(face_count) + 256 * uint64_t(clusters);
}

bool parse(const std::vector<uint8_t>& payload, const DecodeLimits& limits, SequenceHeader& h, std::string& error,
           DecodeErrorKind* kind) {
  // Counts of zero break the format; counts over a limit break only this decoder's settings.
  auto malformed = [&](std::string message) {
    if (kind) *kind = DecodeErrorKind::kMalformed;
    error = std::move(message);
    return false;
  };
  auto over_limit = [&](std::string message) {
    if (kind) *kind = DecodeErrorKind::kLimit;
    error = std::move(message);
    return false;
  };
  ByteReader r(payload.data(), payload.size());
  h.vertex_count = r.u32();
  h.face_count = r.u32();
  h.frame_count = r.u32();
  h.frames_per_second = r.f32();
  h.gop_length = r.u32();
  h.max_clusters = r.u32();
  h.key_frame_qp = r.u8();
  h.matrix_step_log2 = r.u8();
  const uint16_t flags = r.u16();
  h.anchor_step = r.f64();
  if (!r.ok() || !r.at_end()) return malformed("sequence header has the wrong size");
  if (flags & ~1u) return malformed("sequence header: a reserved flag bit is set");
  h.segmented = (flags & 1) != 0;
  const struct {
    const char* name;
    uint32_t value, limit;
    bool may_be_zero;
  } counts[] = {{"vertex count", h.vertex_count, limits.max_vertices, false},
                {"face count", h.face_count, limits.max_faces, false},
                {"frame count", h.frame_count, limits.max_frames, true},  // 0: open-ended (1.4), FEND gives it
                {"cluster count", h.max_clusters, limits.max_clusters, false}};
  for (const auto& c : counts) {
    if (c.value == 0 && !c.may_be_zero) return malformed(std::string("sequence header: ") + c.name + " is zero");
    if (c.value > c.limit)
      return over_limit(std::string("sequence header: ") + c.name + " " + std::to_string(c.value) +
                        " is over the limit of " + std::to_string(c.limit));
  }
  if (!(std::isfinite(h.frames_per_second) && h.frames_per_second > 0))
    return malformed("sequence header: frame rate is not a positive number");
  if (h.matrix_step_log2 > 30) return malformed("sequence header: matrix step out of range");
  if (!(std::isfinite(h.anchor_step) && h.anchor_step > 0))
    return malformed("sequence header: anchor step is not a positive number");
  uint64_t memory = estimated_decoder_memory(h.vertex_count, h.face_count, h.max_clusters);
  if (memory > limits.max_memory_bytes)
    return over_limit("sequence header: decoding needs about " + std::to_string(memory >> 20) +
                      " MiB, more than the limit of " + std::to_string(limits.max_memory_bytes >> 20) + " MiB");
  return true;
}

}  // namespace ltmc::format
