// The live encoder (ltmc-enc -) and open-ended files (format 1.4): frames pushed one at a time,
// GOPs sent as soon as they are coded, SEQH's frame count 0 and FEND giving it.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

#include "chunk_edit.h"
#include "codec/encoder/error_measures.h"
#include "codec/encoder/gop_placement.h"
#include "codec/encoder/live_encoder.h"
#include "format/container.h"
#include "format/sequence_header.h"
#include "test_files.h"

using namespace ltmc;

namespace {

struct SampleFrames {
  std::vector<uint32_t> faces;
  uint32_t vertex_count = 0;
  std::vector<std::vector<double>> frames;
};

const SampleFrames& sample() {
  static const SampleFrames s = [] {
    SampleFrames out;
    app::MeshSequence sequence = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
    out.faces = sequence.faces;
    out.vertex_count = sequence.vertex_count;
    FrameSource source = app::mesh_frame_source(sequence);
    out.frames.resize(sequence.files.size());
    std::string error;
    for (uint32_t t = 0; t < out.frames.size(); ++t) REQUIRE(source(t, out.frames[t], error));
    return out;
  }();
  return s;
}

// The sink's bytes, appended from the encoder's threads.
struct CollectedBytes {
  std::mutex mutex;
  std::vector<uint8_t> bytes;
  LiveEncoder::Sink sink() {
    return [this](const uint8_t* data, size_t size) {
      std::lock_guard<std::mutex> lock(mutex);
      bytes.insert(bytes.end(), data, data + size);
      return true;
    };
  }
};

// The file of `frames` coded live, each frame added in turn; `gops`, if given, gets the GOP records.
std::vector<uint8_t> encode_live(const EncoderOptions& options, uint32_t max_delay,
                                 const std::vector<std::vector<double>>& frames,
                                 std::vector<GopRecord>* gops = nullptr) {
  CollectedBytes out;
  LiveEncoder encoder(options, sample().faces, sample().vertex_count, max_delay, out.sink());
  for (const std::vector<double>& frame : frames) REQUIRE(encoder.add_frame(frame));
  INFO(encoder.error());
  REQUIRE(encoder.finish());
  REQUIRE(encoder.frames_sent() == frames.size());
  if (gops) *gops = encoder.gop_records();
  return out.bytes;
}

std::vector<float> decode_all(const std::vector<uint8_t>& bytes, uint32_t* frames = nullptr) {
  MemorySource source(bytes.data(), bytes.size());
  SequenceDecoder decoder(source);
  std::vector<float> all, xyz;
  uint32_t count = 0;
  SequenceDecoder::Status status;
  while ((status = decoder.next_frame(xyz)) == SequenceDecoder::Status::kFrame) {
    all.insert(all.end(), xyz.begin(), xyz.end());
    ++count;
  }
  INFO(decoder.error());
  REQUIRE(status == SequenceDecoder::Status::kEnd);
  if (frames) *frames = count;
  return all;
}

uint32_t sequence_header_frame_count(const std::vector<uint8_t>& bytes) {
  // SEQH is the first chunk: its payload starts after the file header and the chunk's type and length.
  const size_t at = format::kFileHeaderSize + 8 + 8;
  return uint32_t(bytes[at]) | uint32_t(bytes[at + 1]) << 8 | uint32_t(bytes[at + 2]) << 16 |
         uint32_t(bytes[at + 3]) << 24;
}

}  // namespace

TEST_CASE("a live encode is an open-ended file that decodes like the whole-file encode", "[live]") {
  EncoderOptions options;
  options.gop_length = 10;
  options.threads = 2;
  const std::vector<uint8_t> live = encode_live(options, 10, sample().frames);
  // The whole-file encoder reads the same float values (the sample's OBJ text, as doubles).
  const std::vector<uint8_t> whole = test::encode_sample(options, 40);
  CHECK(sequence_header_frame_count(live) == 0);
  CHECK(sequence_header_frame_count(whole) == 40);
  // Four GOPs of 10 frames either way: the same chunks but SEQH's frame count (and its CRC).
  REQUIRE(live.size() == whole.size());
  size_t differing = 0;
  for (size_t i = 0; i < live.size(); ++i) differing += live[i] != whole[i];
  CHECK(differing <= 4 + 4);  // the frame count, the CRC
  uint32_t frames = 0;
  CHECK(decode_all(live, &frames) == decode_all(whole));
  CHECK(frames == 40);
}

TEST_CASE("a live encode gives the same bytes for any number of threads", "[live]") {
  EncoderOptions options;
  options.gop_length = 150;
  options.threads = 1;
  const std::vector<uint8_t> one = encode_live(options, 7, sample().frames);
  options.threads = 2;
  CHECK(encode_live(options, 7, sample().frames) == one);
  options.threads = 5;
  CHECK(encode_live(options, 7, sample().frames) == one);
}

TEST_CASE("a live encode with a target chooses its first key frame's qp under the CONK it already sent", "[live]") {
  EncoderOptions options;
  options.gop_length = 20;
  options.threads = 2;
  options.target = {EncoderTarget::Measure::kKg, 1.0};
  std::vector<GopRecord> gops;
  const std::vector<uint8_t> live = encode_live(options, 20, sample().frames, &gops);
  REQUIRE(!gops.empty());
  // CONK went out before GOP 0 was coded, so its first key frame may only take a qp at which
  // Draco lists the same points (the sample lists none): it still goes below --key-qp.
  CHECK(gops[0].key_frame_qp < key_frame_qp_of(options));
  uint32_t frames = 0;
  const std::vector<float> decoded = decode_all(live, &frames);
  REQUIRE(frames == sample().frames.size());
  ErrorAccumulator errors(sample().faces);
  const size_t n = size_t(sample().vertex_count) * 3;
  for (uint32_t t = 0; t < frames; ++t)
    errors.add_frame(sample().frames[t], std::vector<double>(decoded.begin() + t * n, decoded.begin() + (t + 1) * n));
  CHECK(errors.summary().kg_percent <= options.target.value);
  for (const GopRecord& g : gops) CHECK(g.target_met);
}

TEST_CASE("a live GOP is sent once its max_delay frames are in, without waiting for more", "[live]") {
  EncoderOptions options;
  options.threads = 2;
  const uint32_t delay = 8;
  CollectedBytes out;
  LiveEncoder encoder(options, sample().faces, sample().vertex_count, delay, out.sink());
  REQUIRE(encoder.add_frame(sample().frames[0]));
  {
    std::lock_guard<std::mutex> lock(out.mutex);
    CHECK(out.bytes.size() > 0);  // the header goes out with frame 0
  }
  for (uint32_t t = 1; t < delay; ++t) REQUIRE(encoder.add_frame(sample().frames[t]));
  // No frame after the first GOP: its chunks must still arrive.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (encoder.frames_sent() < delay && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  CHECK(encoder.frames_sent() == delay);
  std::vector<uint8_t> so_far;
  {
    std::lock_guard<std::mutex> lock(out.mutex);
    so_far = out.bytes;
  }
  // What has arrived decodes to those frames, front to back, before the file ends.
  SequenceDecoder decoder;
  decoder.push(so_far.data(), so_far.size());
  std::vector<float> xyz;
  uint32_t decoded = 0;
  while (decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame) ++decoded;
  CHECK(decoded == delay);
  CHECK(decoder.header().frame_count == 0);  // not known yet
  REQUIRE(encoder.finish());
}

TEST_CASE("a live input that cuts to another pose gets a key frame there", "[live]") {
  const auto& s = sample();
  std::vector<std::vector<double>> frames(s.frames.begin(), s.frames.begin() + 20);
  for (uint32_t t = 39; t >= 20; --t) frames.push_back(s.frames[t]);
  EncoderOptions options;
  options.threads = 2;
  std::vector<GopRecord> gops;
  const std::vector<uint8_t> bytes = encode_live(options, 150, frames, &gops);
  std::vector<uint32_t> keys;
  for (const GopRecord& g : gops) keys.push_back(g.first_frame);
  CHECK(keys == std::vector<uint32_t>{0, 20});
  uint32_t decoded = 0;
  decode_all(bytes, &decoded);
  CHECK(decoded == 40);
}

TEST_CASE("a live input with a burst of fast motion gets no key frame in it", "[live]") {
  // The sample's first frame drifting 0.02 mean edges a frame along x, with a burst of 2 edges a
  // frame over frames 20..25: frame 20 jumps 100 times the frame before, but the motion goes on.
  const auto& s = sample();
  const double edge = mean_edge_length(s.frames[0], s.faces);
  std::vector<std::vector<double>> frames;
  for (uint32_t t = 0; t < 40; ++t) {
    frames.push_back(s.frames[0]);
    const double offset = edge * (0.02 * t + 2.0 * (t < 20 ? 0 : std::min(t, 25u) - 19));
    for (size_t i = 0; i < frames.back().size(); i += 3) frames.back()[i] += offset;
  }
  EncoderOptions options;
  options.threads = 2;
  std::vector<GopRecord> gops;
  encode_live(options, 150, frames, &gops);
  std::vector<uint32_t> keys;
  for (const GopRecord& g : gops) keys.push_back(g.first_frame);
  CHECK(keys == std::vector<uint32_t>{0});
}

TEST_CASE("a bad live frame ends the file properly after the frames before it", "[live]") {
  EncoderOptions options;
  options.threads = 2;
  CollectedBytes out;
  LiveEncoder encoder(options, sample().faces, sample().vertex_count, 10, out.sink());
  for (uint32_t t = 0; t < 15; ++t) REQUIRE(encoder.add_frame(sample().frames[t]));
  std::vector<double> bad = sample().frames[15];
  bad[7] = std::nan("");
  CHECK_FALSE(encoder.add_frame(bad));
  CHECK(encoder.error().find("frame 15") != std::string::npos);
  CHECK_FALSE(encoder.add_frame(sample().frames[16]));  // stopped
  REQUIRE(encoder.finish());
  CHECK(encoder.frames_sent() == 15);
  uint32_t decoded = 0;
  decode_all(out.bytes, &decoded);
  CHECK(decoded == 15);
  // A wrong vertex count is refused the same way, and no frame at all gives no file.
  LiveEncoder empty(options, sample().faces, sample().vertex_count, 10, out.sink());
  CHECK_FALSE(empty.add_frame(std::vector<double>(9, 0.0)));
  CHECK_FALSE(empty.finish());
}

TEST_CASE("the decoder learns an open-ended file's count from its end, or at FEND", "[live]") {
  EncoderOptions options;
  options.gop_length = 10;
  const std::vector<uint8_t> live = encode_live(options, 10, sample().frames);
  {  // pull mode over a complete file: the count is known at once, and seeking works
    MemorySource source(live.data(), live.size());
    SequenceDecoder decoder(source);
    REQUIRE(decoder.open());
    CHECK(decoder.header().frame_count == 40);
    REQUIRE(decoder.seek(25));
    std::vector<float> xyz;
    REQUIRE(decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame);
    const std::vector<float> all = decode_all(live);
    CHECK(std::vector<float>(all.begin() + 25 * xyz.size(), all.begin() + 26 * xyz.size()) == xyz);
  }
  {  // push mode: unknown until FEND
    SequenceDecoder decoder;
    decoder.push(live.data(), live.size());
    decoder.finish_input();
    std::vector<float> xyz;
    REQUIRE(decoder.open());
    CHECK(decoder.header().frame_count == 0);
    while (decoder.next_frame(xyz) == SequenceDecoder::Status::kFrame) {
    }
    CHECK(decoder.error().empty());
    CHECK(decoder.header().frame_count == 40);
  }
  {  // a file still being written (no FEND): the count stays unknown, and seeking says why
    const std::vector<uint8_t> prefix(live.begin(), live.begin() + live.size() / 2);
    MemorySource source(prefix.data(), prefix.size());
    SequenceDecoder decoder(source);
    REQUIRE(decoder.open());
    CHECK(decoder.header().frame_count == 0);
    CHECK_FALSE(decoder.seek(3));
    CHECK(decoder.error().find("open-ended") != std::string::npos);
  }
}

TEST_CASE("an open-ended file's FEND must count the frames decoded, at least one", "[live]") {
  EncoderOptions options;
  options.gop_length = 10;
  const std::vector<uint8_t> live = encode_live(options, 10, sample().frames);
  for (uint32_t wrong : {0u, 39u, 41u}) {
    const std::vector<uint8_t> edited = test::rewrite_chunks(live, [&](size_t, format::Chunk& chunk) {
      if (chunk.type == format::kFinalChunk) chunk.payload = format::serialize_final(wrong);
      return true;
    });
    const test::DecodeOutcome outcome = test::decode_whole(edited);
    INFO(wrong);
    CHECK_FALSE(outcome.ended);
    if (wrong == 39) {
      // Read from the end when the file is opened, a count of 39 already bounds the last GOP's
      // residual modes (9 frames after frame 30 reach past frame 38), which fail at their RMOD.
      CHECK(outcome.frames == 31);
      CHECK(outcome.error.find("residual mode frame count") != std::string::npos);
    } else {
      CHECK(outcome.frames == 40);
      CHECK(outcome.error.find("final chunk") != std::string::npos);
    }
  }
  // SEQH, CONN and FEND at once: no frame, even though FEND says 0 as SEQH does. (With CONK a
  // KEYF must follow at once, so CONN.)
  options.keep_face_order = true;
  const std::vector<uint8_t> with_face_list = encode_live(options, 10, sample().frames);
  const std::vector<uint8_t> no_frames = test::rewrite_chunks(with_face_list, [&](size_t index, format::Chunk& chunk) {
    if (chunk.type == format::kFinalChunk) chunk.payload = format::serialize_final(0);
    return index < 2 || chunk.type == format::kFinalChunk;
  });
  const test::DecodeOutcome outcome = test::decode_whole(no_frames);
  CHECK_FALSE(outcome.ended);
  CHECK(outcome.frames == 0);
  CHECK(outcome.error.find("final chunk") != std::string::npos);
}

TEST_CASE("a live input that speeds up from rest gets no cut", "[live]") {
  // Frame 0 moved along x, its speed growing 1.4 times a frame from 0.1 % of a mean edge to three
  // mean edges a frame: many times the median of the frames so far, but never a jump. (The
  // sample's own motion, 2.3 mean edges a frame, would hide the ramp.)
  const auto& s = sample();
  const double edge = mean_edge_length(s.frames[0], s.faces);  // as the cut test measures it
  std::vector<std::vector<double>> frames;
  double x = 0, speed = 0.001 * edge;
  for (int t = 0; t < 40; ++t) {
    std::vector<double> frame = s.frames[0];
    for (size_t v = 0; v < frame.size(); v += 3) frame[v] += x;
    frames.push_back(std::move(frame));
    x += speed;
    speed = std::min(speed * 1.4, 3 * edge);
  }
  EncoderOptions options;
  options.threads = 2;
  std::vector<GopRecord> gops;
  encode_live(options, 150, frames, &gops);
  REQUIRE(gops.size() == 1);
  CHECK(gops[0].frames == 40);
}

TEST_CASE("with max_delay of 1.5 GOPs a live encode places GOPs as the whole-file one", "[live]") {
  EncoderOptions options;
  options.gop_length = 18;  // 40 frames: 0–17 and 18–39, the short 36–39 joining the GOP before
  options.threads = 2;
  auto key_frames = [](const std::vector<uint8_t>& bytes) {
    std::vector<uint32_t> keys;
    test::rewrite_chunks(bytes, [&](size_t, format::Chunk& chunk) {
      if (chunk.type == format::kKeyFrameChunk)
        keys.push_back(uint32_t(chunk.payload[0] | chunk.payload[1] << 8 | chunk.payload[2] << 16));
      return true;
    });
    return keys;
  };
  const std::vector<uint8_t> whole = test::encode_sample(options, 40);
  const std::vector<uint8_t> held = encode_live(options, 27, sample().frames);
  CHECK(key_frames(whole) == std::vector<uint32_t>{0, 18});
  CHECK(key_frames(held) == key_frames(whole));
  CHECK(held.size() == whole.size());
  CHECK(decode_all(held) == decode_all(whole));
  // A delay of one GOP cannot wait to see the end: the last four frames make a GOP of their own.
  CHECK(key_frames(encode_live(options, 18, sample().frames)) == std::vector<uint32_t>{0, 18, 36});
}
