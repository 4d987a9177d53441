// format::join_sequences: pieces encoded apart (ltmc-enc --frames) joined into one file.
#include <catch2/catch.hpp>
#include <functional>

#include "app_common.h"
#include "bitstream/byte_source.h"
#include "bitstream/byte_writer.h"
#include "chunk_edit.h"
#include "codec/common/key_frame_decoding.h"
#include "codec/decoder/sequence_decoder.h"
#include "codec/encoder/sequence_encoder.h"
#include "format/chunk_reader.h"
#include "format/connectivity_chunk.h"
#include "format/container.h"
#include "format/seek_index_chunk.h"
#include "format/sequence_header.h"
#include "format/sequence_join.h"

using namespace ltmc;

namespace {

constexpr uint32_t kSplit = 8, kFrames = 13;  // pieces 0..7 and 8..12; GOP 3: key frames 0 3 6 | 8 11

// Frames first..last of the bundled sample, encoded as a piece: the whole sequence's anchor step
// unless `own_anchor_step`, as ltmc-enc --frames does. The faces come from the first key frame
// (CONK) unless `keep_face_order` (CONN, the input's order).
std::vector<uint8_t> encode_piece(uint32_t first, uint32_t last, bool own_anchor_step = false,
                                  bool keep_face_order = false) {
  static app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  FrameSource whole = app::mesh_frame_source(sequence);
  EncoderOptions options;
  options.gop_length = 3;
  options.clusters = 8;
  options.kmeans_iterations = 5;
  options.keep_face_order = keep_face_order;
  std::vector<double> frame0;
  std::string error;
  REQUIRE(whole(0, frame0, error));
  if (!own_anchor_step) options.anchor_step = default_anchor_step(frame0, options.anchor_step_log2);
  FrameSource piece = [&](uint32_t t, std::vector<double>& xyz, std::string& e) { return whole(first + t, xyz, e); };
  std::vector<uint8_t> bytes;
  PartSizes sizes;
  bool ok =
      encode_sequence(options, sequence.faces, sequence.vertex_count, last - first + 1, piece, bytes, sizes, error);
  INFO(error);
  REQUIRE(ok);
  return bytes;
}

// The two pieces, encoded once for all the tests here.
const std::vector<uint8_t>& piece_a() {
  static std::vector<uint8_t> bytes = encode_piece(0, kSplit - 1);
  return bytes;
}
const std::vector<uint8_t>& piece_b() {
  static std::vector<uint8_t> bytes = encode_piece(kSplit, kFrames - 1);
  return bytes;
}

bool join(const std::vector<std::vector<uint8_t>>& files, std::vector<uint8_t>& out, format::JoinSummary& summary,
          std::string& error) {
  std::vector<format::JoinPiece> pieces;
  const char* names[] = {"a.ltmc", "b.ltmc", "c.ltmc"};
  for (size_t i = 0; i < files.size(); ++i) pieces.push_back({names[i], files[i].data(), files[i].size()});
  return format::join_sequences(pieces, out, summary, error, {key_frame_chunk_faces, key_frame_vertex_map});
}

// Every frame of a file, decoded front to back; the decoder must end cleanly.
std::vector<std::vector<float>> decode_all(const std::vector<uint8_t>& bytes) {
  MemorySource source(bytes.data(), bytes.size());
  SequenceDecoder decoder(source);
  std::vector<std::vector<float>> frames;
  std::vector<float> xyz;
  SequenceDecoder::Status status;
  while ((status = decoder.next_frame(xyz)) == SequenceDecoder::Status::kFrame) frames.push_back(xyz);
  INFO(decoder.error());
  REQUIRE(status == SequenceDecoder::Status::kEnd);
  return frames;
}

// The file rebuilt chunk by chunk, each payload passed through `edit` (which may change it), with
// valid CRCs: what a file of another mesh or a differently encoded piece looks like.
std::vector<uint8_t> rewrite_chunks(const std::vector<uint8_t>& bytes,
                                    const std::function<void(uint32_t type, std::vector<uint8_t>&)>& edit) {
  return test::rewrite_chunks(bytes, [&](size_t, format::Chunk& chunk) {
    edit(chunk.type, chunk.payload);
    return true;
  });
}

}  // namespace

TEST_CASE("joined pieces decode exactly like the pieces decoded one after another", "[join]") {
  std::vector<uint8_t> joined;
  format::JoinSummary summary;
  std::string error;
  REQUIRE(join({piece_a(), piece_b()}, joined, summary, error));
  REQUIRE(summary.frame_count == kFrames);
  REQUIRE(summary.key_frames == 5);

  std::vector<std::vector<float>> expected = decode_all(piece_a()), tail = decode_all(piece_b());
  expected.insert(expected.end(), tail.begin(), tail.end());
  std::vector<std::vector<float>> frames = decode_all(joined);
  REQUIRE(frames.size() == kFrames);
  for (uint32_t t = 0; t < kFrames; ++t) {
    INFO("frame " << t);
    REQUIRE(frames[t] == expected[t]);  // bit for bit
  }
}

TEST_CASE("a joined file's seek index lists every key frame, the joins included, and seeking agrees", "[join]") {
  std::vector<uint8_t> joined;
  format::JoinSummary summary;
  std::string error;
  REQUIRE(join({piece_a(), piece_b()}, joined, summary, error));
  MemorySource source(joined.data(), joined.size());
  format::ChunkReader reader(source, 1u << 30);
  REQUIRE(reader.read_file_header());
  format::Chunk chunk;
  std::vector<format::SeekEntry> entries;
  std::vector<uint64_t> key_frame_offsets;
  while (reader.next(chunk)) {
    if (chunk.type == format::kKeyFrameChunk) key_frame_offsets.push_back(chunk.offset);
    if (chunk.type == format::kSeekIndexChunk)
      REQUIRE(format::parse_seek_index(chunk.payload, kFrames, entries, error));
  }
  REQUIRE(reader.error().empty());
  std::vector<uint32_t> key_frames;
  for (size_t i = 0; i < entries.size(); ++i) {
    key_frames.push_back(entries[i].frame_index);
    REQUIRE(entries[i].offset == key_frame_offsets.at(i));
  }
  REQUIRE(key_frames == std::vector<uint32_t>{0, 3, 6, 8, 11});

  std::vector<std::vector<float>> frames = decode_all(joined);
  for (uint32_t target : {8u, 7u, 6u, 11u, 2u}) {
    MemorySource seekable(joined.data(), joined.size());
    SequenceDecoder decoder(seekable);
    REQUIRE(decoder.seek(target));
    std::vector<float> xyz;
    REQUIRE(decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame);
    INFO("seek to frame " << target);
    REQUIRE(xyz == frames[target]);
  }
}

TEST_CASE("a piece's vertex map equal to the one in force is left out of the joined file", "[join]") {
  std::vector<uint8_t> joined;
  format::JoinSummary summary;
  std::string error;
  REQUIRE(join({piece_a(), piece_b()}, joined, summary, error));
  // Draco's point order follows the connectivity, so piece b's map repeats piece a's.
  REQUIRE(summary.vertex_maps_left_out == 1);
  REQUIRE(joined.size() < piece_a().size() + piece_b().size());
}

TEST_CASE("joining three pieces, one of them a single frame, renumbers every frame", "[join]") {
  std::vector<uint8_t> first = encode_piece(0, 0), joined;
  format::JoinSummary summary;
  std::string error;
  REQUIRE(join({first, piece_a(), piece_b()}, joined, summary, error));
  REQUIRE(summary.frame_count == 1 + kFrames);
  std::vector<std::vector<float>> frames = decode_all(joined), a = decode_all(piece_a());
  REQUIRE(frames.size() == 1 + kFrames);
  REQUIRE(frames[0] == decode_all(first)[0]);
  REQUIRE(frames[1 + 4] == a[4]);
}

// Joined pieces decode to their frames one after another (each piece's frames as its own file's).
void require_frames_of_pieces(const std::vector<uint8_t>& joined, const std::vector<std::vector<uint8_t>>& pieces) {
  std::vector<std::vector<float>> expected;
  for (const std::vector<uint8_t>& piece : pieces)
    for (std::vector<float>& frame : decode_all(piece)) expected.push_back(std::move(frame));
  REQUIRE(decode_all(joined) == expected);
}

TEST_CASE("join: a piece with its own anchor step starts a segment (format 1.8)", "[join]") {
  std::vector<uint8_t> own = encode_piece(kSplit, kFrames - 1, true), joined;
  format::JoinSummary summary;
  std::string error;
  REQUIRE(join({piece_a(), own}, joined, summary, error));
  CHECK(summary.segments == 2);
  require_frames_of_pieces(joined, {piece_a(), own});
}

TEST_CASE("join: a piece of another mesh starts a segment (format 1.8)", "[join]") {
  std::vector<uint8_t> joined;
  format::JoinSummary summary;
  std::string error;
  SECTION("faces in another order (the input's, CONN, after a.ltmc's from its key frame, CONK)") {
    std::vector<uint8_t> other = encode_piece(kSplit, kFrames - 1, false, true);
    REQUIRE(join({piece_a(), other}, joined, summary, error));
    CHECK(summary.segments == 2);
    require_frames_of_pieces(joined, {piece_a(), other});
  }
  SECTION("other faces") {
    std::vector<uint8_t> first = encode_piece(0, kSplit - 1, false, true);
    std::vector<uint8_t> other = rewrite_chunks(encode_piece(kSplit, kFrames - 1, false, true), [](uint32_t type, std::vector<uint8_t>& payload) {
      if (type != format::kConnectivityChunk) return;
      std::vector<uint32_t> faces;
      std::string e;
      REQUIRE(format::parse_connectivity(payload, 2904, 5804, faces, e));
      std::swap(faces[0], faces[1]);  // the first face turned over
      payload = format::serialize_connectivity(faces);
    });
    REQUIRE(join({first, other, first}, joined, summary, error));
    CHECK(summary.segments == 3);
    require_frames_of_pieces(joined, {first, other, first});
  }
  SECTION("more clusters: the joined file takes the larger bound") {
    std::vector<uint8_t> other = rewrite_chunks(piece_b(), [](uint32_t type, std::vector<uint8_t>& payload) {
      if (type != format::kSequenceHeaderChunk) return;
      format::SequenceHeader header;
      std::string e;
      REQUIRE(format::parse(payload, {}, header, e));
      header.max_clusters += 1;
      payload = format::serialize(header);
    });
    REQUIRE(join({piece_a(), other}, joined, summary, error));
    CHECK(summary.segments == 1);
    require_frames_of_pieces(joined, {piece_a(), other});
  }
  SECTION("another frame rate is refused, naming it") {
    std::vector<uint8_t> other = rewrite_chunks(piece_b(), [](uint32_t type, std::vector<uint8_t>& payload) {
      if (type != format::kSequenceHeaderChunk) return;
      format::SequenceHeader header;
      std::string e;
      REQUIRE(format::parse(payload, {}, header, e));
      header.frames_per_second = 25;
      payload = format::serialize(header);
    });
    REQUIRE_FALSE(join({piece_a(), other}, joined, summary, error));
    REQUIRE(error == "b.ltmc: not the same sequence as a.ltmc (frame rate 25, not 30)");
  }
}

TEST_CASE("join: damaged, cut or extended pieces are refused with the piece's name", "[join]") {
  std::vector<uint8_t> joined;
  format::JoinSummary summary;
  std::string error;
  const std::vector<uint8_t>& b = piece_b();
  SECTION("a cut anywhere") {
    for (size_t size = 0; size < b.size(); size += 1 + b.size() / 211) {
      std::vector<uint8_t> cut(b.begin(), b.begin() + std::ptrdiff_t(size));
      INFO("cut at " << size);
      REQUIRE_FALSE(join({piece_a(), cut}, joined, summary, error));
      REQUIRE(error.rfind("b.ltmc: ", 0) == 0);
    }
  }
  SECTION("a flipped bit") {
    std::vector<uint8_t> damaged = b;
    damaged[damaged.size() / 2] ^= 0x10;
    REQUIRE_FALSE(join({piece_a(), damaged}, joined, summary, error));
    REQUIRE(error.find("b.ltmc: ") == 0);
    REQUIRE(error.find("CRC") != std::string::npos);
  }
  SECTION("bytes after the final chunk") {
    std::vector<uint8_t> extended = b;
    extended.push_back(0);
    REQUIRE_FALSE(join({piece_a(), extended}, joined, summary, error));
    REQUIRE(error == "b.ltmc: bytes after the final chunk");
  }
  SECTION("no files") { REQUIRE_FALSE(format::join_sequences({}, joined, summary, error)); }
}
