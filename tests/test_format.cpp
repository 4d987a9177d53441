#include <catch2/catch.hpp>
#include <cstdint>

#include "bitstream/byte_source.h"
#include "bitstream/byte_writer.h"
#include "bitstream/zstd_block.h"
#include "format/chunk_reader.h"
#include "format/connectivity_chunk.h"
#include "format/container.h"
#include "format/intermediate_frame_chunk.h"
#include "format/key_frame_chunk.h"
#include "format/sequence_header.h"
#include "small_header.h"

using namespace ltmc;
using namespace ltmc::format;

using test::small_header;

TEST_CASE("sequence header round trips and rejects counts over the limits", "[format]") {
  SequenceHeader h = small_header(), back;
  std::string error;
  REQUIRE(parse(serialize(h), DecodeLimits{}, back, error));
  REQUIRE(back.vertex_count == 5);
  REQUIRE(back.max_clusters == 300);
  REQUIRE(back.anchor_step == 1e-4);
  DecodeLimits tight;
  tight.max_vertices = 4;
  REQUIRE_FALSE(parse(serialize(h), tight, back, error));
  std::vector<uint8_t> cut = serialize(h);
  cut.pop_back();
  REQUIRE_FALSE(parse(cut, DecodeLimits{}, back, error));
}

TEST_CASE("connectivity round trips and rejects indices past the vertices", "[format]") {
  std::vector<uint32_t> faces = {0, 1, 2, 2, 1, 3, 4, 3, 1}, back;
  std::string error;
  REQUIRE(parse_connectivity(serialize_connectivity(faces), 5, 3, back, error));
  REQUIRE(back == faces);
  REQUIRE_FALSE(parse_connectivity(serialize_connectivity(faces), 4, 3, back, error));
  REQUIRE_FALSE(parse_connectivity(serialize_connectivity(faces), 5, 2, back, error));
}

TEST_CASE("R12: connectivity deltas at the ends of int64 are refused, not added (no signed overflow)", "[format]") {
  const int64_t extremes[] = {INT64_MAX, INT64_MIN, INT64_MAX - 1, INT64_MIN + 1};
  for (int64_t first : extremes)
    for (int64_t second : extremes) {
      ByteWriter w;
      w.svarint(first);
      w.svarint(second);
      w.svarint(1);
      std::vector<uint32_t> back;
      std::string error;
      REQUIRE_FALSE(parse_connectivity(zstd_compress_block(w.data(), 3), 9, 1, back, error));
      REQUIRE(error.find("names a vertex past the 9 vertices") != std::string::npos);
    }
  // A face whose first corner is valid but whose next delta would overflow it.
  ByteWriter w;
  w.svarint(8);
  w.svarint(INT64_MAX);
  w.svarint(0);
  std::vector<uint32_t> back;
  std::string error;
  REQUIRE_FALSE(parse_connectivity(zstd_compress_block(w.data(), 3), 9, 1, back, error));
}

TEST_CASE("key frame chunk round trips its fields", "[format]") {
  KeyFrameChunk key, back;
  key.frame_index = 2;
  key.draco_mesh = {1, 2, 3, 4};
  key.vertex_map = {1, 2, 0, 3, 4};
  key.loose_positions = {0.5f, 1.5f, 2.5f};
  key.skipped_faces = {1};
  key.anchors = {0, 3, 4};
  std::string error;
  REQUIRE(parse(serialize(key), small_header(), DecodeLimits{}, back, error));
  REQUIRE(back.frame_index == 2);
  REQUIRE(back.draco_mesh == key.draco_mesh);
  REQUIRE(back.vertex_map == key.vertex_map);
  REQUIRE(back.loose_positions == key.loose_positions);
  REQUIRE(back.skipped_faces == key.skipped_faces);
  REQUIRE(back.anchors == key.anchors);
}

TEST_CASE("key frame chunk rejects an anchor past the vertices and trailing bytes", "[format]") {
  KeyFrameChunk key, back;
  key.vertex_map = {1, 2, 3, 4, 5};
  key.anchors = {0, 5};
  std::string error;
  REQUIRE_FALSE(parse(serialize(key), small_header(), DecodeLimits{}, back, error));
  key.anchors = {0};
  std::vector<uint8_t> bytes = serialize(key);
  bytes.push_back(0);
  REQUIRE_FALSE(parse(bytes, small_header(), DecodeLimits{}, back, error));
}

TEST_CASE("key frame chunk round trips residual mode coefficients (1.2) and checks their fields", "[format]") {
  KeyFrameChunk key, back;
  key.frame_index = 1;
  key.vertex_map = {1, 2, 3, 4, 5};
  key.anchors = {0};
  key.modes.mode_count = 2;
  key.modes.coefficient_step_shift = -3;
  key.modes.mode_step_log2 = 12;
  key.modes.mode_frames = 2;
  key.modes.mode_value_residuals = {10, -20, 30, 0, 0, -4096, 1, 1, 1, 2, 2, 2};  // 2 frames × 2 modes × xyz
  key.modes.coefficient_residuals = {1, -1, 0, 7, -300000, 2, 0, 0, 5, 4};      // 2 modes × 5 vertices
  std::string error;
  std::vector<uint8_t> bytes = serialize(key);
  REQUIRE(bytes[4] == 7);  // has_vertex_map | has_residual_modes | vertex map as deltas (1.4)
  REQUIRE(parse(bytes, small_header(), DecodeLimits{}, back, error));
  REQUIRE(back.modes.mode_count == 2);
  REQUIRE(back.modes.coefficient_step_shift == -3);
  REQUIRE(back.modes.mode_step_log2 == 12);
  REQUIRE(back.modes.mode_frames == 2);
  REQUIRE(back.modes.mode_value_residuals == key.modes.mode_value_residuals);
  REQUIRE(back.modes.coefficient_residuals == key.modes.coefficient_residuals);
  REQUIRE(back.anchors == key.anchors);
  // Without modes the flag bit stays clear and the fields are absent.
  KeyFrameChunk plain = key;
  plain.modes.mode_count = 0;
  plain.modes.coefficient_residuals.clear();
  plain.modes.mode_value_residuals.clear();
  REQUIRE(serialize(plain)[4] == 5);  // has_vertex_map | vertex map as deltas
  REQUIRE(parse(serialize(plain), small_header(), DecodeLimits{}, back, error));
  REQUIRE(back.modes.mode_count == 0);
  REQUIRE(back.modes.coefficient_residuals.empty());
  // One coefficient short, too many modes, a zero mode step: each is rejected.
  KeyFrameChunk bad = key;
  bad.modes.coefficient_residuals.pop_back();
  REQUIRE_FALSE(parse(serialize(bad), small_header(), DecodeLimits{}, back, error));
  REQUIRE(error.find("coefficient block") != std::string::npos);
  bad = key;
  bad.modes.mode_count = kMaxResidualModes + 1;
  bad.modes.coefficient_residuals.assign(5 * bad.modes.mode_count, 0);
  REQUIRE_FALSE(parse(serialize(bad), small_header(), DecodeLimits{}, back, error));
  bad = key;
  bad.modes.mode_value_residuals.push_back(0);
  REQUIRE_FALSE(parse(serialize(bad), small_header(), DecodeLimits{}, back, error));
  REQUIRE(error.find("mode value block") != std::string::npos);
  // The modes may not cover frames past the sequence's end (small_header has 4 frames; this key frame is frame 1).
  bad = key;
  bad.modes.mode_frames = 3;
  bad.modes.mode_value_residuals.assign(3 * 2 * 3, 0);
  REQUIRE_FALSE(parse(serialize(bad), small_header(), DecodeLimits{}, back, error));
  bad = key;
  bad.modes.mode_step_log2 = 0;
  REQUIRE_FALSE(parse(serialize(bad), small_header(), DecodeLimits{}, back, error));
  // The modes' numbers count against the decoder's memory limit, before their blocks are read.
  DecodeLimits tight;
  const SequenceHeader h = small_header();
  const uint64_t numbers = 5 * 2 + 2 * 2 * 3;  // coefficients and mode values
  tight.max_memory_bytes = estimated_decoder_memory(h.vertex_count, h.face_count, h.max_clusters) +
                           numbers * kBytesPerModeNumber;
  REQUIRE(parse(bytes, h, tight, back, error));
  tight.max_memory_bytes -= 1;
  REQUIRE_FALSE(parse(bytes, h, tight, back, error));
  REQUIRE(error.find("its residual modes would need") != std::string::npos);
  // Reserved flag bits above bit 2 stay rejected.
  bytes[4] |= 8;
  REQUIRE_FALSE(parse(bytes, small_header(), DecodeLimits{}, back, error));
}

TEST_CASE("intermediate frame chunk round trips labels with two-byte values", "[format]") {
  IntermediateFrameChunk frame, back;
  frame.frame_index = 1;
  frame.has_label_changes = true;
  frame.changed_faces = {0, 2};
  frame.new_labels = {299, 7};
  frame.cluster_count = 300;
  frame.matrix_residuals.assign(300 * 9, -3);
  frame.anchor_residuals = {1, -2, 3, 4, -5, 6};
  std::string error;
  REQUIRE(parse(serialize(frame, 3), small_header(), 2, back, error));
  REQUIRE(back.changed_faces == frame.changed_faces);
  REQUIRE(back.new_labels == frame.new_labels);
  REQUIRE(back.matrix_residuals == frame.matrix_residuals);
  REQUIRE(back.anchor_residuals == frame.anchor_residuals);
  // The anchor count comes from the key frame: a different one cannot parse.
  REQUIRE_FALSE(parse(serialize(frame, 3), small_header(), 3, back, error));
}

TEST_CASE("intermediate frame anchors round trip as 1.0 plain svarints and as a 1.1 zstd block", "[format]") {
  IntermediateFrameChunk frame, back;
  frame.frame_index = 1;
  frame.cluster_count = 2;
  frame.matrix_residuals.assign(2 * 9, 1);
  frame.anchor_residuals = {1, -2, 300000, 4, -5, 6};
  std::string error;
  for (bool compressed : {false, true}) {
    frame.anchors_compressed = compressed;
    std::vector<uint8_t> bytes = serialize(frame, 3);
    REQUIRE(bytes[4] == (compressed ? 2 : 0));  // the flags byte after the frame index
    REQUIRE(parse(bytes, small_header(), 2, back, error));
    REQUIRE(back.anchors_compressed == compressed);
    REQUIRE(back.anchor_residuals == frame.anchor_residuals);
  }
  // A 1.1 block with one value too few or too many is rejected.
  frame.anchors_compressed = true;
  frame.anchor_residuals.pop_back();
  REQUIRE_FALSE(parse(serialize(frame, 3), small_header(), 2, back, error));
  frame.anchor_residuals.insert(frame.anchor_residuals.end(), {7, 8});
  REQUIRE_FALSE(parse(serialize(frame, 3), small_header(), 2, back, error));
  REQUIRE(error.find("anchor block") != std::string::npos);
  // Reserved flag bits stay rejected.
  frame.anchor_residuals.pop_back();
  std::vector<uint8_t> bytes = serialize(frame, 3);
  bytes[4] |= 4;
  REQUIRE_FALSE(parse(bytes, small_header(), 2, back, error));
}

TEST_CASE("chunk reader verifies the CRC and names the damaged chunk", "[format]") {
  ByteWriter w;
  write_file_header(w, kVersionMinor);
  write_chunk(w, kSequenceHeaderChunk, serialize(small_header()));
  std::vector<uint8_t> bytes = w.take();
  {
    MemorySource source(bytes.data(), bytes.size());
    ChunkReader reader(source, 1 << 20);
    Chunk chunk;
    REQUIRE(reader.read_file_header());
    REQUIRE(reader.next(chunk));
    REQUIRE(chunk.type == kSequenceHeaderChunk);
    REQUIRE_FALSE(reader.next(chunk));  // clean end
    REQUIRE(reader.error().empty());
  }
  bytes[kFileHeaderSize + 10] ^= 0x40;
  MemorySource source(bytes.data(), bytes.size());
  ChunkReader reader(source, 1 << 20);
  Chunk chunk;
  REQUIRE(reader.read_file_header());
  REQUIRE_FALSE(reader.next(chunk));
  REQUIRE(reader.error().find("SEQH") != std::string::npos);
  REQUIRE(reader.error().find("CRC") != std::string::npos);
}

TEST_CASE("chunk reader rejects a wrong magic, a newer major version and an oversized length", "[format]") {
  ByteWriter w;
  write_file_header(w, kVersionMinor);
  std::vector<uint8_t> header = w.take();
  {
    std::vector<uint8_t> bad = header;
    bad[1] = 'X';
    MemorySource source(bad.data(), bad.size());
    ChunkReader reader(source, 1 << 20);
    REQUIRE_FALSE(reader.read_file_header());
  }
  {
    std::vector<uint8_t> newer = header;
    newer[8] = 2;
    MemorySource source(newer.data(), newer.size());
    ChunkReader reader(source, 1 << 20);
    REQUIRE_FALSE(reader.read_file_header());
    REQUIRE(reader.error().find("version 2") != std::string::npos);
  }
  ByteWriter big;
  big.bytes(header);
  big.u32(kKeyFrameChunk);
  big.u32(0xFFFFFFF0u);
  std::vector<uint8_t> bytes = big.take();
  MemorySource source(bytes.data(), bytes.size());
  ChunkReader reader(source, 1 << 20);
  Chunk chunk;
  REQUIRE(reader.read_file_header());
  REQUIRE_FALSE(reader.next(chunk));
  REQUIRE(reader.error().find("limit") != std::string::npos);
}

TEST_CASE("a vertex map round trips as deltas (1.4) and as plain entries, and bad deltas are refused", "[format]") {
  KeyFrameChunk key, back;
  key.frame_index = 1;
  key.vertex_map = {3, 4, 5, 1, 0};  // the last vertex loose
  key.loose_positions = {0.5f, 0.5f, 0.5f};
  key.anchors = {0};
  std::string error;
  for (bool deltas : {true, false}) {
    key.vertex_map_as_deltas = deltas;
    const std::vector<uint8_t> bytes = serialize(key);
    REQUIRE(bytes[4] == (deltas ? 5 : 1));
    REQUIRE(parse(bytes, small_header(), DecodeLimits{}, back, error));
    CHECK(back.vertex_map == key.vertex_map);
    CHECK(back.vertex_map_as_deltas == deltas);
  }
  // An entry that the deltas carry past the vertex limit is refused at the map.
  DecodeLimits limits;
  limits.max_vertices = 1000;
  key.vertex_map_as_deltas = true;
  REQUIRE(parse(serialize(key), small_header(), limits, back, error));
  key.vertex_map = {3, 4, 5, 1, 1001};
  REQUIRE_FALSE(parse(serialize(key), small_header(), limits, back, error));
  CHECK(error.find("vertex map entry out of range") != std::string::npos);
  // Flag bit 2 without a vertex map.
  key.has_vertex_map = false;
  std::vector<uint8_t> without = serialize(key);
  without[4] |= 4;
  REQUIRE_FALSE(parse(without, small_header(), limits, back, error));
}

// Format 1.6, flag bit 4: the map as symbols and escapes, which the format layer carries as they
// are (forming the map takes the Draco faces: test_codec).
KeyFrameChunk key_frame_with_neighbour_code() {
  KeyFrameChunk key;
  key.frame_index = 1;
  key.vertex_map_by_neighbours = true;
  key.vertex_map_code.symbols = {0, 1, 3, 0, 2};
  key.vertex_map_code.escapes = {3, -4};
  key.loose_positions = {0.5f, 0.5f, 0.5f};
  key.anchors = {0};
  return key;
}

TEST_CASE("a vertex map by neighbours (1.6) round trips its symbols and escapes, flag bit 4", "[format]") {
  const KeyFrameChunk key = key_frame_with_neighbour_code();
  const std::vector<uint8_t> bytes = serialize(key);
  REQUIRE(bytes[4] == (1 | kVertexMapNeighboursFlag));
  KeyFrameChunk back;
  std::string error;
  REQUIRE(parse(bytes, small_header(), DecodeLimits{}, back, error));
  CHECK(back.has_vertex_map);
  CHECK(back.vertex_map_by_neighbours);
  CHECK_FALSE(back.vertex_map_as_deltas);
  CHECK(back.vertex_map.empty());  // formed by the codec, with the Draco faces
  CHECK(back.vertex_map_code.symbols == key.vertex_map_code.symbols);
  CHECK(back.vertex_map_code.escapes == key.vertex_map_code.escapes);
  CHECK(vertex_map_bytes(key, true) < bytes.size());
}

TEST_CASE("R13: a vertex map by neighbours without a map, with deltas, or with the wrong counts is refused",
          "[format]") {
  KeyFrameChunk back;
  std::string error;
  {
    std::vector<uint8_t> bytes = serialize(key_frame_with_neighbour_code());
    bytes[4] &= uint8_t(~1);  // bit 4 without has_vertex_map
    REQUIRE_FALSE(parse(bytes, small_header(), DecodeLimits{}, back, error));
    CHECK(error.find("without a vertex map") != std::string::npos);
    bytes[4] |= 1 | 4;  // bit 4 with vertex_map_deltas
    REQUIRE_FALSE(parse(bytes, small_header(), DecodeLimits{}, back, error));
    CHECK(error.find("both by neighbours and as deltas") != std::string::npos);
  }
  {
    KeyFrameChunk key = key_frame_with_neighbour_code();
    key.vertex_map_code.symbols.push_back(1);  // V + 1 symbols
    REQUIRE_FALSE(parse(serialize(key), small_header(), DecodeLimits{}, back, error));
    CHECK(error.find("vertex map symbols have the wrong length") != std::string::npos);
    key.vertex_map_code.symbols.resize(4);  // V − 1
    REQUIRE_FALSE(parse(serialize(key), small_header(), DecodeLimits{}, back, error));
    CHECK(error.find("vertex map symbols have the wrong length") != std::string::npos);
  }
  for (size_t escapes : {1, 3}) {  // one per zero symbol, which are 2
    KeyFrameChunk key = key_frame_with_neighbour_code();
    key.vertex_map_code.escapes.resize(escapes, 1);
    REQUIRE_FALSE(parse(serialize(key), small_header(), DecodeLimits{}, back, error));
    CHECK(error.find("escape") != std::string::npos);
  }
  {
    // A symbol beyond 32 bits.
    KeyFrameChunk key = key_frame_with_neighbour_code();
    ByteWriter symbols;
    for (uint64_t s : {uint64_t(0), uint64_t(1) << 32, uint64_t(3), uint64_t(0), uint64_t(2)}) symbols.varint(s);
    ByteWriter w;
    w.u32(key.frame_index);
    w.u8(1 | kVertexMapNeighboursFlag);
    w.varint(0);  // no Draco mesh: the format layer does not read it
    const std::vector<uint8_t> block = zstd_compress_block(symbols.data(), 19);
    w.varint(block.size());
    w.bytes(block);
    REQUIRE_FALSE(parse(w.take(), small_header(), DecodeLimits{}, back, error));
    CHECK(error.find("vertex map symbol out of range") != std::string::npos);
  }
}

TEST_CASE("R3: KEYF flag bit 7 stays reserved in 1.7", "[format]") {
  KeyFrameChunk back;
  std::string error;
  for (int bit : {7}) {
    std::vector<uint8_t> bytes = serialize(key_frame_with_neighbour_code());
    bytes[4] |= uint8_t(1u << bit);
    REQUIRE_FALSE(parse(bytes, small_header(), DecodeLimits{}, back, error));
    CHECK(error.find("unknown flags") != std::string::npos);
  }
}
