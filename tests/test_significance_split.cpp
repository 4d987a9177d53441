// Format 1.6: the residual modes' coefficients as a significance mask and the nonzero ones
// (spec §3.3, KEYF flag bit 3), read back exactly, and every malformed block rejected. An RMOD in
// either layout: test_residual_modes_chunk.cpp.
#include <catch2/catch.hpp>

#include <cstdint>
#include <limits>

#include "chunk_edit.h"
#include "format/block_field.h"
#include "format/chunk_reader.h"
#include "format/container.h"
#include "format/significance_split.h"
#include "codec/encoder/sequence_encoder.h"
#include "test_files.h"

using namespace ltmc;

namespace {

constexpr int32_t kLowest = std::numeric_limits<int32_t>::min(), kHighest = std::numeric_limits<int32_t>::max();

// The split blocks of `values` read back into as many values, or false with the error.
bool read_back(const std::vector<uint8_t>& bytes, size_t count, std::vector<int32_t>& values, std::string& error) {
  ByteReader r(bytes.data(), bytes.size());
  values.assign(count, 99);
  return format::read_significance_split(r, "test", "mode coefficient", values, error) && r.at_end();
}

// A mask block and a values block written as given, for damaged inputs.
std::vector<uint8_t> blocks(const std::vector<uint8_t>& mask, const std::vector<int64_t>& moved) {
  ByteWriter values, w;
  for (int64_t t : moved) values.svarint(t);
  format::write_block_field(w, mask);
  format::write_block_field(w, values.take());
  return w.take();
}

}  // namespace

TEST_CASE("significance split round trips every residual, the signs of 1 and -1 included", "[format][modes]") {
  for (const std::vector<int32_t>& values :
       {std::vector<int32_t>{1, -1, 0, 2, -2, 0, 0, 0, 0, 5},
        std::vector<int32_t>{kLowest, kHighest, 0, 1, -1, kHighest - 1, kLowest + 1},
        std::vector<int32_t>(17, 0), std::vector<int32_t>(8, -1), std::vector<int32_t>{}}) {
    ByteWriter w;
    format::write_significance_split(w, values);
    std::vector<int32_t> back;
    std::string error;
    REQUIRE(read_back(w.take(), values.size(), back, error));
    REQUIRE(back == values);
  }
}

TEST_CASE("significance split rejects a mask of another length, padding bits and values that do not match",
          "[format][modes]") {
  std::vector<int32_t> back;
  std::string error;
  // 10 residuals: a mask of 2 bytes, bits 8 and 9 in the second.
  REQUIRE(read_back(blocks({0x01, 0x02}, {4, -3}), 10, back, error));
  REQUIRE(back == std::vector<int32_t>{5, 0, 0, 0, 0, 0, 0, 0, 0, -3});
  REQUIRE_FALSE(read_back(blocks({0x01}, {4}), 10, back, error));
  REQUIRE(error.find("mask has the wrong length") != std::string::npos);
  REQUIRE_FALSE(read_back(blocks({0x01, 0x00, 0x00}, {4}), 10, back, error));
  REQUIRE(!error.empty());  // above the mask's bound: zstd's content check
  REQUIRE_FALSE(read_back(blocks({0x01, 0x04}, {4, 1}), 10, back, error));
  REQUIRE(error.find("padding bits set") != std::string::npos);
  REQUIRE_FALSE(read_back(blocks({0x03, 0x00}, {4}), 10, back, error));
  REQUIRE(error.find("do not match the mask") != std::string::npos);
  REQUIRE_FALSE(read_back(blocks({0x01, 0x00}, {4, 5}), 10, back, error));
  REQUIRE(!error.empty());  // more values than set bits: past the values' bound or left over
  // A sent value whose residual leaves the signed 32-bit range.
  REQUIRE_FALSE(read_back(blocks({0x01, 0x00}, {int64_t(kHighest)}), 10, back, error));
  REQUIRE(error.find("out of range") != std::string::npos);
  REQUIRE_FALSE(read_back(blocks({0x01, 0x00}, {int64_t(kLowest) - 1}), 10, back, error));
  REQUIRE(error.find("out of range") != std::string::npos);
}

TEST_CASE("the encoder writes a 1.8 file whose key frames with modes name the split layout", "[codec][modes]") {
  EncoderOptions options;
  options.gop_length = 3;
  options.clusters = 8;
  const std::vector<uint8_t> bytes = test::encode_sample(options, 6);
  REQUIRE(uint16_t(bytes[10] | bytes[11] << 8) == 8);  // every file written is 1.8
  size_t key_frames = 0;
  for (const format::Chunk& chunk : test::chunks_of(bytes)) {
    if (chunk.type != format::kKeyFrameChunk) continue;
    REQUIRE((chunk.payload[4] & 8) != 0);  // flags, after the u32 frame index
    REQUIRE((chunk.payload[4] & 32) != 0);  // and, since 1.7, in the depth-first order
    REQUIRE((chunk.payload[4] & 64) != 0);  // with the mode values by mode
    ++key_frames;
  }
  REQUIRE(key_frames == 2);
  const test::DecodeOutcome decoded = test::decode_whole(bytes);
  REQUIRE(decoded.ended);
  REQUIRE(decoded.frames == 6);
}
