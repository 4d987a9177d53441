#pragma once
// Files for tests: the bundled sample encoded with given options, and a whole .ltmc file decoded
// front to back with its outcome or its frames.
#include <catch2/catch.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "app_common.h"
#include "bitstream/byte_source.h"
#include "codec/decoder/sequence_decoder.h"
#include "codec/encoder/sequence_encoder.h"
#include "mesh_file.h"

namespace ltmc::test {

// The sample's first `frames` frames (of 40).
inline std::vector<uint8_t> encode_sample(const EncoderOptions& options, uint32_t frames, PartSizes* sizes = nullptr) {
  app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  sequence.files.resize(frames);
  std::vector<uint8_t> bytes;
  PartSizes own;
  std::string error;
  const bool ok = encode_sequence(options, sequence.faces, sequence.vertex_count, frames,
                                  app::mesh_frame_source(sequence), bytes, sizes ? *sizes : own, error);
  INFO(error);
  REQUIRE(ok);
  return bytes;
}

struct DecodeOutcome {
  uint32_t frames = 0;         // frames returned before the end or the error
  bool ended = false;          // kEnd: the whole file decoded
  std::string error;           // the decoder's message, empty if it ended
  std::vector<uint32_t> faces;
};

inline DecodeOutcome decode_whole(const std::vector<uint8_t>& bytes, const format::DecodeLimits& limits = {}) {
  MemorySource source(bytes.data(), bytes.size());
  SequenceDecoder decoder(source, limits);
  std::vector<float> xyz;
  DecodeOutcome o;
  SequenceDecoder::Status status;
  while ((status = decoder.next_frame(xyz)) == SequenceDecoder::Status::kFrame) ++o.frames;
  o.ended = status == SequenceDecoder::Status::kEnd;
  o.error = decoder.error();
  o.faces = decoder.faces();
  return o;
}

// Every frame of a file that must decode to its end, front to back.
inline std::vector<std::vector<float>> decoded_frames(const std::vector<uint8_t>& bytes) {
  MemorySource source(bytes.data(), bytes.size());
  SequenceDecoder decoder(source);
  std::vector<std::vector<float>> frames;
  std::vector<float> xyz;
  while (decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame) frames.push_back(xyz);
  INFO(decoder.error());
  REQUIRE(decoder.error().empty());
  return frames;
}

}  // namespace ltmc::test
