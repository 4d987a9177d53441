// Segments (format 1.8, spec §3.2c): a file whose topology changes at key frames. The sample in
// four segments (the full mesh; half its faces, their vertices compacted; the full mesh less one
// face; one frame of the full mesh) is encoded as one file, and checked against each segment
// encoded as a file of its own: the same frames, bit for bit, with each segment's faces, by a
// sequential decode and by seeks in any order; and the must-reject rules of R22.
#include <algorithm>
#include <array>
#include <numeric>

#include "chunk_edit.h"
#include "codec/encoder/segment_encoding.h"
#include "format/seek_index_chunk.h"
#include "format/segment_chunk.h"
#include "format/sequence_join.h"
#include "codec/common/key_frame_decoding.h"
#include "test_files.h"

namespace ltmc {
namespace {

// One segment of the sample: its frames, and the vertices of the sample it keeps (all, or those
// its faces use, in first-use order).
struct SampleSegment {
  uint32_t first_frame, frame_count;
  std::vector<uint32_t> faces;      // renumbered to the kept vertices
  std::vector<uint32_t> vertices;   // the sample's vertex for each kept one
};

struct SegmentedSample {
  app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  std::vector<SampleSegment> segments;

  SegmentedSample() {
    const std::vector<uint32_t>& all = sequence.faces;
    const uint32_t face_count = uint32_t(all.size() / 3);
    add(0, 5, all);
    add(5, 5, std::vector<uint32_t>(all.begin(), all.begin() + 3 * (face_count / 2)));
    add(10, 3, std::vector<uint32_t>(all.begin() + 3, all.end()));
    add(13, 1, all);
  }
  void add(uint32_t first, uint32_t count, const std::vector<uint32_t>& sample_faces) {
    SampleSegment s{first, count, {}, {}};
    std::vector<uint32_t> kept(sequence.vertex_count, UINT32_MAX);
    for (uint32_t v : sample_faces) {
      if (kept[v] == UINT32_MAX) kept[v] = uint32_t(s.vertices.size()), s.vertices.push_back(v);
      s.faces.push_back(kept[v]);
    }
    if (sample_faces.size() == sequence.faces.size()) {  // the whole mesh keeps every vertex, in order
      s.vertices.resize(sequence.vertex_count);
      std::iota(s.vertices.begin(), s.vertices.end(), 0u);
      s.faces = sample_faces;
    }
    segments.push_back(std::move(s));
  }
  uint32_t frame_count() const { return segments.back().first_frame + segments.back().frame_count; }
  const SampleSegment& segment_of(uint32_t frame) const {
    size_t s = segments.size() - 1;
    while (segments[s].first_frame > frame) --s;
    return segments[s];
  }
  // Frame t of the whole sequence, with its segment's vertices.
  FrameSource source() const {
    auto frames = app::mesh_frame_source(sequence);
    return [this, frames](uint32_t t, std::vector<double>& xyz, std::string& error) {
      std::vector<double> whole;
      if (!frames(t, whole, error)) return false;
      const SampleSegment& s = segment_of(t);
      xyz.resize(3 * s.vertices.size());
      for (size_t i = 0; i < s.vertices.size(); ++i)
        for (int k = 0; k < 3; ++k) xyz[3 * i + k] = whole[3 * s.vertices[i] + k];
      return true;
    };
  }
  std::vector<SegmentInput> inputs() const {
    std::vector<SegmentInput> out;
    for (const SampleSegment& s : segments)
      out.push_back({s.first_frame, s.frame_count, uint32_t(s.vertices.size()), s.faces, nullptr});
    return out;
  }
};

// A file read as from a pipe: no seeking, no size.
class PipeSource : public ByteSource {
 public:
  explicit PipeSource(const std::vector<uint8_t>& bytes) : memory_(bytes.data(), bytes.size()) {}
  size_t read(uint8_t* dst, size_t size) override { return memory_.read(dst, size); }

 private:
  MemorySource memory_;
};

EncoderOptions fast_options() {
  EncoderOptions options;
  options.gop_length = 3;
  options.clusters = 8;
  return options;
}

std::vector<uint8_t> encode(const SegmentedSample& sample, const std::vector<SegmentInput>& segments) {
  std::vector<uint8_t> bytes;
  PartSizes sizes;
  std::string error;
  const bool ok = encode_segments(fast_options(), segments, sample.source(), bytes, sizes, error);
  INFO(error);
  REQUIRE(ok);
  REQUIRE(sizes.total() == bytes.size());
  return bytes;
}

// Each frame of a file with the faces and segment the decoder gives with it.
struct DecodedFrame {
  std::vector<float> xyz;
  std::vector<uint32_t> faces;
  uint32_t segment;
};

std::vector<DecodedFrame> decode_with_faces(const std::vector<uint8_t>& bytes, uint32_t threads = 0) {
  MemorySource source(bytes.data(), bytes.size());
  SequenceDecoder decoder(source);
  decoder.set_threads(threads);
  std::vector<DecodedFrame> frames;
  std::vector<float> xyz;
  while (decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame) {
    REQUIRE(xyz.size() == 3 * size_t(decoder.header().vertex_count));
    frames.push_back({xyz, decoder.faces(), decoder.segment()});
  }
  INFO(decoder.error());
  REQUIRE(decoder.error().empty());
  return frames;
}

// The faces a file of this segment's mesh decodes with (the key frame's order, CONK).
std::vector<uint32_t> faces_of(const std::vector<uint8_t>& bytes) {
  MemorySource source(bytes.data(), bytes.size());
  SequenceDecoder decoder(source);
  REQUIRE(decoder.open());
  return decoder.faces();
}

}  // namespace

TEST_CASE("a segmented file decodes to each segment's own file's frames and faces, in fewer bytes", "[segments]") {
  const SegmentedSample sample;
  const std::vector<SegmentInput> inputs = sample.inputs();
  const std::vector<uint8_t> joined = encode(sample, inputs);
  std::vector<DecodedFrame> apart;
  uint64_t apart_bytes = 0;
  for (const SegmentInput& segment : inputs) {
    SegmentInput alone = segment;
    alone.first_frame = 0;
    const FrameSource whole = sample.source();
    std::vector<uint8_t> bytes;
    PartSizes sizes;
    std::string error;
    const FrameSource own = [&](uint32_t t, std::vector<double>& xyz, std::string& e) {
      return whole(segment.first_frame + t, xyz, e);
    };
    REQUIRE(encode_segments(fast_options(), {alone}, own, bytes, sizes, error));
    apart_bytes += bytes.size();
    for (DecodedFrame& frame : decode_with_faces(bytes)) apart.push_back(std::move(frame));
  }
  CHECK(joined.size() < apart_bytes);
  const std::vector<DecodedFrame> frames = decode_with_faces(joined);
  REQUIRE(frames.size() == sample.frame_count());
  for (uint32_t t = 0; t < frames.size(); ++t) {
    INFO("frame " << t);
    CHECK(frames[t].xyz == apart[t].xyz);
    CHECK(frames[t].faces == apart[t].faces);
    size_t s = 0;
    while (s + 1 < inputs.size() && inputs[s + 1].first_frame <= t) ++s;
    CHECK(frames[t].segment == s);
  }
  // A second thread prepares the next GOP only within a segment: the same frames.
  const std::vector<DecodedFrame> threaded = decode_with_faces(joined, 2);
  for (uint32_t t = 0; t < frames.size(); ++t) CHECK(threaded[t].xyz == frames[t].xyz);

  MemorySource source(joined.data(), joined.size());
  SequenceDecoder decoder(source);
  uint32_t change = 0;
  REQUIRE(decoder.first_topology_change(change));
  CHECK(change == 5);
  CHECK(decoder.segmented());
  // The same file read from a pipe cannot say before its frames come.
  PipeSource pipe(joined);
  SequenceDecoder streaming(pipe);
  CHECK_FALSE(streaming.first_topology_change(change));
}

TEST_CASE("a seek lands in its frame's segment, with or without the seek index, in any order", "[segments][seek]") {
  const SegmentedSample sample;
  const std::vector<uint8_t> joined = encode(sample, sample.inputs());
  const std::vector<DecodedFrame> sequential = decode_with_faces(joined);
  const std::vector<uint8_t> unindexed =
      test::rewrite_chunks(joined, [](size_t, format::Chunk& chunk) { return chunk.type != format::kSeekIndexChunk; });
  std::vector<uint32_t> order(sample.frame_count());
  std::iota(order.begin(), order.end(), 0u);
  std::reverse(order.begin(), order.end());
  for (size_t i = 0; i < order.size(); i += 3) std::swap(order[i], order[(i * 7 + 2) % order.size()]);
  for (const std::vector<uint8_t>* bytes : {&joined, &unindexed})
    for (uint32_t threads : {0u, 2u}) {
      MemorySource source(bytes->data(), bytes->size());
      SequenceDecoder decoder(source);
      decoder.set_threads(threads);
      std::vector<float> xyz;
      for (uint32_t frame : order) {
        INFO("seek to " << frame << (bytes == &joined ? "" : ", no seek index") << ", threads " << threads);
        REQUIRE(decoder.seek(frame));
        REQUIRE(decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame);
        CHECK(xyz == sequential[frame].xyz);
        CHECK(decoder.faces() == sequential[frame].faces);
        CHECK(decoder.segment() == sequential[frame].segment);
        // Decoding on from there crosses into the next segment as a sequential decode does.
        if (frame + 1 < order.size()) {
          REQUIRE(decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame);
          CHECK(xyz == sequential[frame + 1].xyz);
          CHECK(decoder.faces() == sequential[frame + 1].faces);
        }
      }
    }
}

TEST_CASE("one segment gives exactly the file of one topology", "[segments]") {
  const SegmentedSample sample;
  std::vector<SegmentInput> one = {sample.inputs()[0]};
  const std::vector<uint8_t> bytes = encode(sample, one);
  const std::vector<uint8_t> plain = test::encode_sample(fast_options(), 5);
  CHECK(bytes == plain);
  for (const format::Chunk& chunk : test::chunks_of(bytes)) CHECK(chunk.type != format::kSegmentChunk);
}

TEST_CASE("ltmc-cat's join goes on in the segment in force where the mesh is the same", "[segments][join]") {
  const SegmentedSample sample;
  std::vector<SegmentInput> inputs = sample.inputs();
  const std::vector<uint8_t> joined = encode(sample, inputs);
  // The last segment (frame 13, the whole mesh) again, as a piece of its own after the file.
  SegmentInput last = inputs.back();
  last.first_frame = 0;
  const FrameSource whole = sample.source();
  const FrameSource own = [&](uint32_t t, std::vector<double>& xyz, std::string& e) { return whole(13 + t, xyz, e); };
  std::vector<uint8_t> piece;
  PartSizes sizes;
  std::string error;
  REQUIRE(encode_segments(fast_options(), {last}, own, piece, sizes, error));
  std::vector<uint8_t> out;
  format::JoinSummary summary;
  REQUIRE(format::join_sequences({{"a", joined.data(), joined.size()}, {"b", piece.data(), piece.size()}}, out, summary,
                                 error, {key_frame_chunk_faces, key_frame_vertex_map}));
  CHECK(summary.segments == 4);  // no fifth: the piece's mesh is the last segment's
  CHECK(summary.frame_count == 15);
  const std::vector<DecodedFrame> frames = decode_with_faces(out);
  REQUIRE(frames.size() == 15);
  CHECK(frames[14].xyz == frames[13].xyz);
  CHECK(frames[14].segment == 3);
  CHECK(frames[14].faces == faces_of(piece));
}

TEST_CASE("R22: a SEGM out of place or with bad fields is rejected, after the frames before it", "[segments][bad]") {
  const SegmentedSample sample;
  const std::vector<uint8_t> joined = encode(sample, sample.inputs());
  auto outcome_of = [](const std::vector<uint8_t>& bytes) { return test::decode_whole(bytes); };
  SECTION("in a file whose sequence header says the topology does not change") {
    const auto bytes = test::rewrite_chunks(joined, [](size_t, format::Chunk& chunk) {
      if (chunk.type == format::kSequenceHeaderChunk) chunk.payload[26] = 0;
      return true;
    });
    const test::DecodeOutcome o = outcome_of(bytes);
    CHECK(o.frames == 5);
    CHECK(o.error.find("topology does not change") != std::string::npos);
  }
  SECTION("a reserved flag bit of SEQH is set") {
    const auto bytes = test::rewrite_chunks(joined, [](size_t, format::Chunk& chunk) {
      if (chunk.type == format::kSequenceHeaderChunk) chunk.payload[26] |= 2;
      return true;
    });
    const test::DecodeOutcome o = outcome_of(bytes);
    CHECK(o.frames == 0);
    CHECK(o.error.find("reserved flag") != std::string::npos);
  }
  SECTION("its frame index is not the next frame") {
    bool first = true;
    const auto bytes = test::rewrite_chunks(joined, [&](size_t, format::Chunk& chunk) {
      if (chunk.type == format::kSegmentChunk && first) chunk.payload[0] += 1, first = false;
      return true;
    });
    const test::DecodeOutcome o = outcome_of(bytes);
    CHECK(o.frames == 5);
    CHECK(o.error.find("SEGM") != std::string::npos);
    CHECK(o.error.find("frame index out of order") != std::string::npos);
  }
  SECTION("its counts are over the decoder's limits") {
    const auto bytes = test::rewrite_chunks(joined, [](size_t, format::Chunk& chunk) {
      if (chunk.type == format::kSegmentChunk) chunk.payload[7] = 0x40;  // vertex count + 2^30
      return true;
    });
    const test::DecodeOutcome o = outcome_of(bytes);
    CHECK(o.frames == 5);
    CHECK(o.error.find("over the limits") != std::string::npos);
  }
  SECTION("a reserved field is set") {
    const auto bytes = test::rewrite_chunks(joined, [](size_t, format::Chunk& chunk) {
      if (chunk.type == format::kSegmentChunk) chunk.payload[12] = 1;
      return true;
    });
    CHECK(outcome_of(bytes).error.find("reserved field") != std::string::npos);
  }
  SECTION("not followed by a connectivity chunk") {
    const auto bytes = test::rewrite_chunks(joined, [](size_t, format::Chunk& chunk) {
      return chunk.type != format::kKeyFrameConnectivityChunk && chunk.type != format::kConnectivityChunk;
    });
    const test::DecodeOutcome o = outcome_of(bytes);
    CHECK(o.frames == 0);  // the file's own connectivity went too
  }
  SECTION("a segment whose first key frame has no vertex map") {
    bool after_segment = false;
    format::SequenceHeader bounds;  // the segment's, for its KEYF's fields
    bool edited = false;
    const auto bytes = test::rewrite_chunks(joined, [&](size_t, format::Chunk& chunk) {
      std::string error;
      if (chunk.type == format::kSequenceHeaderChunk) REQUIRE(format::parse(chunk.payload, {}, bounds, error));
      if (chunk.type == format::kSegmentChunk && !edited) {
        format::SegmentChunk segment;
        REQUIRE(format::parse(chunk.payload, bounds, {}, segment, error));
        bounds = format::segment_header(bounds, segment);
        after_segment = true;
      }
      if (chunk.type == format::kKeyFrameChunk && after_segment) {
        after_segment = false;
        format::KeyFrameChunk key;
        REQUIRE(format::parse(chunk.payload, bounds, format::DecodeLimits{}, key, error));
        key.has_vertex_map = key.vertex_map_by_neighbours = key.vertex_map_as_deltas = false;
        key.vertex_map.clear();
        chunk.payload = format::serialize(key);
        edited = true;
      }
      return true;
    });
    REQUIRE(edited);
    const test::DecodeOutcome o = outcome_of(bytes);
    CHECK(o.frames == 5);
    CHECK_FALSE(o.ended);
    CHECK(o.error.find("first key frame of a segment has no vertex map") != std::string::npos);
  }
  SECTION("a segment with no key frame before the end") {
    // The last segment's KEYF (frame 13) dropped: SEGM and CONK, then sidx and FEND.
    bool in_last = false;
    int segments_seen = 0;
    const auto bytes = test::rewrite_chunks(joined, [&](size_t, format::Chunk& chunk) {
      if (chunk.type == format::kSegmentChunk && ++segments_seen == 3) in_last = true;
      if (chunk.type == format::kFinalChunk) chunk.payload = {13, 0, 0, 0};
      return !(in_last && chunk.type == format::kKeyFrameChunk);
    });
    const test::DecodeOutcome o = outcome_of(bytes);
    CHECK(o.frames == 13);
    CHECK_FALSE(o.ended);
  }
}

}  // namespace ltmc

namespace ltmc {

TEST_CASE("key-frame vertex order: each key frame is the same points as in the input's order, in fewer bytes",
          "[segments]") {
  const SegmentedSample sample;
  const std::vector<uint8_t> input_order = encode(sample, sample.inputs());
  EncoderOptions options = fast_options();
  options.key_frame_vertex_order = true;
  std::vector<uint8_t> key_order;
  PartSizes sizes;
  std::string error;
  REQUIRE(encode_segments(options, sample.inputs(), sample.source(), key_order, sizes, error));
  CHECK(key_order.size() < input_order.size());
  const std::vector<DecodedFrame> a = decode_with_faces(input_order), b = decode_with_faces(key_order);
  REQUIRE(a.size() == b.size());
  // The key frames of the sample's GOPs of 3 (and of each segment's start): Draco's points, which
  // the vertex order does not change, only their numbering.
  for (uint32_t frame : {0u, 3u, 5u, 8u, 10u, 13u}) {
    INFO("frame " << frame);
    auto points = [](const std::vector<float>& xyz) {
      std::vector<std::array<float, 3>> p(xyz.size() / 3);
      for (size_t i = 0; i < p.size(); ++i) p[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
      std::sort(p.begin(), p.end());
      return p;
    };
    CHECK(points(a[frame].xyz) == points(b[frame].xyz));
    CHECK(a[frame].faces.size() == b[frame].faces.size());
  }
}

}  // namespace ltmc
