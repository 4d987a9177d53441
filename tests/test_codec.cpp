#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <functional>

#include "app_common.h"
#include "bitstream/byte_reader.h"
#include "bitstream/byte_source.h"
#include "codec/common/key_frame_decoding.h"
#include "codec/decoder/sequence_decoder.h"
#include "codec/encoder/error_measures.h"
#include "codec/encoder/gop_placement.h"
#include "codec/encoder/gop_encoder.h"  // kShortestSplitGop
#include "codec/encoder/sequence_encoder.h"
#include "format/chunk_reader.h"
#include "format/seek_index_chunk.h"
#include "mesh_file.h"

using namespace ltmc;

namespace {

struct Encoded {
  app::MeshSequence sequence;
  std::vector<uint8_t> bytes;
  PartSizes sizes;
};

Encoded encode_sample(const EncoderOptions& options, uint32_t frames) {
  Encoded e;
  e.sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  e.sequence.files.resize(std::min<size_t>(frames, e.sequence.files.size()));
  std::string error;
  bool ok = encode_sequence(options, e.sequence.faces, e.sequence.vertex_count, uint32_t(e.sequence.files.size()),
                            app::mesh_frame_source(e.sequence), e.bytes, e.sizes, error);
  INFO(error);
  REQUIRE(ok);
  return e;
}

// The errors of the decoder's next `count` frames against the original's frames first, first + 1, ...
ErrorSummary decoded_errors(SequenceDecoder& decoder, const app::MeshSequence& sequence, uint32_t first,
                            uint32_t count) {
  ErrorAccumulator errors(sequence.faces);
  FrameSource original = app::mesh_frame_source(sequence);
  std::vector<float> xyz;
  std::vector<double> a, b;
  std::string error;
  for (uint32_t t = first; t < first + count; ++t) {
    REQUIRE(decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame);
    REQUIRE(original(t, a, error));
    b.assign(xyz.begin(), xyz.end());
    errors.add_frame(a, b);
  }
  return errors.summary();
}

// The whole sample encoded with `options`, with its GOP records.
std::vector<uint8_t> encode_with_gop_records(const EncoderOptions& options, const app::MeshSequence& sequence,
                                             std::vector<GopRecord>& gops) {
  std::vector<uint8_t> bytes;
  PartSizes sizes;
  std::vector<FrameRecord> records;
  std::string error;
  const bool ok = encode_sequence(options, sequence.faces, sequence.vertex_count, uint32_t(sequence.files.size()),
                                  app::mesh_frame_source(sequence), bytes, sizes, error, {}, &records, &gops);
  INFO(error);
  REQUIRE(ok);
  return bytes;
}

}  // namespace

TEST_CASE("round trip on the bundled sample keeps frame count, vertex order and a KG bound", "[codec]") {
  EncoderOptions options;
  options.gop_length = 20;
  Encoded e = encode_sample(options, 40);
  REQUIRE(e.sizes.total() == e.bytes.size());

  MemorySource source(e.bytes.data(), e.bytes.size());
  SequenceDecoder decoder(source);
  REQUIRE(decoder.open());
  REQUIRE(decoder.header().frame_count == 40);
  // The same triangles, in the first key frame's Draco order (CONK); vertex order is the input's.
  REQUIRE(same_triangles(decoder.faces(), e.sequence.faces));

  ErrorAccumulator errors(e.sequence.faces);
  FrameSource original = app::mesh_frame_source(e.sequence);
  std::vector<float> xyz;
  std::vector<double> a, b;
  std::string error;
  uint32_t frames = 0;
  SequenceDecoder::Status status;
  while ((status = decoder.next_frame(xyz)) == SequenceDecoder::Status::kFrame) {
    REQUIRE(original(frames, a, error));
    b.assign(xyz.begin(), xyz.end());
    if (frames % 20 == 0) {
      // Key frames are Draco at 14 bits: each vertex sits where the input's vertex of the same
      // index is, to a fraction of a quantisation step. A wrong order would be off by whole edges.
      double worst = 0;
      for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::fabs(a[i] - b[i]));
      REQUIRE(worst < 1e-3);
    }
    errors.add_frame(a, b);
    ++frames;
  }
  INFO(decoder.error());
  REQUIRE(status == SequenceDecoder::Status::kEnd);
  REQUIRE(frames == 40);
  ErrorSummary s = errors.summary();
  REQUIRE(s.finite);
  REQUIRE(s.kg_percent < 3.0);
  REQUIRE(s.eq12_max < 1.0);
}

TEST_CASE("a key frame starts every GOP and a short last GOP joins the one before", "[codec]") {
  auto key_frames_of = [](uint32_t frames, uint32_t gop) {
    EncoderOptions options;
    options.gop_length = gop;
    options.clusters = 8;
    Encoded e = encode_sample(options, frames);
    MemorySource source(e.bytes.data(), e.bytes.size());
    format::ChunkReader reader(source, 1u << 30);
    REQUIRE(reader.read_file_header());
    std::vector<uint32_t> keys;
    format::Chunk chunk;
    while (reader.next(chunk))
      if (chunk.type == format::kKeyFrameChunk) keys.push_back(ByteReader(chunk.payload.data(), 4).u32());
    return keys;
  };
  REQUIRE(key_frames_of(8, 4) == std::vector<uint32_t>{0, 4});
  REQUIRE(key_frames_of(10, 4) == std::vector<uint32_t>{0, 4, 8});  // 2 frames left: half a GOP
  REQUIRE(key_frames_of(9, 4) == std::vector<uint32_t>{0, 4});      // 1 frame left: joins 4..8
  REQUIRE(key_frames_of(3, 4) == std::vector<uint32_t>{0});
}

TEST_CASE("encoding the same input twice gives identical bytes", "[codec]") {
  EncoderOptions options;
  options.gop_length = 6;
  options.clusters = 32;
  Encoded first = encode_sample(options, 12);
  Encoded second = encode_sample(options, 12);
  REQUIRE(first.bytes == second.bytes);
  options.labels_per_gop = false;
  REQUIRE(encode_sample(options, 12).bytes == encode_sample(options, 12).bytes);
}

TEST_CASE("any number of threads gives the bytes of one thread", "[codec]") {
  EncoderOptions options;
  options.gop_length = 5;
  options.clusters = 16;
  Encoded one = encode_sample(options, 23);  // five GOPs, the last one short
  for (uint32_t threads : {2u, 3u, 8u}) {
    options.threads = threads;
    INFO(threads << " threads");
    REQUIRE(encode_sample(options, 23).bytes == one.bytes);
  }
}

TEST_CASE("frame records add up to the file, less the file-level chunks", "[codec]") {
  app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  EncoderOptions options;
  options.gop_length = 4;
  options.clusters = 8;
  options.threads = 2;
  std::vector<uint8_t> bytes;
  PartSizes sizes;
  std::vector<FrameRecord> records;
  std::string error;
  REQUIRE(encode_sequence(options, sequence.faces, sequence.vertex_count, 10, app::mesh_frame_source(sequence), bytes,
                          sizes, error, {}, &records));
  REQUIRE(records.size() == 10);
  PartSizes sum;
  for (uint32_t t = 0; t < 10; ++t) {
    REQUIRE(records[t].frame == t);
    REQUIRE(records[t].key_frame == (t % 4 == 0));
    REQUIRE((records[t].clusters > 0) == !records[t].key_frame);
    sum.key_frames += records[t].bytes.key_frames;
    sum.labels += records[t].bytes.labels;
    sum.matrices += records[t].bytes.matrices;
    sum.anchors += records[t].bytes.anchors;
    sum.container += records[t].bytes.container;
  }
  REQUIRE(sum.key_frames == sizes.key_frames);
  REQUIRE(sum.labels == sizes.labels);
  REQUIRE(sum.matrices == sizes.matrices);
  REQUIRE(sum.anchors == sizes.anchors);
  REQUIRE(sum.container < sizes.container);  // the file header, SEQH, sidx and FEND are in no frame
}

TEST_CASE("with several threads a bad frame is reported as with one", "[codec]") {
  app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  FrameSource good = app::mesh_frame_source(sequence);
  FrameSource bad = [&](uint32_t index, std::vector<double>& p, std::string& error) {
    if (!good(index, p, error)) return false;
    if (index == 7 || index == 13) p[0] = NAN;
    return true;
  };
  EncoderOptions options;
  options.gop_length = 3;
  options.clusters = 4;
  for (uint32_t threads : {1u, 4u}) {
    options.threads = threads;
    std::vector<uint8_t> bytes;
    PartSizes sizes;
    std::string error;
    REQUIRE_FALSE(encode_sequence(options, sequence.faces, sequence.vertex_count, 20, bad, bytes, sizes, error));
    REQUIRE(error.find("frame 7 ") != std::string::npos);
  }
}

TEST_CASE("a matrix dead zone makes the matrices smaller and keeps the error bounded", "[codec]") {
  EncoderOptions options;
  options.gop_length = 20;
  options.clusters = 32;
  options.matrix_dead_zone = 0;
  Encoded plain = encode_sample(options, 20);
  options.matrix_dead_zone = 0.5;
  Encoded dead_zone = encode_sample(options, 20);
  REQUIRE(dead_zone.sizes.matrices < plain.sizes.matrices);
  REQUIRE(dead_zone.sizes.labels == plain.sizes.labels);
  // Each coded matrix entry stays within one step of the fitted one: the decoded frames differ
  // little, measured against the original.
  auto kg = [](const Encoded& e) {
    ErrorAccumulator errors(e.sequence.faces);
    MemorySource source(e.bytes.data(), e.bytes.size());
    SequenceDecoder decoder(source);
    FrameSource original = app::mesh_frame_source(e.sequence);
    std::vector<float> xyz;
    std::vector<double> a, b;
    std::string error;
    for (uint32_t t = 0; decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame; ++t) {
      REQUIRE(original(t, a, error));
      b.assign(xyz.begin(), xyz.end());
      errors.add_frame(a, b);
    }
    return errors.summary().kg_percent;
  };
  REQUIRE(kg(dead_zone) < 1.2 * kg(plain));
}

TEST_CASE("the paper's per-frame labels decode as well", "[codec]") {
  EncoderOptions options;
  options.gop_length = 10;
  options.labels_per_gop = false;
  Encoded e = encode_sample(options, 10);
  MemorySource source(e.bytes.data(), e.bytes.size());
  SequenceDecoder decoder(source);
  std::vector<float> xyz;
  uint32_t frames = 0;
  while (decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame) ++frames;
  INFO(decoder.error());
  REQUIRE(decoder.error().empty());
  REQUIRE(frames == 10);
}

TEST_CASE("every truncated prefix of a file fails cleanly after the frames it holds", "[codec]") {
  EncoderOptions options;
  options.gop_length = 3;
  options.clusters = 16;
  Encoded e = encode_sample(options, 5);
  const size_t size = e.bytes.size();
  for (size_t cut = 0; cut < size; cut += 1 + size / 150) {
    MemorySource source(e.bytes.data(), cut);
    SequenceDecoder decoder(source);
    std::vector<float> xyz;
    SequenceDecoder::Status status;
    uint32_t frames = 0;
    while ((status = decoder.next_frame(xyz)) == SequenceDecoder::Status::kFrame) ++frames;
    REQUIRE(status == SequenceDecoder::Status::kError);
    REQUIRE_FALSE(decoder.error().empty());
    REQUIRE(frames < 5);
  }
}

TEST_CASE("a changed byte is caught by the CRC of its chunk", "[codec]") {
  EncoderOptions options;
  options.gop_length = 3;
  options.clusters = 16;
  Encoded e = encode_sample(options, 4);
  std::vector<uint8_t> damaged = e.bytes;
  damaged[damaged.size() / 2] ^= 0x01;
  MemorySource source(damaged.data(), damaged.size());
  SequenceDecoder decoder(source);
  std::vector<float> xyz;
  while (decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame) {
  }
  REQUIRE(decoder.error().find("CRC") != std::string::npos);
  REQUIRE(decoder.error().find("byte") != std::string::npos);
}

TEST_CASE("bytes after the final chunk are rejected", "[codec]") {
  EncoderOptions options;
  options.gop_length = 2;
  options.clusters = 8;
  Encoded e = encode_sample(options, 2);
  e.bytes.push_back(0);
  MemorySource source(e.bytes.data(), e.bytes.size());
  SequenceDecoder decoder(source);
  std::vector<float> xyz;
  SequenceDecoder::Status status;
  while ((status = decoder.next_frame(xyz)) == SequenceDecoder::Status::kFrame) {
  }
  REQUIRE(status == SequenceDecoder::Status::kError);
  REQUIRE(decoder.error().find("after the final chunk") != std::string::npos);
}

TEST_CASE("the seek index points at every key frame chunk", "[codec]") {
  EncoderOptions options;
  options.gop_length = 4;
  options.clusters = 16;
  Encoded e = encode_sample(options, 10);
  MemorySource source(e.bytes.data(), e.bytes.size());
  format::ChunkReader reader(source, 1u << 30);
  REQUIRE(reader.read_file_header());
  format::Chunk chunk;
  std::vector<format::SeekEntry> key_frames, index;
  std::string error;
  while (reader.next(chunk)) {
    if (chunk.type == format::kKeyFrameChunk)
      key_frames.push_back({ByteReader(chunk.payload.data(), 4).u32(), chunk.offset});
    if (chunk.type == format::kSeekIndexChunk) REQUIRE(format::parse_seek_index(chunk.payload, 10, index, error));
  }
  REQUIRE(reader.error().empty());
  REQUIRE(key_frames.size() == 3);  // frames 0, 4, 8
  REQUIRE(index.size() == key_frames.size());
  for (size_t i = 0; i < index.size(); ++i) {
    REQUIRE(index[i].frame_index == key_frames[i].frame_index);
    REQUIRE(index[i].offset == key_frames[i].offset);
  }
}

TEST_CASE("awkward meshes encode and decode without NaN", "[codec]") {
  // A fan of triangles with: a zero-area face (collinear corners), a face repeating a corner, two
  // vertices at the same position, a vertex no face uses, and an edge shared by three faces.
  std::vector<double> base = {0, 0, 0,  1, 0, 0,  1, 1, 0,  0, 1, 0,  2, 0, 0,   // 0-4
                              0.5, 0.5, 1,  0.5, 0.5, 1,                       // 5, 6: same position
                              7, 7, 7,                                          // 7: used by no face
                              0.5, -1, 0.3};                                    // 8: third face on edge 0-1
  std::vector<uint32_t> faces = {0, 1, 2,  0, 2, 3,  0, 1, 4,  /* collinear */
                                 2, 3, 5,  1, 2, 6,  0, 1, 8,  /* edge 0-1 has three faces */
                                 3, 3, 5 /* repeated corner */};
  const uint32_t frames = 6, vertices = uint32_t(base.size() / 3);
  FrameSource source = [&](uint32_t t, std::vector<double>& p, std::string&) {
    p = base;
    for (uint32_t i = 0; i < vertices; ++i) {
      p[3 * i] += 0.1 * t * p[3 * i + 1];  // shear
      p[3 * i + 2] += 0.05 * t;
    }
    p[3 * 4 + 1] = 0;  // keep face 2 collinear
    return true;
  };
  for (bool per_gop : {true, false}) {
    EncoderOptions options;
    options.gop_length = 3;
    options.clusters = 4;
    options.labels_per_gop = per_gop;
    std::vector<uint8_t> bytes;
    PartSizes sizes;
    std::string error;
    REQUIRE(encode_sequence(options, faces, vertices, frames, source, bytes, sizes, error));
    MemorySource input(bytes.data(), bytes.size());
    SequenceDecoder decoder(input);
    std::vector<float> xyz;
    std::vector<double> original;
    uint32_t decoded = 0;
    while (decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame) {
      REQUIRE(source(decoded, original, error));
      for (float v : xyz) REQUIRE(std::isfinite(v));
      // The vertex no face uses is an anchor: stored to within half an anchor step.
      for (int k = 0; k < 3; ++k)
        REQUIRE(std::fabs(xyz[3 * 7 + k] - original[3 * 7 + k]) <= 0.5 * decoder.header().anchor_step + 1e-6);
      ++decoded;
    }
    INFO(decoder.error());
    REQUIRE(decoder.error().empty());
    REQUIRE(decoded == frames);
  }
}

TEST_CASE("the encoder rejects frames that do not fit the first", "[codec]") {
  std::vector<uint32_t> faces = {0, 1, 2};
  std::vector<double> triangle = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::vector<uint8_t> bytes;
  PartSizes sizes;
  std::string error;
  EncoderOptions options;
  FrameSource wrong_count = [&](uint32_t t, std::vector<double>& p, std::string&) {
    p = triangle;
    if (t == 1) p.resize(6);
    return true;
  };
  REQUIRE_FALSE(encode_sequence(options, faces, 3, 2, wrong_count, bytes, sizes, error));
  REQUIRE(error.find("frame 1") != std::string::npos);
  FrameSource not_finite = [&](uint32_t t, std::vector<double>& p, std::string&) {
    p = triangle;
    if (t == 1) p[4] = NAN;
    return true;
  };
  REQUIRE_FALSE(encode_sequence(options, faces, 3, 2, not_finite, bytes, sizes, error));
  REQUIRE(error.find("not finite") != std::string::npos);
}

TEST_CASE("push mode in pieces of any size gives the same frames as pull mode", "[codec]") {
  std::vector<uint8_t> bytes = app::read_whole_file(std::string(LTMC_VECTORS_DIR) + "/pcow-5frames-gop2-k8.ltmc");
  std::vector<std::vector<float>> pulled;
  {
    MemorySource source(bytes.data(), bytes.size());
    SequenceDecoder decoder(source);
    std::vector<float> xyz;
    while (decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame) pulled.push_back(xyz);
    REQUIRE(pulled.size() == 5);
  }
  for (size_t piece : {size_t(1), size_t(7), size_t(1000), size_t(1) << 20}) {
    SequenceDecoder decoder;
    std::vector<float> xyz;
    std::vector<std::vector<float>> pushed;
    size_t offset = 0, need_data = 0;
    bool ended = false;
    while (!ended) {
      auto status = decoder.next_frame(xyz);
      if (status == SequenceDecoder::Status::kFrame) {
        pushed.push_back(xyz);
      } else if (status == SequenceDecoder::Status::kNeedData) {
        ++need_data;
        REQUIRE(decoder.error().empty());  // waiting for bytes is not an error
        size_t n = std::min(piece, bytes.size() - offset);
        decoder.push(bytes.data() + offset, n);
        offset += n;
        if (offset == bytes.size()) decoder.finish_input();
      } else {
        INFO(decoder.error());
        REQUIRE(status == SequenceDecoder::Status::kEnd);
        ended = true;
      }
    }
    REQUIRE(pushed == pulled);
    REQUIRE(need_data >= 1);
  }
}

TEST_CASE("push mode reports a damaged stream and bytes after the end", "[codec]") {
  std::vector<uint8_t> bytes = app::read_whole_file(std::string(LTMC_VECTORS_DIR) + "/awkward-6frames-gop3-k4.ltmc");
  SequenceDecoder decoder;
  decoder.push(bytes.data(), bytes.size());
  std::vector<float> xyz;
  uint32_t frames = 0;
  SequenceDecoder::Status status;
  while ((status = decoder.next_frame(xyz)) == SequenceDecoder::Status::kFrame) ++frames;
  REQUIRE(status == SequenceDecoder::Status::kEnd);
  REQUIRE(frames == 6);
  uint8_t extra = 0;
  decoder.push(&extra, 1);
  REQUIRE(decoder.next_frame(xyz) == SequenceDecoder::Status::kError);

  SequenceDecoder cut;
  cut.push(bytes.data(), bytes.size() / 2);
  cut.finish_input();
  while ((status = cut.next_frame(xyz)) == SequenceDecoder::Status::kFrame) {
  }
  REQUIRE(status == SequenceDecoder::Status::kError);
  REQUIRE(cut.error().find("cut short") != std::string::npos);
}

TEST_CASE("after seek(N) the frames are bit-identical to a sequential decode", "[codec]") {
  std::vector<uint8_t> bytes = app::read_whole_file(std::string(LTMC_VECTORS_DIR) + "/pcow-5frames-gop2-k8.ltmc");
  std::vector<std::vector<float>> sequential;
  {
    MemorySource source(bytes.data(), bytes.size());
    SequenceDecoder decoder(source);
    std::vector<float> xyz;
    while (decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame) sequential.push_back(xyz);
  }
  MemorySource source(bytes.data(), bytes.size());
  SequenceDecoder decoder(source);
  std::vector<float> xyz;
  for (uint32_t target : {3u, 0u, 4u, 1u, 2u, 2u}) {
    INFO("seek to " << target);
    REQUIRE(decoder.seek(target));
    for (uint32_t t = target; t < sequential.size(); ++t) {
      REQUIRE(decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame);
      REQUIRE(xyz == sequential[t]);
    }
    REQUIRE(decoder.next_frame(xyz) == SequenceDecoder::Status::kEnd);
  }
  REQUIRE_FALSE(decoder.seek(5));
}

TEST_CASE("the encoder's GOP records measure what the decoder gives, and add up to the file", "[codec]") {
  app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  const uint32_t frames = uint32_t(sequence.files.size());
  for (bool paper : {false, true}) {  // with residual modes, and without (the encoder then solves to measure)
    EncoderOptions options;
    options.gop_length = 15;
    if (paper) use_paper_setting(options);
    std::vector<GopRecord> gops;
    const std::vector<uint8_t> bytes = encode_with_gop_records(options, sequence, gops);
    REQUIRE(gops.size() == 3);  // 15 + 15 + 10
    uint64_t gop_bytes = 0;
    uint32_t next = 0;
    for (const GopRecord& g : gops) {
      REQUIRE(g.first_frame == next);
      next += g.frames;
      gop_bytes += g.bytes.total();
      REQUIRE(g.errors.frames == g.frames);
      if (paper)
        REQUIRE(g.residual_modes == 0);
      else
        REQUIRE(g.residual_modes > 0);
    }
    REQUIRE(next == frames);
    // The rest is the file's own: header, SEQH, CONK, seek index, FEND.
    REQUIRE(gop_bytes < bytes.size());
    REQUIRE(bytes.size() - gop_bytes < 200);

    // Each GOP's errors against those of the decoded file's frames of that GOP.
    MemorySource source(bytes.data(), bytes.size());
    SequenceDecoder decoder(source);
    REQUIRE(decoder.open());
    for (const GopRecord& g : gops) {
      const ErrorSummary d = decoded_errors(decoder, sequence, g.first_frame, g.frames);
      INFO("GOP at " << g.first_frame << (paper ? ", paper setting" : ""));
      CHECK(g.errors.kg_percent == Approx(d.kg_percent).epsilon(1e-4));
      CHECK(g.errors.normal_error_deg == Approx(d.normal_error_deg).epsilon(1e-4));
      CHECK(g.errors.max_vertex_error == Approx(d.max_vertex_error).epsilon(1e-4));
    }
  }
}

TEST_CASE("a target is met within 10 % by the decoded file, with the same bytes for any thread count", "[codec]") {
  app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  const uint32_t frames = uint32_t(sequence.files.size());
  struct Case {
    EncoderTarget::Measure measure;
    double value;
  };
  for (const Case& c : {Case{EncoderTarget::Measure::kKg, 0.5}, Case{EncoderTarget::Measure::kNormal, 3.0},
                        Case{EncoderTarget::Measure::kBpvf, 3.0}}) {
    std::vector<uint8_t> bytes[2];
    for (uint32_t threads : {1u, 2u}) {
      EncoderOptions options;
      options.gop_length = 20;
      options.target = {c.measure, c.value};
      options.residual_modes = 0;  // a target chooses the modes itself, whatever this says
      options.threads = threads;
      PartSizes sizes;
      std::vector<FrameRecord> records;
      std::vector<GopRecord> gops;
      std::string error;
      REQUIRE(encode_sequence(options, sequence.faces, sequence.vertex_count, frames, app::mesh_frame_source(sequence),
                              bytes[threads - 1], sizes, error, {}, &records, &gops));
      for (const GopRecord& g : gops) REQUIRE(g.target_met);
    }
    REQUIRE(bytes[0] == bytes[1]);
    // What the decoder gives, measured as ltmc-eval does.
    MemorySource source(bytes[0].data(), bytes[0].size());
    SequenceDecoder decoder(source);
    REQUIRE(decoder.open());
    const ErrorSummary s = decoded_errors(decoder, sequence, 0, frames);
    const double bpvf = 8.0 * double(bytes[0].size()) / (double(sequence.vertex_count) * frames);
    const double achieved = c.measure == EncoderTarget::Measure::kKg       ? s.kg_percent
                            : c.measure == EncoderTarget::Measure::kNormal ? s.normal_error_deg
                                                                           : bpvf;
    INFO("measure " << int(c.measure) << " target " << c.value << " achieved " << achieved);
    CHECK(achieved <= c.value * 1.1);
    CHECK(achieved >= c.value * 0.9);
  }
}

TEST_CASE("a target chooses each key frame's qp, and the decoder gives the errors measured", "[codec]") {
  app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  EncoderOptions options;
  options.gop_length = 20;
  options.key_frame_qp = 14;
  options.target = {EncoderTarget::Measure::kKg, 0.5};
  std::vector<GopRecord> gops;
  const std::vector<uint8_t> bytes = encode_with_gop_records(options, sequence, gops);
  REQUIRE(gops.size() == 2);
  // At KG 0.5 % the asked qp 14 is finer than the sample needs: a coarser key frame costs fewer
  // bits than the modes it makes necessary.
  bool another_qp = false;
  for (const GopRecord& g : gops) {
    CHECK(g.key_frame_qp >= 6);
    CHECK(g.key_frame_qp <= 18);
    another_qp = another_qp || g.key_frame_qp != options.key_frame_qp;
  }
  CHECK(another_qp);
  MemorySource source(bytes.data(), bytes.size());
  SequenceDecoder decoder(source);
  REQUIRE(decoder.open());
  for (const GopRecord& g : gops) {
    const ErrorSummary d = decoded_errors(decoder, sequence, g.first_frame, g.frames);
    INFO("GOP at " << g.first_frame << ", key qp " << g.key_frame_qp);
    CHECK(g.target_met);
    CHECK(g.errors.kg_percent == Approx(d.kg_percent).epsilon(1e-4));
    CHECK(g.errors.normal_error_deg == Approx(d.normal_error_deg).epsilon(1e-4));
  }
}

TEST_CASE("a target codes the first key frame below --key-qp where that is cheaper, meets it, and its bytes do not "
          "depend on the threads",
          "[codec]") {
  app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  EncoderOptions options;
  options.gop_length = 20;
  options.key_frame_qp = 14;
  options.target = {EncoderTarget::Measure::kKg, 1.0};
  std::vector<uint8_t> bytes[2];
  std::vector<GopRecord> gops;
  for (uint32_t threads : {1u, 2u}) {
    options.threads = threads;
    bytes[threads - 1] = encode_with_gop_records(options, sequence, gops);
  }
  REQUIRE(bytes[0] == bytes[1]);
  REQUIRE(gops.size() == 2);
  // At KG 1 % the first key frame (whose key frame decides CONK and the vertex map) goes more
  // than the two steps below 14 that the search used to stop at.
  REQUIRE(gops[0].first_frame == 0);
  CHECK(gops[0].key_frame_qp < options.key_frame_qp - 2);
  MemorySource source(bytes[0].data(), bytes[0].size());
  SequenceDecoder decoder(source);
  REQUIRE(decoder.open());
  for (const GopRecord& g : gops) {
    const ErrorSummary d = decoded_errors(decoder, sequence, g.first_frame, g.frames);
    INFO("GOP at " << g.first_frame << ", key qp " << g.key_frame_qp);
    CHECK(g.target_met);
    CHECK(d.kg_percent <= options.target.value);
    CHECK(g.errors.kg_percent == Approx(d.kg_percent).epsilon(1e-4));
  }
  MemorySource source_again(bytes[0].data(), bytes[0].size());
  SequenceDecoder again(source_again);
  REQUIRE(again.open());
  const ErrorSummary whole = decoded_errors(again, sequence, 0, uint32_t(sequence.files.size()));
  CHECK(whole.kg_percent <= options.target.value);
  CHECK(whole.kg_percent >= 0.9 * options.target.value);
}

namespace {

// The frames that an encode of `frames` frames of `source` (with the sample's faces) makes key frames.
std::vector<uint32_t> key_frames_of(const EncoderOptions& options, const app::MeshSequence& sequence, uint32_t frames,
                                    const FrameSource& source) {
  std::vector<uint8_t> bytes;
  PartSizes sizes;
  std::vector<FrameRecord> records;
  std::string error;
  REQUIRE(encode_sequence(options, sequence.faces, sequence.vertex_count, frames, source, bytes, sizes, error, {},
                          &records));
  std::vector<uint32_t> keys;
  for (const FrameRecord& r : records)
    if (r.key_frame) keys.push_back(r.frame);
  return keys;
}

}  // namespace

TEST_CASE("a cut to another pose gets a key frame, and natural motion none", "[codec]") {
  app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  const uint32_t frames = uint32_t(sequence.files.size());
  FrameSource in_order = app::mesh_frame_source(sequence);
  // Frames 0..19, then 39 down to 20: frame 20 jumps from the pose of 19 to that of 39.
  FrameSource with_cut = [&](uint32_t t, std::vector<double>& xyz, std::string& error) {
    return in_order(t < 20 ? t : frames - 1 - (t - 20), xyz, error);
  };
  auto key_frames = [&](const FrameSource& source, bool at_cuts) {
    EncoderOptions options;
    options.key_frames_at_cuts = at_cuts;
    options.threads = 2;
    return key_frames_of(options, sequence, frames, source);
  };
  CHECK(key_frames(with_cut, true) == std::vector<uint32_t>{0, 20});
  CHECK(key_frames(with_cut, false) == std::vector<uint32_t>{0});
  CHECK(key_frames(in_order, true) == std::vector<uint32_t>{0});
}

TEST_CASE("fast motion gets no key frame, at frame 1 or later; a jump does", "[codec]") {
  // The sample's first frame moved along x: 2 mean edges per frame over frames 1..6 (a fast start,
  // as a piece cut out of a fast part of a capture has), then 0.02 per frame; or a jump of 20 edges
  // at frame 1, then the same slow drift; or a drift of 0.02, then a burst of 2 edges per frame over
  // frames 20..25 (100 times the frame before at 20, as a jump, but going on), then the drift.
  app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  const uint32_t frames = 40;
  const std::vector<double> rest = meshio::read_mesh(sequence.files[0]).positions;
  const double edge = mean_edge_length(rest, sequence.faces);
  auto moved_by = [&](std::function<double(uint32_t)> offset) {
    return FrameSource([&rest, offset](uint32_t t, std::vector<double>& xyz, std::string&) {
      xyz = rest;
      for (size_t i = 0; i < xyz.size(); i += 3) xyz[i] += offset(t);
      return true;
    });
  };
  FrameSource fast_start = moved_by([edge](uint32_t t) { return edge * (2.0 * std::min(t, 6u) + 0.02 * (t > 6 ? t - 6 : 0)); });
  FrameSource jump_at_1 = moved_by([edge](uint32_t t) { return t == 0 ? 0.0 : edge * (20 + 0.02 * t); });
  CHECK(key_frames_of({}, sequence, frames, fast_start) == std::vector<uint32_t>{0});
  CHECK(key_frames_of({}, sequence, frames, jump_at_1) == std::vector<uint32_t>{0, 1});
  FrameSource burst = moved_by([edge](uint32_t t) {
    return edge * (0.02 * t + 2.0 * (t < 20 ? 0 : std::min(t, 25u) - 19));
  });
  CHECK(key_frames_of({}, sequence, frames, burst) == std::vector<uint32_t>{0});
}

TEST_CASE("a quality target out of one GOP's reach is met by splitting it, with the same bytes for any thread count",
          "[codec]") {
  // At KG 0.07 % the sample's 40 frames as one GOP miss even at 256 clusters and 64 modes; as two
  // GOPs of 20 they meet it.
  app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  const uint32_t frames = uint32_t(sequence.files.size());
  EncoderOptions options;
  options.target = {EncoderTarget::Measure::kKg, 0.07};
  options.threads = 2;
  std::vector<GopRecord> gops;
  const std::vector<uint8_t> bytes = encode_with_gop_records(options, sequence, gops);
  REQUIRE(gops.size() >= 2);
  // The halves are coded at once, each on a share of the GOP's threads: the same bytes.
  for (uint32_t threads : {1u, 3u}) {
    options.threads = threads;
    INFO(threads << " threads");
    std::vector<GopRecord> again;
    CHECK(encode_with_gop_records(options, sequence, again) == bytes);
  }
  uint32_t next = 0;
  for (const GopRecord& g : gops) {
    CHECK(g.first_frame == next);
    CHECK(g.frames >= kShortestSplitGop);
    CHECK(g.target_met);
    next += g.frames;
  }
  CHECK(next == frames);
  MemorySource source(bytes.data(), bytes.size());
  SequenceDecoder decoder(source);
  REQUIRE(decoder.open());
  CHECK(decoded_errors(decoder, sequence, 0, frames).kg_percent <= 0.07 * 1.1);
}

TEST_CASE("a size that one GOP cannot spend is spent by splitting it, for a lower KG", "[codec]") {
  // At 14 bpvf the sample's 40 frames as one GOP spend 11 at most (256 clusters, 64 modes at 2^-12,
  // key qp 16, 48 anchors: 10.96); as two GOPs of 20 (two key frames, two sets of modes) they spend
  // nearly all of it.
  app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  const uint32_t frames = uint32_t(sequence.files.size());
  EncoderOptions options;
  options.target = {EncoderTarget::Measure::kBpvf, 14.0};
  options.threads = 2;
  std::vector<GopRecord> gops;
  const std::vector<uint8_t> bytes = encode_with_gop_records(options, sequence, gops);
  REQUIRE(gops.size() >= 2);
  uint64_t gop_bytes = 0;
  for (const GopRecord& g : gops) {
    CHECK(g.frames >= kShortestSplitGop);
    gop_bytes += g.bytes.total();
  }
  const double bits_per_vertex_frame = 8.0 / (double(sequence.vertex_count) * frames);
  CHECK(double(gop_bytes) * bits_per_vertex_frame <= 14.0);
  CHECK(double(bytes.size()) * bits_per_vertex_frame >= 14.0 * 0.9);
  // One GOP, its finest setting: the KG the split must beat.
  options.target = {};
  options.clusters = 256;
  options.residual_modes = 64;
  options.mode_coefficient_step_log2 = 12;
  options.gop_length = 40;
  std::vector<GopRecord> one;
  encode_with_gop_records(options, sequence, one);
  REQUIRE(one.size() == 1);
  MemorySource source(bytes.data(), bytes.size());
  SequenceDecoder decoder(source);
  REQUIRE(decoder.open());
  CHECK(decoded_errors(decoder, sequence, 0, frames).kg_percent < one[0].errors.kg_percent);
}
