// Damaged and hostile .ltmc input: every case fails with a message, never a crash or a frame built
// from bad bytes. The base file is a small conformance vector so that every offset can be tried.
#include <catch2/catch.hpp>

#include "app_common.h"
#include "bitstream/byte_source.h"
#include "bitstream/byte_writer.h"
#include "bitstream/crc32c.h"
#include "codec/decoder/sequence_decoder.h"
#include "format/container.h"
#include "format/sequence_header.h"
#include "test_files.h"

using namespace ltmc;

namespace {

std::vector<uint8_t> small_file() {
  return app::read_whole_file(std::string(LTMC_VECTORS_DIR) + "/awkward-6frames-gop3-k4.ltmc");
}

// Rewrites the sequence header chunk with a changed field and a valid CRC, as an attacker would.
std::vector<uint8_t> with_header(std::vector<uint8_t> bytes, size_t field_offset, uint32_t value) {
  size_t payload = format::kFileHeaderSize + 8;
  for (int b = 0; b < 4; ++b) bytes[payload + field_offset + b] = uint8_t(value >> (8 * b));
  uint32_t length = bytes[format::kFileHeaderSize + 4] | bytes[format::kFileHeaderSize + 5] << 8;
  uint32_t crc = crc32c(0, &bytes[format::kFileHeaderSize], 8 + length);
  for (int b = 0; b < 4; ++b) bytes[payload + length + b] = uint8_t(crc >> (8 * b));
  return bytes;
}

}  // namespace

TEST_CASE("the base file decodes", "[bad-input]") {
  test::DecodeOutcome o = test::decode_whole(small_file());
  REQUIRE(o.ended);
  REQUIRE(o.frames == 6);
}

TEST_CASE("R4: empty input and a wrong magic are rejected", "[bad-input]") {
  REQUIRE(test::decode_whole({}).error.find("empty") != std::string::npos);
  std::vector<uint8_t> bytes = small_file();
  bytes[0] = 'X';
  REQUIRE(test::decode_whole(bytes).error.find("magic") != std::string::npos);
}

TEST_CASE("R5: a newer major version is rejected, a newer minor version is read", "[bad-input]") {
  std::vector<uint8_t> bytes = small_file();
  bytes[8] = 2;
  REQUIRE(test::decode_whole(bytes).error.find("version 2") != std::string::npos);
  bytes[8] = 1;
  bytes[10] = 7;
  REQUIRE(test::decode_whole(bytes).ended);
}

TEST_CASE("R7/R10: a file cut at any byte offset fails after its complete frames", "[bad-input]") {
  std::vector<uint8_t> bytes = small_file();
  uint32_t frames_before = 0;
  for (size_t cut = 0; cut < bytes.size(); ++cut) {
    std::vector<uint8_t> prefix(bytes.begin(), bytes.begin() + long(cut));
    test::DecodeOutcome o = test::decode_whole(prefix);
    INFO("cut at " << cut);
    REQUIRE_FALSE(o.ended);
    REQUIRE_FALSE(o.error.empty());
    // Longer prefixes never give fewer frames: each frame comes out as soon as its chunk is whole.
    REQUIRE(o.frames >= frames_before);
    frames_before = o.frames;
  }
  REQUIRE(frames_before == 6);  // cut inside the seek index or final chunk: all frames came out
}

TEST_CASE("R6: any single changed byte is rejected, naming the chunk", "[bad-input]") {
  const std::vector<uint8_t> bytes = small_file();
  for (size_t i = 0; i < bytes.size(); ++i) {
    if (i == 10 || i == 11) continue;  // the minor version: any value is valid
    std::vector<uint8_t> damaged = bytes;
    damaged[i] ^= 0x5A;
    test::DecodeOutcome o = test::decode_whole(damaged);
    INFO("byte " << i << ": " << o.error);
    REQUIRE_FALSE(o.ended);
    REQUIRE_FALSE(o.error.empty());
    if (i >= format::kFileHeaderSize) REQUIRE(o.error.find("byte") != std::string::npos);
  }
}

TEST_CASE("R7: a chunk length pointing past the end is rejected", "[bad-input]") {
  std::vector<uint8_t> bytes = small_file();
  bytes[format::kFileHeaderSize + 4] = 0xFF;
  bytes[format::kFileHeaderSize + 5] = 0xFF;
  test::DecodeOutcome o = test::decode_whole(bytes);
  REQUIRE(o.error.find("cut short") != std::string::npos);
}

TEST_CASE("R11/R17: counts needing more memory than the limit are rejected before allocating", "[bad-input]") {
  // Vertex count 2^24 and face count 2^25 are within the count limits but need ~24 GiB.
  std::vector<uint8_t> bytes = with_header(with_header(small_file(), 0, 1u << 24), 4, 1u << 25);
  test::DecodeOutcome o = test::decode_whole(bytes);
  REQUIRE(o.error.find("more than the limit") != std::string::npos);
  // The same file is refused under a tighter limit even with its real counts.
  format::DecodeLimits tight;
  tight.max_memory_bytes = 1024;
  REQUIRE(test::decode_whole(small_file(), tight).error.find("limit") != std::string::npos);
  // Counts above the count limits.
  REQUIRE_FALSE(test::decode_whole(with_header(small_file(), 0, 0xFFFFFFFFu)).error.empty());
  REQUIRE_FALSE(test::decode_whole(with_header(small_file(), 0, 0)).error.empty());
}

TEST_CASE("R10: trailing bytes after the final chunk are rejected", "[bad-input]") {
  std::vector<uint8_t> bytes = small_file();
  bytes.push_back(0);
  test::DecodeOutcome o = test::decode_whole(bytes);
  REQUIRE(o.frames == 6);
  REQUIRE(o.error.find("after the final chunk") != std::string::npos);
}

TEST_CASE("R8: an unknown ancillary chunk is skipped, an unknown critical chunk rejected", "[bad-input]") {
  std::vector<uint8_t> bytes = small_file();
  // Insert a chunk just before FEND (the last 16 bytes: 12 overhead + 4 payload).
  for (uint32_t type : {format::fourcc('x', 't', 'r', 'a'), format::fourcc('X', 'T', 'R', 'A')}) {
    ByteWriter extra;
    format::write_chunk(extra, type, {1, 2, 3});
    std::vector<uint8_t> edited(bytes.begin(), bytes.end() - 16);
    edited.insert(edited.end(), extra.data().begin(), extra.data().end());
    edited.insert(edited.end(), bytes.end() - 16, bytes.end());
    test::DecodeOutcome o = test::decode_whole(edited);
    if (format::is_critical(type)) {
      REQUIRE(o.error.find("unknown critical chunk XTRA") != std::string::npos);
    } else {
      REQUIRE(o.ended);
      REQUIRE(o.frames == 6);
    }
  }
}
