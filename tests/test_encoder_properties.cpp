// A property of the encoder over the shapes a user's input takes: every frame count from 1 to 9,
// every --gop in {1, 2, 3, 8}, no target and each kind of target, whole file (encode_sequence, as
// ltmc-enc FOLDER) and live (the C API, as ltmc-enc - and the bindings), one and two threads.
// Each case either gives a file that decodes to its frame count, with the same bytes for either
// thread count, or is refused with one line; no case may kill the process. Groups of one frame
// (gop 1, or 3 frames at gop 2) with a target once died with SIGFPE.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

#include "codec/encoder/sequence_encoder.h"
#include "ltmc/ltmc.h"
#include "ltmc/ltmc_encoder.h"

namespace {

constexpr uint32_t kSide = 7;  // a 7 x 7 grid: 49 vertices, 72 triangles
constexpr uint32_t kMaxFrames = 9;
const uint32_t kGops[] = {1, 2, 3, 8};

struct TargetCase {
  const char* name;
  ltmc::EncoderTarget::Measure measure;
  uint32_t api_target;
  double value;
};
const TargetCase kTargets[] = {
    {"none", ltmc::EncoderTarget::Measure::kNone, LTMC_TARGET_NONE, 0},
    {"kg=0.5", ltmc::EncoderTarget::Measure::kKg, LTMC_TARGET_KG, 0.5},
    {"normal=2", ltmc::EncoderTarget::Measure::kNormal, LTMC_TARGET_NORMAL, 2},
    {"vertex=0.2", ltmc::EncoderTarget::Measure::kVertex, LTMC_TARGET_VERTEX, 0.2},
    {"bpvf=2", ltmc::EncoderTarget::Measure::kBpvf, LTMC_TARGET_BPVF, 2},
};

std::vector<uint32_t> grid_faces() {
  std::vector<uint32_t> faces;
  for (uint32_t y = 0; y + 1 < kSide; ++y)
    for (uint32_t x = 0; x + 1 < kSide; ++x) {
      const uint32_t a = y * kSide + x, b = a + 1, c = a + kSide, d = c + 1;
      faces.insert(faces.end(), {a, b, d, a, d, c});
    }
  return faces;
}

// A sheet under a travelling wave that also bends it, so that the local transforms differ by face
// and from frame to frame.
std::vector<double> grid_frame(uint32_t t) {
  std::vector<double> xyz;
  for (uint32_t y = 0; y < kSide; ++y)
    for (uint32_t x = 0; x < kSide; ++x) {
      const double u = double(x) / (kSide - 1), v = double(y) / (kSide - 1), phase = 0.45 * t;
      xyz.push_back(u + 0.05 * std::sin(3 * v + phase));
      xyz.push_back(v);
      xyz.push_back(0.2 * std::sin(4 * u + phase) * std::cos(2 * v - 0.5 * phase));
    }
  return xyz;
}

// One line, not empty: what a refusal must look like.
bool one_line(const std::string& message) {
  return !message.empty() && message.find('\n') == std::string::npos;
}

// The frames the decoder gives, or -1 with `error` if it fails.
int decoded_frame_count(const std::vector<uint8_t>& bytes, std::string& error) {
  ltmc_decoder* decoder = nullptr;
  int status = ltmc_decoder_open_memory(bytes.data(), bytes.size(), &decoder);
  int frames = -1;
  ltmc_info info{};
  if (status == LTMC_OK) status = ltmc_decoder_get_info(decoder, &info);
  if (status == LTMC_OK) {
    std::vector<float> xyz(size_t(info.vertex_count) * 3);
    frames = 0;
    while ((status = ltmc_decoder_next_frame(decoder, xyz.data(), xyz.size())) == LTMC_OK) ++frames;
    if (status != LTMC_END) frames = -1;
  }
  if (frames < 0) error = ltmc_decoder_error_message(decoder);
  ltmc_decoder_close(decoder);
  return frames;
}

struct Outcome {
  bool encoded = false;
  std::string message;  // when refused
  std::vector<uint8_t> bytes;
};

Outcome encode_whole_file(uint32_t frames, uint32_t gop, const TargetCase& target, uint32_t threads) {
  ltmc::EncoderOptions options;
  options.gop_length = gop;
  options.target.measure = target.measure;
  options.target.value = target.value;
  options.threads = threads;
  const ltmc::FrameSource source = [](uint32_t t, std::vector<double>& xyz, std::string&) {
    xyz = grid_frame(t);
    return true;
  };
  Outcome out;
  ltmc::PartSizes sizes;
  out.encoded = ltmc::encode_sequence(options, grid_faces(), kSide * kSide, frames, source, out.bytes, sizes,
                                      out.message);
  return out;
}

struct Collected {
  std::mutex mutex;
  std::vector<uint8_t> bytes;
  static int write(void* user, const void* data, size_t size) {
    Collected& c = *static_cast<Collected*>(user);
    std::lock_guard<std::mutex> lock(c.mutex);
    c.bytes.insert(c.bytes.end(), static_cast<const uint8_t*>(data), static_cast<const uint8_t*>(data) + size);
    return 0;
  }
};

Outcome encode_live(uint32_t frames, uint32_t gop, const TargetCase& target, uint32_t threads) {
  ltmc_encoder_settings settings;
  ltmc_encoder_default_settings(&settings);
  settings.gop_length = gop;
  settings.target = target.api_target;
  settings.target_value = target.value;
  settings.threads = threads;
  const std::vector<uint32_t> faces = grid_faces();
  Collected collected;
  ltmc_encoder* encoder = nullptr;
  Outcome out;
  int status = ltmc_encoder_open(kSide * kSide, faces.data(), faces.size() / 3, &settings, &Collected::write,
                                 &collected, &encoder);
  for (uint32_t t = 0; t < frames && status == LTMC_OK; ++t) {
    const std::vector<double> xyz = grid_frame(t);
    const std::vector<float> xyz32(xyz.begin(), xyz.end());
    status = ltmc_encoder_push_frame(encoder, xyz32.data(), xyz32.size());
  }
  if (status == LTMC_OK) status = ltmc_encoder_finish(encoder);
  out.encoded = status == LTMC_OK;
  if (!out.encoded) out.message = encoder ? ltmc_encoder_error_message(encoder) : "no encoder";
  ltmc_encoder_close(encoder);
  out.bytes = std::move(collected.bytes);
  return out;
}

using EncodeFunction = Outcome (*)(uint32_t, uint32_t, const TargetCase&, uint32_t);

// Runs the sweep for one way of encoding; counts the cases for the log.
void sweep(const char* way, EncodeFunction encode) {
  uint32_t cases = 0, refused = 0, decoded = 0;
  for (uint32_t frames = 1; frames <= kMaxFrames; ++frames)
    for (uint32_t gop : kGops)
      for (const TargetCase& target : kTargets) {
        Outcome by_thread[2];
        for (uint32_t threads = 1; threads <= 2; ++threads) {
          INFO(way << ": " << frames << " frames, --gop " << gop << ", target " << target.name << ", "
                   << threads << " threads");
          Outcome& out = by_thread[threads - 1];
          out = encode(frames, gop, target, threads);
          ++cases;
          if (!out.encoded) {
            INFO("refused: " << out.message);
            CHECK(one_line(out.message));
            ++refused;
            continue;
          }
          std::string error;
          const int frames_out = decoded_frame_count(out.bytes, error);
          INFO("decoder: " << error);
          CHECK(frames_out == int(frames));
          if (frames_out == int(frames)) ++decoded;
        }
        INFO(way << ": " << frames << " frames, --gop " << gop << ", target " << target.name);
        CHECK(by_thread[0].encoded == by_thread[1].encoded);
        CHECK(by_thread[0].bytes == by_thread[1].bytes);  // the bytes do not depend on the threads
      }
  std::printf("%s: %u cases, %u refused, %u decoded to their frame count\n", way, cases, refused, decoded);
}

}  // namespace

TEST_CASE("every frame count, gop and target encodes whole-file and decodes to its frame count",
          "[encoder][property]") {
  sweep("whole file", &encode_whole_file);
}

TEST_CASE("every frame count, gop and target encodes live through the C API and decodes to its frame count",
          "[encoder][property]") {
  sweep("live", &encode_live);
}
