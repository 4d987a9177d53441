// The encoder's C API (ltmc/ltmc_encoder.h), through the shared library libltmc_enc as a tool
// links it, its files read back with the decoder's C API.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>

#include "app_common.h"
#include "codec/encoder/live_encoder.h"
#include "ltmc/ltmc.h"
#include "ltmc/ltmc_encoder.h"

namespace {

namespace fs = std::filesystem;

struct Sample {
  std::vector<uint32_t> faces;
  uint32_t vertex_count = 0;
  std::vector<std::vector<float>> frames;  // float32, as a tool hands them over
};

const Sample& sample() {
  static const Sample s = [] {
    Sample out;
    ltmc::app::MeshSequence sequence = ltmc::app::open_mesh_sequence(LTMC_SAMPLE_DIR);
    out.faces = sequence.faces;
    out.vertex_count = sequence.vertex_count;
    ltmc::FrameSource source = ltmc::app::mesh_frame_source(sequence);
    std::string error;
    std::vector<double> xyz;
    for (uint32_t t = 0; t < sequence.files.size(); ++t) {
      REQUIRE(source(t, xyz, error));
      out.frames.emplace_back(xyz.begin(), xyz.end());
    }
    return out;
  }();
  return s;
}

// The bytes a write callback is handed, from whichever thread.
struct Collected {
  std::mutex mutex;
  std::vector<uint8_t> bytes;
  int fail_after = -1;  // >= 0: the call after this many refuses
  int calls = 0;
  static int write(void* user, const void* data, size_t size) {
    Collected& c = *static_cast<Collected*>(user);
    std::lock_guard<std::mutex> lock(c.mutex);
    if (c.fail_after >= 0 && c.calls++ >= c.fail_after) return 1;
    const uint8_t* p = static_cast<const uint8_t*>(data);
    c.bytes.insert(c.bytes.end(), p, p + size);
    return 0;
  }
};

struct Encoder {
  ltmc_encoder* e = nullptr;
  ~Encoder() { ltmc_encoder_close(e); }
};

// The sample's first `frames` frames through the API into memory; the status of finish.
int encode(const ltmc_encoder_settings* settings, uint32_t frames, std::vector<uint8_t>& bytes) {
  Collected out;
  Encoder enc;
  int status = ltmc_encoder_open(sample().vertex_count, sample().faces.data(), sample().faces.size() / 3, settings,
                                 &Collected::write, &out, &enc.e);
  INFO(ltmc_encoder_error_message(enc.e));
  REQUIRE(status == LTMC_OK);
  for (uint32_t t = 0; t < frames; ++t)
    REQUIRE(ltmc_encoder_push_frame(enc.e, sample().frames[t].data(), sample().frames[t].size()) == LTMC_OK);
  status = ltmc_encoder_finish(enc.e);
  bytes = out.bytes;
  return status;
}

// The same frames through the live encoder itself, with the options the settings stand for.
std::vector<uint8_t> encode_live(const ltmc::EncoderOptions& options, uint32_t max_delay, uint32_t frames) {
  std::vector<uint8_t> bytes;
  ltmc::LiveEncoder live(options, sample().faces, sample().vertex_count, max_delay,
                         [&](const uint8_t* data, size_t size) {
                           bytes.insert(bytes.end(), data, data + size);  // one call at a time
                           return true;
                         });
  for (uint32_t t = 0; t < frames; ++t)
    REQUIRE(live.add_frame(std::vector<double>(sample().frames[t].begin(), sample().frames[t].end())));
  REQUIRE(live.finish());
  return bytes;
}

// Every frame of a file, by the decoder's C API; `status` gets how the decode ended.
std::vector<std::vector<float>> decode(const std::vector<uint8_t>& bytes, int* status = nullptr) {
  ltmc_decoder* d = nullptr;
  std::vector<std::vector<float>> frames;
  int s = ltmc_decoder_open_memory(bytes.data(), bytes.size(), &d);
  if (s == LTMC_OK) {
    std::vector<float> xyz(3 * size_t(sample().vertex_count));
    while ((s = ltmc_decoder_next_frame(d, xyz.data(), xyz.size())) == LTMC_OK) frames.push_back(xyz);
  }
  ltmc_decoder_close(d);
  if (status) *status = s;
  return frames;
}

std::vector<uint8_t> file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST_CASE("encoder C API: the bytes are the live encoder's for the options its settings stand for", "[encoder-api]") {
  std::vector<uint8_t> bytes;
  REQUIRE(encode(nullptr, 12, bytes) == LTMC_OK);
  ltmc::EncoderOptions defaults;
  defaults.threads = 2;
  CHECK(bytes == encode_live(defaults, defaults.gop_length, 12));

  ltmc_encoder_settings s;
  ltmc_encoder_default_settings(&s);
  s.gop_length = 4;
  s.max_delay = 5;
  s.clusters = 8;
  s.residual_modes = LTMC_NONE;
  s.extra_anchors = LTMC_NONE;
  s.matrix_dead_zone = -1;
  s.key_frame_qp = 12;
  s.labels = LTMC_LABELS_FRAME;
  s.flags = LTMC_ENCODE_NO_CUTS | LTMC_ENCODE_KEEP_FACE_ORDER;
  s.fps = 25;
  s.threads = 1;
  REQUIRE(encode(&s, 12, bytes) == LTMC_OK);
  ltmc::EncoderOptions options;
  options.gop_length = 4;
  options.clusters = 8;
  options.residual_modes = 0;
  options.extra_anchors = 0;
  options.matrix_dead_zone = 0;
  options.key_frame_qp = 12;
  options.labels_per_gop = false;
  options.key_frames_at_cuts = false;
  options.keep_face_order = true;
  options.frames_per_second = 25;
  CHECK(bytes == encode_live(options, 5, 12));
  // The same bytes on any number of threads.
  s.threads = 3;
  std::vector<uint8_t> threaded;
  REQUIRE(encode(&s, 12, threaded) == LTMC_OK);
  CHECK(threaded == bytes);
}

TEST_CASE("encoder C API: a file decodes to the frames pushed, within the quantisation", "[encoder-api]") {
  ltmc_encoder_settings s;
  ltmc_encoder_default_settings(&s);
  s.target = LTMC_TARGET_KG;
  s.target_value = 0.5;
  std::vector<uint8_t> bytes;
  REQUIRE(encode(&s, 20, bytes) == LTMC_OK);
  int status = 0;
  const auto frames = decode(bytes, &status);
  REQUIRE(status == LTMC_END);
  REQUIRE(frames.size() == 20);
  // KG over the frames (spec: 100 · ‖A − Â‖ / ‖A − E(A)‖), which the target holds to 0.5 %.
  double error2 = 0, spread2 = 0;
  for (size_t t = 0; t < frames.size(); ++t) {
    const std::vector<float>& a = sample().frames[t];
    double mean[3] = {0, 0, 0};
    for (size_t i = 0; i < a.size(); ++i) mean[i % 3] += a[i] / sample().vertex_count;
    for (size_t i = 0; i < a.size(); ++i) {
      error2 += std::pow(double(a[i]) - frames[t][i], 2);
      spread2 += std::pow(double(a[i]) - mean[i % 3], 2);
    }
  }
  const double kg = 100 * std::sqrt(error2 / spread2);
  CHECK(kg > 0);
  CHECK(kg <= 0.5 * 1.001);
}

TEST_CASE("encoder C API: a frame with NaN is refused, and the file ends after the frames before", "[encoder-api]") {
  Collected out;
  Encoder enc;
  ltmc_encoder_settings s;
  ltmc_encoder_default_settings(&s);
  s.gop_length = 3;
  REQUIRE(ltmc_encoder_open(sample().vertex_count, sample().faces.data(), sample().faces.size() / 3, &s,
                            &Collected::write, &out, &enc.e) == LTMC_OK);
  for (uint32_t t = 0; t < 7; ++t)
    REQUIRE(ltmc_encoder_push_frame(enc.e, sample().frames[t].data(), sample().frames[t].size()) == LTMC_OK);
  std::vector<float> bad = sample().frames[7];
  bad[100] = std::numeric_limits<float>::quiet_NaN();
  CHECK(ltmc_encoder_push_frame(enc.e, bad.data(), bad.size()) == LTMC_ERROR_INVALID_ARGUMENT);
  CHECK(std::string(ltmc_encoder_error_message(enc.e)) == "frame 7 has a coordinate that is not finite");
  // No more frames are taken, and finish says why the file is short.
  CHECK(ltmc_encoder_push_frame(enc.e, sample().frames[8].data(), sample().frames[8].size()) ==
        LTMC_ERROR_INVALID_ARGUMENT);
  CHECK(ltmc_encoder_finish(enc.e) == LTMC_ERROR_INVALID_ARGUMENT);
  CHECK(ltmc_encoder_finish(enc.e) == LTMC_ERROR_STATE);
  int status = 0;
  const auto frames = decode(out.bytes, &status);
  CHECK(status == LTMC_END);
  CHECK(frames.size() == 7);
  ltmc_encoder_stats stats;
  REQUIRE(ltmc_encoder_get_stats(enc.e, &stats) == LTMC_OK);
  CHECK(stats.frames_pushed == 7);
  CHECK(stats.frames_written == 7);
  CHECK(stats.bytes_written == out.bytes.size());
  CHECK(stats.key_frame_bytes + stats.connectivity_bytes + stats.label_bytes + stats.matrix_bytes + stats.anchor_bytes +
            stats.mode_bytes + stats.container_bytes ==
        out.bytes.size());
  CHECK(stats.gops_written == 3);  // 0-2, 3-5, 6
  ltmc_encoder_gop gop;
  REQUIRE(ltmc_encoder_get_gop(enc.e, 1, &gop) == LTMC_OK);
  CHECK(gop.first_frame == 3);
  CHECK(gop.frames == 3);
  CHECK(ltmc_encoder_get_gop(enc.e, 3, &gop) == LTMC_ERROR_INVALID_ARGUMENT);
}

TEST_CASE("encoder C API: a frame of the wrong size is refused with its size named", "[encoder-api]") {
  Collected out;
  Encoder enc;
  REQUIRE(ltmc_encoder_open(sample().vertex_count, sample().faces.data(), sample().faces.size() / 3, nullptr,
                            &Collected::write, &out, &enc.e) == LTMC_OK);
  CHECK(ltmc_encoder_push_frame(enc.e, sample().frames[0].data(), sample().frames[0].size() - 3) ==
        LTMC_ERROR_INVALID_ARGUMENT);
  CHECK(std::string(ltmc_encoder_error_message(enc.e)) == "frame 0 has 8709 coordinates, not 8712 (3 per vertex)");
  CHECK(ltmc_encoder_push_frame(enc.e, nullptr, 8712) == LTMC_ERROR_INVALID_ARGUMENT);
  // Nothing was taken, so nothing is written.
  CHECK(ltmc_encoder_finish(enc.e) == LTMC_ERROR_INVALID_ARGUMENT);
  CHECK(out.bytes.empty());
}

TEST_CASE("encoder C API: bad settings and meshes fail at open, and the encoder keeps saying why", "[encoder-api]") {
  const uint32_t* faces = sample().faces.data();
  const size_t face_count = sample().faces.size() / 3;
  const uint32_t vertices = sample().vertex_count;
  auto open_with = [&](const ltmc_encoder_settings& s, std::string& message) {
    Collected out;
    Encoder enc;
    const int status = ltmc_encoder_open(vertices, faces, face_count, &s, &Collected::write, &out, &enc.e);
    message = ltmc_encoder_error_message(enc.e);
    // A failed encoder keeps its status for every later call.
    if (status != LTMC_OK) {
      CHECK(ltmc_encoder_push_frame(enc.e, sample().frames[0].data(), sample().frames[0].size()) == status);
      CHECK(out.bytes.empty());
    }
    return status;
  };
  // Each case changes the defaults one way, and open says so in these words.
  const std::vector<std::pair<std::function<void(ltmc_encoder_settings&)>, std::string>> cases = {
      {[](ltmc_encoder_settings& s) { s.reserved[5] = 1; }, "settings: a reserved byte is not zero"},
      {[](ltmc_encoder_settings& s) { s.target = LTMC_TARGET_KG, s.target_value = 0.5, s.clusters = 16; },
       "settings: a target chooses clusters, residual_modes and mode_bits: give one or the other"},
      {[](ltmc_encoder_settings& s) { s.target = LTMC_TARGET_BPVF; }, "settings: target_value must be positive"},
      {[](ltmc_encoder_settings& s) { s.target = 9; }, "settings: target must be one of LTMC_TARGET_*"},
      {[](ltmc_encoder_settings& s) { s.key_frame_qp = 25; }, "settings: key_frame_qp 25 is out of range (1 to 24)"},
      {[](ltmc_encoder_settings& s) { s.residual_modes = 65; },
       "settings: residual_modes 65 is out of range (1 to 64, or LTMC_NONE)"},
      {[](ltmc_encoder_settings& s) { s.mode_dead_zone = 0.7; }, "settings: mode_dead_zone must be at most 0.5"},
      {[](ltmc_encoder_settings& s) { s.labels = 2; }, "settings: labels must be LTMC_LABELS_GOP or LTMC_LABELS_FRAME"},
      {[](ltmc_encoder_settings& s) { s.realtime_fps = -30; }, "settings: realtime_fps must be in 0 to 1e6"},
  };
  for (const auto& [change, expected] : cases) {
    ltmc_encoder_settings s;
    ltmc_encoder_default_settings(&s);
    change(s);
    std::string message;
    CHECK(open_with(s, message) == LTMC_ERROR_INVALID_ARGUMENT);
    CHECK(message == expected);
  }

  std::vector<uint32_t> bad_faces = sample().faces;
  bad_faces[7] = vertices;
  Collected out;
  Encoder enc;
  CHECK(ltmc_encoder_open(vertices, bad_faces.data(), face_count, nullptr, &Collected::write, &out, &enc.e) ==
        LTMC_ERROR_INVALID_ARGUMENT);
  CHECK(std::string(ltmc_encoder_error_message(enc.e)) == "face 2 uses vertex 2904, past the 2904 vertices");
  Encoder no_write;
  CHECK(ltmc_encoder_open(vertices, faces, face_count, nullptr, nullptr, nullptr, &no_write.e) ==
        LTMC_ERROR_INVALID_ARGUMENT);
  CHECK(ltmc_encoder_open(vertices, faces, face_count, nullptr, &Collected::write, &out, nullptr) ==
        LTMC_ERROR_INVALID_ARGUMENT);
}

TEST_CASE("encoder C API: a write callback that fails stops the encoder with LTMC_ERROR_IO", "[encoder-api]") {
  Collected out;
  out.fail_after = 2;
  Encoder enc;
  ltmc_encoder_settings s;
  ltmc_encoder_default_settings(&s);
  s.gop_length = 2;
  s.max_delay = 2;
  s.threads = 1;
  REQUIRE(ltmc_encoder_open(sample().vertex_count, sample().faces.data(), sample().faces.size() / 3, &s,
                            &Collected::write, &out, &enc.e) == LTMC_OK);
  int status = LTMC_OK;
  for (uint32_t t = 0; t < 20 && status == LTMC_OK; ++t)
    status = ltmc_encoder_push_frame(enc.e, sample().frames[t].data(), sample().frames[t].size());
  if (status == LTMC_OK) status = ltmc_encoder_finish(enc.e);
  CHECK(status == LTMC_ERROR_IO);
  CHECK(std::string(ltmc_encoder_error_message(enc.e)).find("write") != std::string::npos);
}

TEST_CASE("encoder C API: a file path is written whole or left as it was", "[encoder-api]") {
  const fs::path dir = fs::temp_directory_path() / ("ltmc-encoder-api-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path path = dir / "out.ltmc";
  const auto faces = sample().faces;
  // Finished: the file holds the bytes a callback would have got.
  {
    Encoder enc;
    REQUIRE(ltmc_encoder_open_file(path.c_str(), sample().vertex_count, faces.data(), faces.size() / 3, nullptr,
                                   &enc.e) == LTMC_OK);
    for (uint32_t t = 0; t < 6; ++t)
      REQUIRE(ltmc_encoder_push_frame(enc.e, sample().frames[t].data(), sample().frames[t].size()) == LTMC_OK);
    REQUIRE(ltmc_encoder_finish(enc.e) == LTMC_OK);
  }
  std::vector<uint8_t> expected;
  REQUIRE(encode(nullptr, 6, expected) == LTMC_OK);
  CHECK(file_bytes(path) == expected);
  // Closed without finishing: the old file stays, and no temporary is left beside it.
  {
    Encoder enc;
    REQUIRE(ltmc_encoder_open_file(path.c_str(), sample().vertex_count, faces.data(), faces.size() / 3, nullptr,
                                   &enc.e) == LTMC_OK);
    for (uint32_t t = 0; t < 3; ++t)
      REQUIRE(ltmc_encoder_push_frame(enc.e, sample().frames[t].data(), sample().frames[t].size()) == LTMC_OK);
  }
  CHECK(file_bytes(path) == expected);
  // Finished with no frame: nothing is written either.
  {
    Encoder enc;
    REQUIRE(ltmc_encoder_open_file(path.c_str(), sample().vertex_count, faces.data(), faces.size() / 3, nullptr,
                                   &enc.e) == LTMC_OK);
    CHECK(ltmc_encoder_finish(enc.e) == LTMC_ERROR_STATE);
    CHECK(std::string(ltmc_encoder_error_message(enc.e)) == "no frame was pushed");
  }
  CHECK(file_bytes(path) == expected);
  size_t entries = 0;
  for (const auto& entry : fs::directory_iterator(dir)) entries += entry.is_regular_file() ? 1 : 0;
  CHECK(entries == 1);
  // A folder, or a folder that does not exist, cannot be written.
  Encoder to_folder;
  CHECK(ltmc_encoder_open_file(dir.c_str(), sample().vertex_count, faces.data(), faces.size() / 3, nullptr,
                               &to_folder.e) == LTMC_ERROR_IO);
  Encoder nowhere;
  CHECK(ltmc_encoder_open_file((dir / "missing" / "x.ltmc").c_str(), sample().vertex_count, faces.data(),
                               faces.size() / 3, nullptr, &nowhere.e) == LTMC_ERROR_IO);
  fs::remove_all(dir);
}

TEST_CASE("encoder C API: set_uvs before the first frame gives the file texture coordinates", "[encoder-c-api][uv]") {
  const Sample& s = sample();
  // u v per corner: a projection, u + 0.5 on faces with a high vertex 0 index (a seam between them).
  std::vector<float> uvs;
  for (size_t c = 0; c < s.faces.size(); ++c) {
    const float* p = &s.frames[0][3 * size_t(s.faces[c])];
    uvs.push_back(0.25f * (p[0] + 1) + (s.faces[c - c % 3] > s.vertex_count / 2 ? 0.5f : 0.0f));
    uvs.push_back(0.5f * (p[1] + 1));
  }
  ltmc_encoder_settings settings;
  ltmc_encoder_default_settings(&settings);
  settings.gop_length = 3;
  settings.clusters = 8;
  Collected out;
  ltmc_encoder* e = nullptr;
  REQUIRE(ltmc_encoder_open(s.vertex_count, s.faces.data(), s.faces.size() / 3, &settings, &Collected::write, &out,
                            &e) == LTMC_OK);
  CHECK(ltmc_encoder_set_uvs(e, uvs.data(), uvs.size() - 1, 0) == LTMC_ERROR_INVALID_ARGUMENT);
  CHECK(ltmc_encoder_set_uvs(e, uvs.data(), uvs.size(), 25) == LTMC_ERROR_INVALID_ARGUMENT);
  std::vector<float> bad = uvs;
  bad[7] = std::numeric_limits<float>::quiet_NaN();
  CHECK(ltmc_encoder_set_uvs(e, bad.data(), bad.size(), 0) == LTMC_ERROR_INVALID_ARGUMENT);
  CHECK(std::string(ltmc_encoder_error_message(e)).find("not finite") != std::string::npos);
  REQUIRE(ltmc_encoder_set_uvs(e, uvs.data(), uvs.size(), 0) == LTMC_OK);
  for (int t = 0; t < 4; ++t) REQUIRE(ltmc_encoder_push_frame(e, s.frames[t].data(), s.frames[t].size()) == LTMC_OK);
  CHECK(ltmc_encoder_set_uvs(e, uvs.data(), uvs.size(), 0) == LTMC_ERROR_STATE);  // too late, and still usable
  REQUIRE(ltmc_encoder_push_frame(e, s.frames[4].data(), s.frames[4].size()) == LTMC_OK);
  REQUIRE(ltmc_encoder_finish(e) == LTMC_OK);
  ltmc_encoder_stats stats;
  REQUIRE(ltmc_encoder_get_stats(e, &stats) == LTMC_OK);
  CHECK(stats.uv_bytes > 0);
  CHECK(stats.key_frame_bytes + stats.connectivity_bytes + stats.label_bytes + stats.matrix_bytes +
            stats.anchor_bytes + stats.mode_bytes + stats.container_bytes + stats.uv_bytes ==
        stats.bytes_written);
  ltmc_encoder_close(e);

  ltmc_decoder* d = nullptr;
  REQUIRE(ltmc_decoder_open_memory(out.bytes.data(), out.bytes.size(), &d) == LTMC_OK);
  ltmc_info info;
  REQUIRE(ltmc_decoder_get_info(d, &info) == LTMC_OK);
  REQUIRE(info.uv_count > 0);
  REQUIRE(info.version_minor == 8);  // every file written is 1.8
  std::vector<uint32_t> faces(3 * size_t(info.face_count)), corners(faces.size());
  std::vector<float> table(2 * size_t(info.uv_count));
  REQUIRE(ltmc_decoder_get_faces(d, faces.data(), faces.size()) == LTMC_OK);
  REQUIRE(ltmc_decoder_get_uvs(d, table.data(), table.size()) == LTMC_OK);
  REQUIRE(ltmc_decoder_get_uv_indices(d, corners.data(), corners.size()) == LTMC_OK);
  ltmc_decoder_close(d);
  // Each decoded corner's coordinates are an input corner's on the same vertex, within half a step.
  std::multimap<uint32_t, std::pair<float, float>> by_vertex;
  for (size_t c = 0; c < s.faces.size(); ++c) by_vertex.emplace(s.faces[c], std::make_pair(uvs[2 * c], uvs[2 * c + 1]));
  double worst = 0;
  for (size_t c = 0; c < faces.size(); ++c) {
    double nearest = 1e9;
    auto range = by_vertex.equal_range(faces[c]);
    for (auto it = range.first; it != range.second; ++it)
      nearest = std::min(nearest, (double)std::max(std::fabs(it->second.first - table[2 * corners[c]]),
                                           std::fabs(it->second.second - table[2 * corners[c] + 1])));
    worst = std::max(worst, nearest);
  }
  CHECK(worst <= 1.0 / 4095 / 2 + 1e-6);  // both axes span at most 1
}

TEST_CASE("encoder C API: realtime_fps reports the groups that came out late, and their search effort",
          "[encoder-api][realtime]") {
  ltmc_encoder_settings s;
  ltmc_encoder_default_settings(&s);
  s.target = LTMC_TARGET_KG;
  s.target_value = 0.5;
  s.max_delay = 5;
  s.threads = 2;
  s.realtime_fps = 1e6f;  // no group can be coded in 10 microseconds: every one is late
  Collected out;
  Encoder enc;
  REQUIRE(ltmc_encoder_open(sample().vertex_count, sample().faces.data(), sample().faces.size() / 3, &s,
                            &Collected::write, &out, &enc.e) == LTMC_OK);
  for (uint32_t t = 0; t < 20; ++t)
    REQUIRE(ltmc_encoder_push_frame(enc.e, sample().frames[t].data(), sample().frames[t].size()) == LTMC_OK);
  REQUIRE(ltmc_encoder_finish(enc.e) == LTMC_OK);
  ltmc_encoder_stats stats;
  REQUIRE(ltmc_encoder_get_stats(enc.e, &stats) == LTMC_OK);
  CHECK(stats.gops_written == 4);
  CHECK(stats.gops_late == 4);
  CHECK(stats.lowest_effort == 3);
  CHECK(stats.largest_lag_seconds > 0);
  ltmc_encoder_gop gop;
  REQUIRE(ltmc_encoder_get_gop(enc.e, 3, &gop) == LTMC_OK);
  CHECK(gop.search_effort == 3);
  CHECK(gop.lag_seconds > 0);
  CHECK(gop.target_met == 1);
}
