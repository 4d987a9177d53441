#include "format/segment_chunk.h"

#include <cmath>

#include "bitstream/byte_reader.h"
#include "bitstream/byte_writer.h"

namespace ltmc::format {

std::vector<uint8_t> serialize(const SegmentChunk& segment) {
  ByteWriter w;
  w.u32(segment.frame_index);
  w.u32(segment.vertex_count);
  w.u32(segment.face_count);
  w.u32(0);  // reserved
  w.f64(segment.anchor_step);
  return w.take();
}

bool parse(const std::vector<uint8_t>& payload, const SequenceHeader& bounds, const DecodeLimits& limits,
           SegmentChunk& segment, std::string& error, DecodeErrorKind* kind) {
  auto fail = [&](DecodeErrorKind k, std::string message) {
    if (kind) *kind = k;
    error = "segment: " + std::move(message);
    return false;
  };
  ByteReader r(payload.data(), payload.size());
  segment.frame_index = r.u32();
  segment.vertex_count = r.u32();
  segment.face_count = r.u32();
  const uint32_t reserved = r.u32();
  segment.anchor_step = r.f64();
  if (!r.ok() || !r.at_end()) return fail(DecodeErrorKind::kMalformed, "the chunk has the wrong size");
  if (reserved != 0) return fail(DecodeErrorKind::kMalformed, "reserved field is not zero");
  if (segment.frame_index >= bounds.frame_count) return fail(DecodeErrorKind::kMalformed, "frame index past the last frame");
  if (segment.vertex_count == 0 || segment.face_count == 0)
    return fail(DecodeErrorKind::kMalformed, "vertex or face count is zero");
  if (segment.vertex_count > limits.max_vertices || segment.face_count > limits.max_faces)
    return fail(DecodeErrorKind::kLimit, std::to_string(segment.vertex_count) + " vertices and " +
                                             std::to_string(segment.face_count) + " faces are over the limits of " +
                                             std::to_string(limits.max_vertices) + " and " +
                                             std::to_string(limits.max_faces));
  if (!(std::isfinite(segment.anchor_step) && segment.anchor_step > 0))
    return fail(DecodeErrorKind::kMalformed, "anchor step is not a positive number");
  const uint64_t memory = estimated_decoder_memory(segment.vertex_count, segment.face_count, bounds.max_clusters);
  if (memory > limits.max_memory_bytes)
    return fail(DecodeErrorKind::kLimit, "decoding needs about " + std::to_string(memory >> 20) +
                                             " MiB, more than the limit of " +
                                             std::to_string(limits.max_memory_bytes >> 20) + " MiB");
  return true;
}

SequenceHeader segment_header(const SequenceHeader& file, const SegmentChunk& segment) {
  SequenceHeader header = file;
  header.vertex_count = segment.vertex_count;
  header.face_count = segment.face_count;
  header.anchor_step = segment.anchor_step;
  return header;
}

}  // namespace ltmc::format
