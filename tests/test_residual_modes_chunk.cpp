// Format 1.3: a GOP's residual modes in an RMOD chunk right after its KEYF (spec §3.3a, R9, R19),
// so that the key frame can be shown before the modes have arrived.
#include <catch2/catch.hpp>

#include "codec/decoder/sequence_decoder.h"
#include "codec/encoder/sequence_encoder.h"
#include "format/chunk_reader.h"
#include "format/container.h"
#include "format/residual_modes_chunk.h"
#include "format/seek_index_chunk.h"
#include "chunk_edit.h"
#include "test_files.h"

using namespace ltmc;

namespace {

using test::chunks_of;

// The files here are 1.3 ones.
std::vector<uint8_t> file_of(const std::vector<format::Chunk>& chunks) { return test::file_of(chunks, 3); }

// The sample's first 6 frames in GOPs of 3 (residual modes on by default).
std::vector<uint8_t> six_frames() {
  EncoderOptions options;
  options.gop_length = 3;
  options.clusters = 8;
  return test::encode_sample(options, 6);
}

size_t index_of(const std::vector<format::Chunk>& chunks, uint32_t type, size_t from = 0) {
  for (size_t i = from; i < chunks.size(); ++i)
    if (chunks[i].type == type) return i;
  FAIL("no such chunk");
  return 0;
}

}  // namespace

TEST_CASE("residual modes chunk round trips and checks its fields", "[format][modes]") {
  format::SequenceHeader header;
  header.vertex_count = 5;
  header.face_count = 2;
  header.frame_count = 4;
  header.max_clusters = 4;
  header.anchor_step = 1e-4;
  format::ResidualModesChunk chunk;
  chunk.frame_index = 1;
  chunk.modes.mode_count = 2;
  chunk.modes.coefficient_step_shift = -3;
  chunk.modes.mode_step_log2 = 12;
  chunk.modes.mode_frames = 2;
  chunk.modes.mode_value_residuals = {10, -20, 30, 0, 0, -4096, 1, 1, 1, 2, 2, 2};
  chunk.modes.coefficient_residuals = {1, -1, 0, 7, -300000, 2, 0, 0, 5, 4};
  std::vector<uint8_t> bytes = format::serialize(chunk);
  format::ResidualModesChunk back;
  std::string error;
  REQUIRE(format::parse(bytes, header, format::DecodeLimits{}, back, error));
  REQUIRE(back.frame_index == 1);
  REQUIRE(back.modes.mode_count == 2);
  REQUIRE(back.modes.coefficient_step_shift == -3);
  REQUIRE(back.modes.mode_frames == 2);
  REQUIRE(back.modes.mode_value_residuals == chunk.modes.mode_value_residuals);
  REQUIRE(back.modes.coefficient_residuals == chunk.modes.coefficient_residuals);

  bytes.push_back(0);
  REQUIRE_FALSE(format::parse(bytes, header, format::DecodeLimits{}, back, error));
  REQUIRE(error.find("bytes after its last field") != std::string::npos);
  chunk.frame_index = 2;  // two frames would run past frame 3, the last
  REQUIRE_FALSE(format::parse(format::serialize(chunk), header, format::DecodeLimits{}, back, error));
  REQUIRE(error.find("frame count out of range") != std::string::npos);
  chunk.frame_index = 1;
  chunk.modes.mode_count = 0;
  REQUIRE_FALSE(format::parse(format::serialize(chunk), header, format::DecodeLimits{}, back, error));
  REQUIRE(error.find("mode count out of range") != std::string::npos);

  // Format 1.6: the coefficients in the layout the GOP's KEYF names (flag bit 3), which the caller
  // gives the parser; the other layout does not fit the same bytes.
  chunk.modes.mode_count = 2;
  for (const bool split : {false, true}) {
    chunk.split_coefficients = split;
    bytes = format::serialize(chunk);
    back = format::ResidualModesChunk{};
    back.split_coefficients = split;
    REQUIRE(format::parse(bytes, header, format::DecodeLimits{}, back, error));
    REQUIRE(back.modes.coefficient_residuals == chunk.modes.coefficient_residuals);
    back.split_coefficients = !split;
    REQUIRE_FALSE(format::parse(bytes, header, format::DecodeLimits{}, back, error));
  }
}

TEST_CASE("the encoder sends each GOP's modes in an RMOD after its KEYF (format 1.3), before its INTG", "[modes]") {
  const std::vector<uint8_t> bytes = six_frames();
  std::vector<uint32_t> types;
  for (const format::Chunk& chunk : chunks_of(bytes)) types.push_back(chunk.type);
  using namespace format;
  REQUIRE(types == std::vector<uint32_t>{kSequenceHeaderChunk, kKeyFrameConnectivityChunk, kKeyFrameChunk,
                                         kResidualModesChunk, kIntermediateGopChunk, kKeyFrameChunk,
                                         kResidualModesChunk, kIntermediateGopChunk, kSeekIndexChunk, kFinalChunk});
  REQUIRE(uint16_t(bytes[10] | bytes[11] << 8) == format::kWrittenMinorVersion);
  test::DecodeOutcome o = test::decode_whole(bytes);
  REQUIRE(o.ended);
  REQUIRE(o.frames == 6);
}

TEST_CASE("R19: an RMOD that does not directly follow a KEYF without modes is rejected", "[modes][bad-input]") {
  const std::vector<format::Chunk> chunks = chunks_of(six_frames());
  const size_t modes = index_of(chunks, format::kResidualModesChunk);

  std::vector<format::Chunk> moved = chunks;  // after the GOP's first INTF
  std::swap(moved[modes], moved[modes + 1]);
  test::DecodeOutcome o = test::decode_whole(file_of(moved));
  REQUIRE(o.error.find("residual modes that do not follow a key frame without them") != std::string::npos);

  std::vector<format::Chunk> twice = chunks;
  twice.insert(twice.begin() + long(modes) + 1, chunks[modes]);
  o = test::decode_whole(file_of(twice));
  REQUIRE(o.error.find("residual modes that do not follow a key frame without them") != std::string::npos);
  REQUIRE(o.frames == 1);

  std::vector<format::Chunk> renumbered = chunks;  // the second GOP's modes named after frame 0
  const size_t second = index_of(chunks, format::kResidualModesChunk, modes + 1);
  renumbered[second].payload[0] = 0;
  o = test::decode_whole(file_of(renumbered));
  REQUIRE(o.error.find("not the frame index of its key frame") != std::string::npos);
  REQUIRE(o.frames == 4);

  // An ancillary chunk between KEYF and RMOD is skipped, as anywhere.
  std::vector<format::Chunk> with_ancillary = chunks;
  format::Chunk note;
  note.type = format::fourcc('n', 'o', 't', 'e');
  note.payload = {1, 2, 3};
  with_ancillary.insert(with_ancillary.begin() + long(modes), note);
  REQUIRE(test::decode_whole(file_of(with_ancillary)).ended);
}

TEST_CASE("push mode gives the key frame before its RMOD has arrived", "[modes][push]") {
  const std::vector<uint8_t> bytes = six_frames();
  const std::vector<format::Chunk> chunks = chunks_of(bytes);
  const format::Chunk& modes = chunks[index_of(chunks, format::kResidualModesChunk)];
  SequenceDecoder decoder;
  decoder.push(bytes.data(), modes.offset);  // everything before the RMOD
  std::vector<float> xyz;
  REQUIRE(decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame);  // the key frame
  REQUIRE(decoder.next_frame(xyz) == SequenceDecoder::Status::kNeedData);
  decoder.push(bytes.data() + modes.offset, bytes.size() - modes.offset);
  decoder.finish_input();
  uint32_t frames = 1;
  while (decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame) ++frames;
  REQUIRE(decoder.error().empty());
  REQUIRE(frames == 6);
}
