// seek() takes the key frames from the seek index (sidx) when the file ends in a sound one, and
// walks the chunk headers when the index is missing or does not describe the file (spec §3.5).
#include <catch2/catch.hpp>

#include "bitstream/byte_source.h"
#include "chunk_edit.h"
#include "codec/decoder/sequence_decoder.h"
#include "codec/encoder/sequence_encoder.h"
#include "format/container.h"
#include "format/seek_index_chunk.h"
#include "test_files.h"

using namespace ltmc;

namespace {

// The sample's first 9 frames in three GOPs of 3.
std::vector<uint8_t> three_gops() {
  EncoderOptions options;
  options.gop_length = 3;
  options.clusters = 8;
  return test::encode_sample(options, 9);
}

// Seeks to `frame` in a fresh decoder; its frame, or empty with the error.
std::vector<float> frame_after_seek(const std::vector<uint8_t>& bytes, uint32_t frame, std::string* error = nullptr) {
  MemorySource source(bytes.data(), bytes.size());
  SequenceDecoder decoder(source);
  std::vector<float> xyz;
  if (!decoder.seek(frame) || decoder.next_frame(xyz) != SequenceDecoder::Status::kFrame) xyz.clear();
  if (error) *error = decoder.error();
  return xyz;
}

}  // namespace

TEST_CASE("seek reads the seek index: a damaged chunk in an earlier GOP does not stop it", "[seek]") {
  const std::vector<uint8_t> bytes = three_gops();
  const auto frames = test::decoded_frames(bytes);
  REQUIRE(frames.size() == 9);
  // Damage the first GOP's INTG in place (its CRC no longer matches). A walk over the chunk
  // headers reads it and stops; the index leads past it.
  std::vector<uint8_t> damaged = bytes;
  size_t intf_offset = 0;
  int intf_seen = 0;
  test::rewrite_chunks(bytes, [&](size_t, format::Chunk& chunk) {
    if (chunk.type == format::kIntermediateGopChunk && ++intf_seen == 1) intf_offset = chunk.offset;
    return true;
  });
  REQUIRE(intf_offset > 0);
  damaged[intf_offset + 12] ^= 0x40;
  for (uint32_t target : {8u, 6u, 7u}) REQUIRE(frame_after_seek(damaged, target) == frames[target]);

  // Without the index the same seek walks the chunks and meets the damage.
  std::vector<uint8_t> no_index = test::rewrite_chunks(bytes, [](size_t, format::Chunk& chunk) {
    return chunk.type != format::kSeekIndexChunk;
  });
  no_index[intf_offset + 12] ^= 0x40;  // the index was at the end: the chunks before it keep their offsets
  std::string error;
  REQUIRE(frame_after_seek(no_index, 8, &error).empty());
  REQUIRE(error.find("CRC") != std::string::npos);
}

TEST_CASE("seek falls back to walking the chunks when the seek index is missing or wrong", "[seek]") {
  const std::vector<uint8_t> bytes = three_gops();
  const auto frames = test::decoded_frames(bytes);
  std::vector<uint8_t> no_index = test::rewrite_chunks(bytes, [](size_t, format::Chunk& chunk) {
    return chunk.type != format::kSeekIndexChunk;
  });
  // An index whose entries point at the wrong chunks (a CRC made to match, as an attacker would).
  std::vector<uint8_t> wrong_index = test::rewrite_chunks(bytes, [](size_t, format::Chunk& chunk) {
    if (chunk.type == format::kSeekIndexChunk) {
      std::vector<format::SeekEntry> entries;
      std::string error;
      REQUIRE(format::parse_seek_index(chunk.payload, 9, entries, error));
      REQUIRE(entries.size() == 3);
      for (auto& e : entries) e.offset += 1;
      chunk.payload = format::serialize_seek_index(entries);
    }
    return true;
  });
  // An index naming the second GOP's key frame as frame 4 instead of 3.
  std::vector<uint8_t> wrong_frames = test::rewrite_chunks(bytes, [](size_t, format::Chunk& chunk) {
    if (chunk.type == format::kSeekIndexChunk) {
      std::vector<format::SeekEntry> entries;
      std::string error;
      REQUIRE(format::parse_seek_index(chunk.payload, 9, entries, error));
      entries[1].frame_index = 4;
      chunk.payload = format::serialize_seek_index(entries);
    }
    return true;
  });
  for (const auto* file : {&no_index, &wrong_index, &wrong_frames})
    for (uint32_t target : {8u, 0u, 4u, 3u, 5u}) {
      INFO("target " << target);
      REQUIRE(frame_after_seek(*file, target) == frames[target]);
    }
}

TEST_CASE("find_seek_index reads only a sound index right before FEND", "[seek][format]") {
  const std::vector<uint8_t> bytes = three_gops();
  std::vector<format::SeekEntry> entries;
  MemorySource source(bytes.data(), bytes.size());
  REQUIRE(format::find_seek_index(source, bytes.size(), 9, 12, entries));
  REQUIRE(entries.size() == 3);
  REQUIRE(entries[0].frame_index == 0);
  REQUIRE(entries[2].frame_index == 6);
  // A changed byte in the index, or a file cut before FEND: no index.
  std::vector<uint8_t> damaged = bytes;
  damaged[bytes.size() - 16 - 5] ^= 1;
  MemorySource damaged_source(damaged.data(), damaged.size());
  REQUIRE_FALSE(format::find_seek_index(damaged_source, damaged.size(), 9, 12, entries));
  REQUIRE(entries.empty());
  MemorySource cut(bytes.data(), bytes.size() - 1);
  REQUIRE_FALSE(format::find_seek_index(cut, bytes.size() - 1, 9, 12, entries));
}
