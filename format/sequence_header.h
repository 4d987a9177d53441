#pragma once
// SEQH: the first chunk. Counts and coding parameters that every later chunk is read against.
#include <cstdint>
#include <string>
#include <vector>

#include "format/decode_error.h"

namespace ltmc::format {

// Upper bounds a decoder enforces before allocating (spec §5, "Limits").
struct DecodeLimits {
  uint32_t max_vertices = 1u << 24;
  uint32_t max_faces = 1u << 25;
  uint32_t max_frames = 1u << 24;
  uint32_t max_clusters = 1u << 16;
  uint32_t max_anchors = 1u << 20;
  uint32_t max_chunk_size = 1u << 30;
  // A file whose counts would make the decoder's state (one key frame, its factorisation and the
  // prediction state) larger than this is refused right after its sequence header.
  uint64_t max_memory_bytes = uint64_t(1) << 30;
};

// The decoder's memory for these counts, an upper estimate (spec §5).
uint64_t estimated_decoder_memory(uint32_t vertex_count, uint32_t face_count, uint32_t clusters);

struct SequenceHeader {
  uint32_t vertex_count = 0;
  uint32_t face_count = 0;
  uint32_t frame_count = 0;      // 0: open-ended (since 1.4), not known when the file began; FEND gives it
  float frames_per_second = 30.0f;
  uint32_t gop_length = 0;       // key frame every gop_length frames (informative)
  uint32_t max_clusters = 0;     // no intermediate frame uses more clusters than this
  uint8_t key_frame_qp = 0;      // Draco position quantisation bits (informative)
  uint8_t matrix_step_log2 = 0;  // matrix entries are integers times 2^-matrix_step_log2
  double anchor_step = 0;        // anchor coordinates are integers times anchor_step
  // Flags bit 0 (since 1.8): the topology may change, at SEGM chunks (spec §3.2c). Then
  // vertex_count, face_count and anchor_step are the first segment's.
  bool segmented = false;
};

// `header` as the chunks after it are checked against: an open-ended file's frame count, not
// known until FEND (spec §3.6), taken as the limit's.
SequenceHeader chunk_bounds(const SequenceHeader& header, const DecodeLimits& limits);

std::vector<uint8_t> serialize(const SequenceHeader& header);
// False with `error` set if the payload is malformed or a count breaks a limit; `kind`, if given,
// says which (kLimit or kMalformed).
bool parse(const std::vector<uint8_t>& payload, const DecodeLimits& limits, SequenceHeader& header, std::string& error,
           DecodeErrorKind* kind = nullptr);

}  // namespace ltmc::format
