#include "format/sequence_header.h"

#include <cmath>

#include "bitstream/byte_reader.h"
#include "bitstream/byte_writer.h"

namespace ltmc::format {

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
  w.u16(0);  // reserved
  w.f64(h.anchor_step);
  return w.take();
}

uint64_t estimated_decoder_memory(uint32_t vertex_count, uint32_t face_count, uint32_t clusters) {
  // Per vertex: positions, the solver's factor with its fill, right-hand sides. Per face: its
  // connectivity, label, and the 3×3 map from target matrices to the right-hand side.
  return 1024 * uint64_t(vertex_count) + 256 * uint64_t(face_count) + 256 * uint64_t(clusters);
}

bool parse(const std::vector<uint8_t>& payload, const DecodeLimits& limits, SequenceHeader& h, std::string& error) {
  ByteReader r(payload.data(), payload.size());
  h.vertex_count = r.u32();
  h.face_count = r.u32();
  h.frame_count = r.u32();
  h.frames_per_second = r.f32();
  h.gop_length = r.u32();
  h.max_clusters = r.u32();
  h.key_frame_qp = r.u8();
  h.matrix_step_log2 = r.u8();
  uint16_t reserved = r.u16();
  h.anchor_step = r.f64();
  if (!r.ok() || !r.at_end()) return error = "sequence header has the wrong size", false;
  if (reserved != 0) return error = "sequence header: reserved field is not zero", false;
  if (h.vertex_count == 0 || h.vertex_count > limits.max_vertices)
    return error = "sequence header: vertex count " + std::to_string(h.vertex_count) + " is zero or over the limit",
           false;
  if (h.face_count == 0 || h.face_count > limits.max_faces)
    return error = "sequence header: face count " + std::to_string(h.face_count) + " is zero or over the limit", false;
  if (h.frame_count == 0 || h.frame_count > limits.max_frames)
    return error = "sequence header: frame count " + std::to_string(h.frame_count) + " is zero or over the limit",
           false;
  if (h.max_clusters == 0 || h.max_clusters > limits.max_clusters)
    return error = "sequence header: cluster count is zero or over the limit", false;
  if (!(std::isfinite(h.frames_per_second) && h.frames_per_second > 0))
    return error = "sequence header: frame rate is not a positive number", false;
  if (h.matrix_step_log2 > 30) return error = "sequence header: matrix step out of range", false;
  if (!(std::isfinite(h.anchor_step) && h.anchor_step > 0))
    return error = "sequence header: anchor step is not a positive number", false;
  uint64_t memory = estimated_decoder_memory(h.vertex_count, h.face_count, h.max_clusters);
  if (memory > limits.max_memory_bytes)
    return error = "sequence header: decoding needs about " + std::to_string(memory >> 20) +
                   " MiB, more than the limit of " + std::to_string(limits.max_memory_bytes >> 20) + " MiB",
           false;
  return true;
}

}  // namespace ltmc::format
