// CONK (spec §3.2b): files whose faces come from their first key frame. The rest of the suite
// decodes such files everywhere (they are the default); these are the cases that must fail.
#include <catch2/catch.hpp>

#include "app_common.h"
#include "bitstream/byte_source.h"
#include "chunk_edit.h"
#include "codec/common/key_frame_decoding.h"
#include "codec/decoder/sequence_decoder.h"
#include "codec/encoder/sequence_encoder.h"
#include "format/connectivity_chunk.h"
#include "mesh_file.h"
#include "test_files.h"

using namespace ltmc;

namespace {

std::vector<uint8_t> encode_sample(bool keep_face_order) {
  EncoderOptions options;
  options.gop_length = 2;
  options.clusters = 8;
  options.keep_face_order = keep_face_order;
  return test::encode_sample(options, 3);
}

}  // namespace

TEST_CASE("the sample's faces come from its first key frame: same triangles, one small chunk", "[conk]") {
  std::vector<uint8_t> from_key = encode_sample(false), ordered = encode_sample(true);
  app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  test::DecodeOutcome a = test::decode_whole(from_key), b = test::decode_whole(ordered);
  REQUIRE(a.error.empty());
  REQUIRE(b.error.empty());
  REQUIRE(b.faces == sequence.faces);        // CONN: the input's order
  REQUIRE(a.faces != sequence.faces);        // CONK: Draco's
  REQUIRE(same_triangles(a.faces, sequence.faces));
  REQUIRE(from_key.size() + 10000 < ordered.size());  // the face list (about 13 KB) is gone
}

TEST_CASE("CONK: a damaged chunk or one not followed by a key frame is rejected", "[conk]") {
  const std::vector<uint8_t> bytes = encode_sample(false);
  // Chunks: SEQH CONK KEYF INTF KEYF sidx FEND.
  SECTION("the key frame dropped") {
    test::DecodeOutcome o = test::decode_whole(test::rewrite_chunks(bytes, [](size_t index, format::Chunk&) { return index != 2; }));
    REQUIRE(o.error.find("the faces come from the first key frame, but the third chunk is not one") !=
            std::string::npos);
    REQUIRE(o.frames == 0);
  }
  SECTION("reserved flags") {
    test::DecodeOutcome o = test::decode_whole(test::rewrite_chunks(bytes, [](size_t index, format::Chunk& chunk) {
      if (index == 1) chunk.payload[0] = 1;
      return true;
    }));
    REQUIRE(o.error.find("connectivity from the key frame: unknown flags") != std::string::npos);
  }
  SECTION("a listed point past 3F, or naming a vertex past V") {
    for (std::vector<uint32_t> pairs : {std::vector<uint32_t>{3 * 5804, 0}, std::vector<uint32_t>{0, 2904}}) {
      test::DecodeOutcome o = test::decode_whole(test::rewrite_chunks(bytes, [&](size_t index, format::Chunk& chunk) {
        if (index == 1) chunk.payload = format::serialize_key_frame_connectivity(pairs);
        return true;
      }));
      REQUIRE(o.error.find("a point vertex is out of range") != std::string::npos);
    }
  }
  SECTION("a listed point past the Draco mesh's points") {
    test::DecodeOutcome o = test::decode_whole(test::rewrite_chunks(bytes, [](size_t index, format::Chunk& chunk) {
      if (index == 1) chunk.payload = format::serialize_key_frame_connectivity({3 * 5804 - 1, 0});
      return true;
    }));
    REQUIRE(o.error.find("a listed point lies past the Draco mesh") != std::string::npos);
  }
  SECTION("a second connectivity chunk") {
    test::DecodeOutcome o = test::decode_whole(test::rewrite_chunks(bytes, [&](size_t index, format::Chunk& chunk) {
      if (index == 3) chunk.type = format::kKeyFrameConnectivityChunk, chunk.payload = {0, 0};
      return true;
    }));
    REQUIRE(o.error.find("the chunk appears a second time") != std::string::npos);
    REQUIRE(o.frames == 1);
  }
}

TEST_CASE("CONK in push mode: open() waits for the key frame, then frame 0 is the first returned", "[conk]") {
  const std::vector<uint8_t> bytes = encode_sample(false);
  MemorySource pull_source(bytes.data(), bytes.size());
  SequenceDecoder pull(pull_source);
  std::vector<float> first;
  REQUIRE(pull.next_frame(first) == SequenceDecoder::Status::kFrame);

  SequenceDecoder push;
  size_t fed = 0;
  while (!push.open()) {
    REQUIRE(push.error().empty());
    REQUIRE(fed < bytes.size());
    const size_t piece = std::min<size_t>(1000, bytes.size() - fed);
    push.push(bytes.data() + fed, piece);
    fed += piece;
  }
  // The whole first key frame (the third chunk) had to arrive.
  size_t key_frame_end = 0;
  test::rewrite_chunks(bytes, [&](size_t index, format::Chunk& chunk) {
    if (index == 2) key_frame_end = chunk.offset + format::kChunkOverhead + chunk.payload.size();
    return true;
  });
  REQUIRE(key_frame_end > 0);
  REQUIRE(fed >= key_frame_end);
  REQUIRE(fed < key_frame_end + 1000);
  REQUIRE(push.frames_decoded() == 0);
  REQUIRE(push.faces() == pull.faces());
  std::vector<float> xyz;
  REQUIRE(push.next_frame(xyz) == SequenceDecoder::Status::kFrame);
  REQUIRE(xyz == first);
  REQUIRE(push.frames_decoded() == 1);
}
