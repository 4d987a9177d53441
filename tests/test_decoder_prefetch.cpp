// A decoder with a second thread (ltmc_settings.threads = 2) prepares each next GOP's start while
// the current one plays (codec/decoder/key_frame_prefetch.h): its key frame, system, residual
// modes and first labelling. It must change nothing but the time:
// the same frames, bit for bit, after any seek, and on a damaged file the same frames before the
// same failure, with the same status and message. Through the C API, as a player opens it.
#include <catch2/catch.hpp>
#include <cstring>
#include <string>
#include <vector>

#include "app_common.h"
#include "chunk_edit.h"
#include "format/container.h"
#include "ltmc/ltmc.h"

namespace {

std::vector<uint8_t> vector_file(const std::string& name) {
  return ltmc::app::read_whole_file(std::string(LTMC_VECTORS_DIR) + "/" + name);
}

ltmc_decoder* open_with_threads(const std::vector<uint8_t>& bytes, uint32_t threads, int& status) {
  ltmc_settings settings;
  ltmc_default_settings(&settings);
  settings.threads = threads;
  ltmc_decoder* d = nullptr;
  status = ltmc_decoder_open_memory_with(bytes.data(), bytes.size(), &settings, &d);
  return d;
}

// What a player sees: every frame up to the end or the first failure, and how it stopped.
struct Playback {
  std::vector<std::vector<float>> frames;
  int status = LTMC_OK;
  std::string message;
};

Playback play(const std::vector<uint8_t>& bytes, uint32_t threads) {
  Playback out;
  ltmc_decoder* d = open_with_threads(bytes, threads, out.status);
  ltmc_info info{};
  if (out.status == LTMC_OK) out.status = ltmc_decoder_get_info(d, &info);
  if (out.status == LTMC_OK) {
    std::vector<float> xyz(size_t(info.vertex_count) * 3);
    while ((out.status = ltmc_decoder_next_frame(d, xyz.data(), xyz.size())) == LTMC_OK) out.frames.push_back(xyz);
  }
  out.message = ltmc_decoder_error_message(d);
  ltmc_decoder_close(d);
  return out;
}

void require_same(const Playback& serial, const Playback& threaded) {
  REQUIRE(threaded.frames.size() == serial.frames.size());
  for (size_t f = 0; f < serial.frames.size(); ++f) {
    INFO("frame " << f);
    REQUIRE(std::memcmp(threaded.frames[f].data(), serial.frames[f].data(), serial.frames[f].size() * 4) == 0);
  }
  REQUIRE(threaded.status == serial.status);
  REQUIRE(threaded.message == serial.message);
}

const char* const kVectors[] = {
    "awkward-6frames-gop3-k4.ltmc",
    "pcow-5frames-gop2-k8.ltmc",
    "pcow-5frames-perframe-labels.ltmc",
    "pcow-5frames-gop2-k8-v1.1.ltmc",
    "pcow-5frames-gop3-k8-modes-v1.2.ltmc",
    "pcow-5frames-gop3-k8-conk-v1.2.ltmc",
    "pcow-5frames-gop3-k8-rmod-v1.3.ltmc",
    "pcow-5frames-live-gop3-k8-v1.4.ltmc",
    "pcow-5frames-gop3-k8-mapdeltas-v1.4.ltmc",
    "pcow-5frames-gop3-k8-uv-seam-v1.5.ltmc",
    "pcow-5frames-gop3-k8-splitcoef-v1.6.ltmc",
    "pcow-5frames-gop3-k8-neighbours-v1.6.ltmc",
    "pcow-5frames-gop3-k8-intg-v1.6.ltmc",
    "pcow-5frames-gop5-k8-perframe-labels-intg-v1.6.ltmc",
    "pcow-5frames-gop3-k8-depthfirst-v1.7.ltmc",
    "pcow-5frames-gop3-k8-valuesbymode-v1.7.ltmc",
};

constexpr uint32_t kSeekIndexChunk = ltmc::format::fourcc('s', 'i', 'd', 'x');

}  // namespace

TEST_CASE("Decoder threads: every conformance vector gives the same frames with a second thread", "[prefetch]") {
  for (const char* name : kVectors) {
    INFO(name);
    const std::vector<uint8_t> bytes = vector_file(name);
    const Playback serial = play(bytes, 0);
    REQUIRE(serial.status == LTMC_END);
    require_same(serial, play(bytes, 2));
    require_same(serial, play(bytes, 8));
    // Without its seek index the decoder finds the key frames by a walk over the chunks.
    const std::vector<uint8_t> no_index =
        ltmc::test::rewrite_chunks(bytes, [](size_t, ltmc::format::Chunk& c) { return c.type != kSeekIndexChunk; });
    require_same(serial, play(no_index, 2));
  }
}

TEST_CASE("Decoder threads: seeks in any order give a sequential decode's frames", "[prefetch]") {
  for (const char* name : {"pcow-5frames-gop2-k8.ltmc", "pcow-5frames-gop3-k8-intg-v1.6.ltmc"}) {
    INFO(name);
    const std::vector<uint8_t> bytes = vector_file(name);
    const Playback serial = play(bytes, 0);
    const uint32_t count = uint32_t(serial.frames.size());
    int status = 0;
    ltmc_decoder* d = open_with_threads(bytes, 2, status);
    REQUIRE(status == LTMC_OK);
    std::vector<float> xyz(serial.frames[0].size());
    // Forward into the next GOP (whose start is being prepared), back, to a key frame, twice the same.
    for (uint32_t frame : {1u, 4u, 0u, 3u, 3u, 2u, count - 1, 0u}) {
      INFO("seek to " << frame);
      REQUIRE(ltmc_decoder_seek(d, frame) == LTMC_OK);
      for (uint32_t f = frame; f < count && f < frame + 3; ++f) {
        REQUIRE(ltmc_decoder_next_frame(d, xyz.data(), xyz.size()) == LTMC_OK);
        REQUIRE(std::memcmp(xyz.data(), serial.frames[f].data(), xyz.size() * 4) == 0);
      }
    }
    ltmc_decoder_close(d);
  }
}

TEST_CASE("Decoder threads: a damaged later key frame fails where and as it fails without them", "[prefetch]") {
  const std::vector<uint8_t> bytes = vector_file("pcow-5frames-gop2-k8.ltmc");
  size_t key_frames = 0;
  SECTION("bytes inside it changed, with its CRC made good (decoded or refused, the same either way)") {
    for (size_t start : {size_t(8), size_t(40), size_t(200)}) {
      key_frames = 0;
      const std::vector<uint8_t> damaged = ltmc::test::rewrite_chunks(bytes, [&](size_t, ltmc::format::Chunk& c) {
        if (c.type == ltmc::format::kKeyFrameChunk && ++key_frames == 2)
          for (size_t i = start; i < c.payload.size() && i < start + 64; ++i) c.payload[i] ^= 0x5A;
        return true;
      });
      INFO("changed from byte " << start);
      require_same(play(damaged, 0), play(damaged, 2));
    }
  }
  SECTION("it is cut short, with its CRC made good") {
    const std::vector<uint8_t> damaged = ltmc::test::rewrite_chunks(bytes, [&](size_t, ltmc::format::Chunk& c) {
      if (c.type == ltmc::format::kKeyFrameChunk && ++key_frames == 2) c.payload.resize(c.payload.size() / 2);
      return true;
    });
    const Playback serial = play(damaged, 0);
    REQUIRE(serial.status < 0);
    REQUIRE(serial.frames.size() >= 1);
    require_same(serial, play(damaged, 2));
  }
  SECTION("the chunks after it, which are prepared with it, changed (decoded or refused, the same either way)") {
    for (const char* name : {"pcow-5frames-gop3-k8-rmod-v1.3.ltmc", "pcow-5frames-gop3-k8-intg-v1.6.ltmc",
                             "pcow-5frames-gop3-k8-depthfirst-v1.7.ltmc"}) {
      const std::vector<uint8_t> file = vector_file(name);
      for (uint32_t type : {ltmc::format::kResidualModesChunk, ltmc::format::kIntermediateGopChunk,
                            ltmc::format::kIntermediateFrameChunk}) {
        for (size_t start : {size_t(4), size_t(30)}) {
          size_t seen = 0, changed = 0;
          const std::vector<uint8_t> damaged = ltmc::test::rewrite_chunks(file, [&](size_t, ltmc::format::Chunk& c) {
            if (c.type == ltmc::format::kKeyFrameChunk) ++seen;
            if (c.type == type && seen == 2 && !changed++)
              for (size_t i = start; i < c.payload.size() && i < start + 16; ++i) c.payload[i] ^= 0x33;
            return true;
          });
          INFO(name << ", chunk " << ltmc::format::chunk_name(type) << " changed from byte " << start);
          require_same(play(damaged, 0), play(damaged, 2));
        }
      }
    }
  }
  SECTION("the file ends inside it") {
    std::vector<uint8_t> cut = bytes;
    const auto chunks = ltmc::test::chunks_of(bytes);
    for (const auto& c : chunks)
      if (c.type == ltmc::format::kKeyFrameChunk && ++key_frames == 2) cut.resize(c.offset + 20);
    REQUIRE(cut.size() < bytes.size());
    const Playback serial = play(cut, 0);
    REQUIRE(serial.status < 0);
    require_same(serial, play(cut, 2));
  }
}
