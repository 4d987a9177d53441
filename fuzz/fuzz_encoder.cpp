// Fuzz target: the encoder's C API (ltmc/ltmc_encoder.h) as a tool drives it.
// Input: bytes that choose every ltmc_encoder_settings field (each from its edges: 0, the
// default's neighbours, its range's ends and one past them, LTMC_NONE, NaN, ±Inf, huge and tiny
// values, or raw bits), sometimes texture coordinates, the vertex count (0..48), the faces (a
// strip, or indices from the bytes, some past the vertex count), the frame count (0..12) and the
// positions (smooth motion, unrelated frames or all one point, with NaN, ±Inf, ±3e38 and other
// edge values put in). When the input runs out, a generator seeded by its hash continues it.
// Properties: no call aborts; a status that is not LTMC_OK comes with one line of message; a
// frame with a value that is not finite or beyond ±1e18 is refused with LTMC_ERROR_INVALID_ARGUMENT, and one of
// the wrong size too; once finish returns, if any frame was written, the bytes are a whole file
// that the decoder reads to exactly the frames the stats say were written (all of them on
// LTMC_OK), every value finite, and the stats' parts add up to the bytes written.
// Set LTMC_FUZZ_VERBOSE=1 to print the case and the messages.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "input_bytes.h"
#include "ltmc/ltmc.h"
#include "ltmc/ltmc_encoder.h"

namespace {

void check(bool condition) {
  if (!condition) __builtin_trap();
}

bool verbose() {
  static const bool on = std::getenv("LTMC_FUZZ_VERBOSE") != nullptr;
  return on;
}

using Bytes = ltmc::fuzz::InputBytes;

// An integer setting: most often 0 (the default) or a value inside lo..hi, else an edge.
int64_t integer_setting(Bytes& in, int64_t lo, int64_t hi) {
  switch (in.below(10)) {
    case 0: case 1: case 2: return 0;
    case 3: case 4: case 5: return lo + int64_t(in.u32() % uint32_t(std::min<int64_t>(hi - lo + 1, 1 << 30)));
    case 6: return in.below(2) ? lo : hi;
    case 7: return in.below(2) ? lo - 1 : hi + 1;
    case 8: return LTMC_NONE;
    default: return int32_t(in.u32());
  }
}

// A floating-point setting: 0, a plausible value in lo..hi, or an edge (NaN, ±Inf, huge, tiny,
// negative, raw bits).
double real_setting(Bytes& in, double lo, double hi) {
  switch (in.below(12)) {
    case 0: case 1: case 2: case 3: return 0;
    case 4: case 5: case 6: return lo + (hi - lo) * in.unit();
    case 7: return std::numeric_limits<double>::quiet_NaN();
    case 8: return in.below(2) ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
    case 9: {
      static const double kEdges[] = {1e300, 1e-300, -1, -0.0, 0.5000001, 4.9e-324, 1e9, 1e10, 3.5e38};
      return kEdges[in.below(sizeof kEdges / sizeof kEdges[0])];
    }
    default: {
      const uint64_t bits = in.u64();
      double value;
      std::memcpy(&value, &bits, sizeof value);
      return value;
    }
  }
}

ltmc_encoder_settings make_settings(Bytes& in) {
  ltmc_encoder_settings s;
  ltmc_encoder_default_settings(&s);
  s.target = in.below(8) < 5 ? 0 : in.below(7);  // 5 and 6 are past the last target
  s.target_value = s.target ? real_setting(in, 0.05, 8) : (in.below(16) == 0 ? 1 : 0);
  s.matrix_dead_zone = real_setting(in, -0.5, 0.5);
  s.mode_dead_zone = real_setting(in, -0.5, 0.5);
  s.mode_min_energy = real_setting(in, 0, 4);
  s.anchor_step = in.below(4) == 0 ? real_setting(in, 1e-4, 0.1) : 0;
  s.fps = float(real_setting(in, 1, 120));
  s.gop_length = uint32_t(integer_setting(in, 1, 8));
  s.max_delay = uint32_t(integer_setting(in, 1, 8));
  s.threads = uint32_t(integer_setting(in, 1, 3));
  // A target chooses these three: mostly leave them at 0 then, so that targets are fuzzed.
  const bool with_target = s.target != 0 && in.below(8) != 0;
  s.clusters = with_target ? 0 : uint32_t(integer_setting(in, 1, 40));
  s.residual_modes = with_target ? 0 : int32_t(integer_setting(in, 1, 64));
  s.mode_bits = with_target ? 0 : int32_t(integer_setting(in, 1, 30));
  s.key_frame_qp = int32_t(integer_setting(in, 1, 24));
  s.extra_anchors = int32_t(integer_setting(in, 1, 64));
  s.anchor_bits = int32_t(integer_setting(in, 4, 30));
  s.matrix_bits = int32_t(integer_setting(in, 1, 24));
  s.labels = in.below(8) == 0 ? in.u32() % 4 : in.below(2);
  s.flags = in.below(8) == 0 ? in.u32() : in.below(4);
  s.realtime_fps = in.below(8) == 0 ? float(real_setting(in, 1, 1000)) : 0;
  if (in.below(32) == 0) s.reserved[in.below(sizeof s.reserved)] = 1;
  return s;
}

std::vector<uint32_t> make_faces(Bytes& in, uint32_t vertex_count, size_t& face_count) {
  std::vector<uint32_t> faces;
  if (in.below(4) != 0 && vertex_count >= 3) {
    // A strip: (i, i+1, i+2), alternating orientation, so that the mesh is one piece.
    for (uint32_t i = 0; i + 2 < vertex_count; ++i) {
      if (i % 2 == 0)
        faces.insert(faces.end(), {i, i + 1, i + 2});
      else
        faces.insert(faces.end(), {i + 1, i, i + 2});
    }
  } else {
    const uint32_t count = in.below(40);
    const uint32_t range = vertex_count + (in.below(8) == 0 ? 2 : 0);  // sometimes past the last vertex
    for (uint32_t k = 0; k < 3 * count; ++k) faces.push_back(range ? in.u8() % range : in.u8());
  }
  face_count = faces.size() / 3;
  if (in.below(32) == 0 && face_count > 0) --face_count;  // fewer faces than the list holds
  return faces;
}

float edge_value(Bytes& in) {
  static const float kEdges[] = {std::numeric_limits<float>::quiet_NaN(),
                                 std::numeric_limits<float>::infinity(),
                                 -std::numeric_limits<float>::infinity(),
                                 3e38f, -3e38f, 1e30f, 1e-38f, 1e-45f, 0.0f, -0.0f, 1e7f, 65504.0f};
  return kEdges[in.below(sizeof kEdges / sizeof kEdges[0])];
}

std::vector<std::vector<float>> make_frames(Bytes& in, uint32_t vertex_count, uint32_t frame_count) {
  std::vector<std::vector<float>> frames(frame_count, std::vector<float>(size_t(vertex_count) * 3));
  if (frame_count == 0) return frames;
  const float scale = in.below(8) == 0 ? float(std::ldexp(1.0, int(in.below(160)) - 80)) : 1.0f;
  const uint32_t motion = in.below(4);
  for (float& v : frames[0]) v = float(in.unit() * 2 - 1) * scale;
  for (uint32_t f = 1; f < frame_count; ++f)
    for (size_t i = 0; i < frames[f].size(); ++i) {
      if (motion == 0)
        frames[f][i] = float(in.unit() * 2 - 1) * scale;  // unrelated frames
      else if (motion == 1)
        frames[f][i] = frames[0][i];  // a still mesh
      else if (motion == 2)
        frames[f][i] = 0;  // everything in one point
      else
        frames[f][i] = frames[f - 1][i] + float(std::sin(0.7 * f + 0.3 * i) * 0.05) * scale;
    }
  // Edge values in a few places.
  const uint32_t edges = in.below(4) == 0 ? 1 + in.below(4) : 0;
  for (uint32_t k = 0; k < edges && vertex_count > 0; ++k)
    frames[in.below(frame_count)][in.u32() % frames[0].size()] = edge_value(in);
  return frames;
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

void check_message(const ltmc_encoder* encoder, int status) {
  if (status == LTMC_OK) return;
  const char* message = ltmc_encoder_error_message(encoder);
  if (verbose()) std::fprintf(stderr, "status %d: %s\n", status, message);
  check(message != nullptr && *message != '\0' && std::strchr(message, '\n') == nullptr);
}

// The decoder reads `bytes` to exactly `frames` frames of finite values.
void check_decodes(const std::vector<uint8_t>& bytes, uint32_t frames, uint32_t vertex_count) {
  ltmc_decoder* decoder = nullptr;
  int status = ltmc_decoder_open_memory(bytes.data(), bytes.size(), &decoder);
  if (verbose() && status != LTMC_OK) std::fprintf(stderr, "decoder: %s\n", ltmc_decoder_error_message(decoder));
  check(status == LTMC_OK);
  ltmc_info info{};
  check(ltmc_decoder_get_info(decoder, &info) == LTMC_OK);
  check(info.vertex_count == vertex_count && info.frame_count == frames);
  std::vector<float> xyz(size_t(vertex_count) * 3);
  uint32_t decoded = 0;
  while ((status = ltmc_decoder_next_frame(decoder, xyz.data(), xyz.size())) == LTMC_OK) {
    for (float v : xyz) check(std::isfinite(v));
    ++decoded;
  }
  if (verbose() && status != LTMC_END) std::fprintf(stderr, "decoder: %s\n", ltmc_decoder_error_message(decoder));
  check(status == LTMC_END && decoded == frames);
  ltmc_decoder_close(decoder);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Bytes in(data, size);
  const ltmc_encoder_settings settings = make_settings(in);
  const uint32_t vertex_count = in.below(16) == 0 ? in.below(3) : 3 + in.below(46);
  size_t face_count = 0;
  const std::vector<uint32_t> faces = make_faces(in, vertex_count, face_count);
  const uint32_t frame_count = in.below(13);
  const std::vector<std::vector<float>> frames = make_frames(in, vertex_count, frame_count);
  if (verbose())
    std::fprintf(stderr, "%u vertices, %zu faces, %u frames; target %u = %g, gop %u, delay %u, threads %u, "
                 "clusters %u, modes %d, mode bits %d, qp %d, anchors %d, anchor bits %d, matrix bits %d, labels %u, "
                 "flags %u, realtime %g\n",
                 vertex_count, face_count, frame_count, settings.target, settings.target_value, settings.gop_length,
                 settings.max_delay, settings.threads, settings.clusters, settings.residual_modes, settings.mode_bits,
                 settings.key_frame_qp, settings.extra_anchors, settings.anchor_bits, settings.matrix_bits,
                 settings.labels, settings.flags, settings.realtime_fps);

  if (verbose() && std::getenv("LTMC_FUZZ_VERBOSE")[0] == '2') {  // LTMC_FUZZ_VERBOSE=2: the mesh too
    for (size_t j = 0; j < face_count; ++j)
      std::fprintf(stderr, "f %u %u %u\n", faces[3 * j], faces[3 * j + 1], faces[3 * j + 2]);
    for (uint32_t t = 0; t < frame_count; ++t)
      for (uint32_t v = 0; v < vertex_count; ++v)
        std::fprintf(stderr, "frame %u v %.9g %.9g %.9g\n", t, frames[t][3 * v], frames[t][3 * v + 1], frames[t][3 * v + 2]);
  }
  Collected out;
  ltmc_encoder* encoder = nullptr;
  int status = ltmc_encoder_open(vertex_count, faces.empty() ? nullptr : faces.data(), face_count,
                                 in.below(2) ? &settings : nullptr, &Collected::write, &out, &encoder);
  check(encoder != nullptr);
  check_message(encoder, status);
  const int open_status = status;
  if (status == LTMC_OK && in.below(8) == 0) {
    // Texture coordinates: the right count or not, any bits, sometimes an edge value among them.
    const size_t count = 6 * face_count + (in.below(8) == 0 ? 2 : 0);
    std::vector<float> uv(count);
    for (float& v : uv) v = float(in.unit());
    if (count > 0 && in.below(4) == 0) uv[in.u32() % count] = edge_value(in);
    const int uv_status = ltmc_encoder_set_uvs(encoder, uv.data(), uv.size(), in.below(30));
    check_message(encoder, uv_status);
  }
  bool refused = false;
  for (uint32_t t = 0; t < frame_count; ++t) {
    bool finite = true;  // and within ±1e18, the largest coordinate the encoder takes
    for (float v : frames[t]) finite = finite && std::isfinite(v) && std::fabs(v) <= 1e18f;
    const bool wrong_size = in.below(32) == 0;
    const size_t count = frames[t].size() - (wrong_size && !frames[t].empty() ? 1 : 0);
    status = ltmc_encoder_push_frame(encoder, frames[t].data(), count);
    check_message(encoder, status);
    if (open_status != LTMC_OK) check(status == open_status);  // a failed open stays failed
    if (open_status == LTMC_OK && !refused && (!finite || count != frames[t].size()))
      check(status == LTMC_ERROR_INVALID_ARGUMENT);
    if (status != LTMC_OK) refused = true;
  }
  status = ltmc_encoder_finish(encoder);
  check_message(encoder, status);
  check(ltmc_encoder_finish(encoder) == LTMC_ERROR_STATE);  // once only

  ltmc_encoder_stats stats;
  if (ltmc_encoder_get_stats(encoder, &stats) == LTMC_OK && open_status == LTMC_OK) {
    if (verbose())
      std::fprintf(stderr, "finish: status %d, %u of %u frames pushed written in %llu bytes\n", status,
                   stats.frames_written, stats.frames_pushed, (unsigned long long)stats.bytes_written);
    check(stats.bytes_written == out.bytes.size());
    if (status == LTMC_OK) check(stats.frames_written == frame_count);
    if (stats.frames_written > 0) {  // else the callback had only the file's first bytes (ltmc_encoder.h)
      check(stats.key_frame_bytes + stats.connectivity_bytes + stats.label_bytes + stats.matrix_bytes +
                stats.anchor_bytes + stats.mode_bytes + stats.container_bytes + stats.uv_bytes ==
            stats.bytes_written);
      check_decodes(out.bytes, stats.frames_written, vertex_count);
    }
  }
  if (status == LTMC_OK) check(!out.bytes.empty());
  ltmc_encoder_close(encoder);
  return 0;
}
