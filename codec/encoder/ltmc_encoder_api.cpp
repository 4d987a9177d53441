// The encoder's C API (include/ltmc/ltmc_encoder.h) over LiveEncoder. No exception crosses it:
// each function turns failures into a status, and a failed encoder keeps its status and message.
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <new>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "codec/encoder/live_encoder.h"
#include "codec/encoder/sequence_start.h"  // kLargestCoordinate
#include "codec/encoder/target_search.h"
#include "format/texture_coordinates_chunk.h"
#include "ltmc/ltmc_encoder.h"

struct ltmc_encoder {
  std::unique_ptr<ltmc::LiveEncoder> live;
  uint32_t vertex_count = 0;
  size_t face_count = 0;
  ltmc::EncoderTarget target;
  std::string message;
  int sticky_status = LTMC_OK;   // a failed open or a failed encoder: every call returns it
  int refused_status = LTMC_OK;  // a frame was refused: no more are taken, finish still ends the file
  bool finished = false;
  // Output: a callback, or a file written under a temporary name.
  ltmc_write_fn write = nullptr;
  void* user = nullptr;
  std::FILE* file = nullptr;
  std::string path, temporary;
  // The sink's: set on the coding threads, read on the caller's.
  std::atomic<bool> write_failed{false};
  std::atomic<uint64_t> bytes_written{0};

  ~ltmc_encoder() {
    live.reset();  // stops the coding threads before the output goes
    if (file) std::fclose(file);
    if (!temporary.empty()) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
    }
  }
  int fail(int status, std::string text) {
    if (sticky_status == LTMC_OK) sticky_status = status, message = std::move(text);
    return sticky_status;
  }
};

namespace {

// A temporary name beside the final one (so that the rename is atomic), unique in the process.
std::string temporary_name(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path p(path);
  return (p.parent_path() / ("." + p.filename().string() + ".partial-" + std::to_string(counter++))).string();
}

// Settings as the header promises them: 0 takes the default, LTMC_NONE (or a negative dead zone)
// means zero, and anything out of range is refused. An empty message means the settings are good.
std::string options_from(const ltmc_encoder_settings* settings, ltmc::EncoderOptions& options, uint32_t& max_delay,
                         double& realtime_fps) {
  options = {};
  max_delay = 0;
  realtime_fps = 0;
  options.threads = std::max(1u, std::thread::hardware_concurrency());
  if (!settings) {
    max_delay = options.gop_length;
    return {};
  }
  const ltmc_encoder_settings& s = *settings;
  for (uint8_t byte : s.reserved)
    if (byte != 0) return "settings: a reserved byte is not zero";
  // An integer setting: 0 the default, LTMC_NONE zero where `none_allowed`, else within lo..hi.
  std::string problem;
  auto take = [&](const char* name, int32_t value, int32_t lo, int32_t hi, bool none_allowed, auto& field) {
    if (!problem.empty() || value == 0) return;
    if (value == LTMC_NONE && none_allowed) {
      field = 0;
    } else if (value < lo || value > hi) {
      problem = std::string("settings: ") + name + " " + std::to_string(value) + " is out of range (" +
                std::to_string(lo) + " to " + std::to_string(hi) + (none_allowed ? ", or LTMC_NONE" : "") + ")";
    } else {
      field = value;
    }
  };
  auto take_count = [&](const char* name, uint32_t value, uint32_t hi, uint32_t& field) {
    if (!problem.empty() || value == 0) return;
    if (value > hi)
      problem = std::string("settings: ") + name + " " + std::to_string(value) + " is over the largest, " +
                std::to_string(hi);
    else
      field = value;
  };
  auto take_dead_zone = [&](const char* name, double value, double& field) {
    if (!problem.empty() || value == 0) return;
    if (!(value <= 0.5)) problem = std::string("settings: ") + name + " must be at most 0.5";
    field = value < 0 ? 0 : value;
  };
  take_count("gop_length", s.gop_length, 1u << 20, options.gop_length);
  take_count("clusters", s.clusters, 65536, options.clusters);
  take_count("threads", s.threads, 256, options.threads);
  take("residual_modes", s.residual_modes, 1, 64, true, options.residual_modes);
  take("mode_bits", s.mode_bits, 1, 30, false, options.mode_coefficient_step_log2);
  take("key_frame_qp", s.key_frame_qp, 1, ltmc::kMaxKeyFrameQp, false, options.key_frame_qp);
  take("extra_anchors", s.extra_anchors, 1, 4096, true, options.extra_anchors);
  take("anchor_bits", s.anchor_bits, 4, 30, false, options.anchor_step_log2);
  take("matrix_bits", s.matrix_bits, 1, 24, true, options.matrix_step_log2);
  take_dead_zone("matrix_dead_zone", s.matrix_dead_zone, options.matrix_dead_zone);
  take_dead_zone("mode_dead_zone", s.mode_dead_zone, options.mode_dead_zone);
  if (!problem.empty()) return problem;
  if (s.mode_min_energy != 0) {
    if (!(s.mode_min_energy > 0 && s.mode_min_energy <= 1e9)) return "settings: mode_min_energy must be in 0 to 1e9";
    options.mode_min_energy = s.mode_min_energy;
  }
  if (s.anchor_step != 0) {
    if (!(s.anchor_step > 0 && std::isfinite(s.anchor_step))) return "settings: anchor_step must be positive";
    options.anchor_step = s.anchor_step;
  }
  if (s.fps != 0) {
    if (!(s.fps >= 0.001f && s.fps <= 1e6f)) return "settings: fps must be in 0.001 to 1e6";
    options.frames_per_second = s.fps;
  }
  if (s.realtime_fps != 0) {
    if (!(s.realtime_fps > 0 && s.realtime_fps <= 1e6f)) return "settings: realtime_fps must be in 0 to 1e6";
    realtime_fps = s.realtime_fps;
  }
  if (s.labels > LTMC_LABELS_FRAME) return "settings: labels must be LTMC_LABELS_GOP or LTMC_LABELS_FRAME";
  options.labels_per_gop = s.labels == LTMC_LABELS_GOP;
  if (s.flags & ~(LTMC_ENCODE_NO_CUTS | LTMC_ENCODE_KEEP_FACE_ORDER)) return "settings: unknown flags";
  options.key_frames_at_cuts = (s.flags & LTMC_ENCODE_NO_CUTS) == 0;
  options.keep_face_order = (s.flags & LTMC_ENCODE_KEEP_FACE_ORDER) != 0;
  using Measure = ltmc::EncoderTarget::Measure;
  static const Measure kMeasures[] = {Measure::kNone, Measure::kKg, Measure::kNormal, Measure::kVertex, Measure::kBpvf};
  if (s.target > LTMC_TARGET_BPVF) return "settings: target must be one of LTMC_TARGET_*";
  options.target.measure = kMeasures[s.target];
  if (s.target != LTMC_TARGET_NONE) {
    if (!(s.target_value > 0 && std::isfinite(s.target_value))) return "settings: target_value must be positive";
    if (s.clusters != 0 || s.residual_modes != 0 || s.mode_bits != 0)
      return "settings: a target chooses clusters, residual_modes and mode_bits: give one or the other";
    options.target.value = s.target_value;
  } else if (s.target_value != 0) {
    return "settings: target_value without a target";
  }
  take_count("max_delay", s.max_delay, 1u << 20, max_delay);
  if (!problem.empty()) return problem;
  if (max_delay == 0) max_delay = options.gop_length;
  return {};
}

// The encoder behind a write callback (file output writes through this too).
int open_encoder(uint32_t vertex_count, const uint32_t* faces, size_t face_count, const ltmc_encoder_settings* settings,
                 ltmc_encoder* e) {
  if (vertex_count == 0) return e->fail(LTMC_ERROR_INVALID_ARGUMENT, "the mesh has no vertices");
  if (!faces || face_count == 0) return e->fail(LTMC_ERROR_INVALID_ARGUMENT, "the mesh has no faces");
  if (face_count > LTMC_MAX_FACES_LIMIT)
    return e->fail(LTMC_ERROR_INVALID_ARGUMENT, "the mesh has more faces than the format allows");
  std::vector<uint32_t> face_list(faces, faces + 3 * face_count);
  for (size_t i = 0; i < face_list.size(); ++i)
    if (face_list[i] >= vertex_count)
      return e->fail(LTMC_ERROR_INVALID_ARGUMENT, "face " + std::to_string(i / 3) + " uses vertex " +
                                                      std::to_string(face_list[i]) + ", past the " +
                                                      std::to_string(vertex_count) + " vertices");
  ltmc::EncoderOptions options;
  uint32_t max_delay = 0;
  double realtime_fps = 0;
  const std::string problem = options_from(settings, options, max_delay, realtime_fps);
  if (!problem.empty()) return e->fail(LTMC_ERROR_INVALID_ARGUMENT, problem);
  e->vertex_count = vertex_count;
  e->face_count = face_count;
  e->target = options.target;
  e->live = std::make_unique<ltmc::LiveEncoder>(options, std::move(face_list), vertex_count, max_delay,
                                                [e](const uint8_t* data, size_t size) {
                                                  if (e->write_failed) return false;
                                                  e->write_failed = e->write(e->user, data, size) != 0;
                                                  if (!e->write_failed) e->bytes_written += size;
                                                  return !e->write_failed;
                                                },
                                                realtime_fps);
  if (!e->live->error().empty()) return e->fail(LTMC_ERROR_INVALID_ARGUMENT, e->live->error());
  return LTMC_OK;
}

int write_to_file(void* user, const void* data, size_t size) {
  std::FILE* file = static_cast<std::FILE*>(user);
  return std::fwrite(data, 1, size, file) == size && std::fflush(file) == 0 ? 0 : 1;
}

// Runs `body`, turning any exception into a status on `e`.
template <typename Body>
int guarded(ltmc_encoder* e, Body body) {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    return e->fail(LTMC_ERROR_OUT_OF_MEMORY, "out of memory");
  } catch (const std::exception& x) {
    return e->fail(LTMC_ERROR_ENCODING, x.what());
  }
}

// An encoder for *out, or a status if even that cannot be made.
int new_encoder(ltmc_encoder** out) {
  if (!out) return LTMC_ERROR_INVALID_ARGUMENT;
  *out = new (std::nothrow) ltmc_encoder;
  return *out ? LTMC_OK : LTMC_ERROR_OUT_OF_MEMORY;
}

// The status for a LiveEncoder that stopped: its output failed, or a GOP could not be coded.
int stopped_status(const ltmc_encoder* e) { return e->write_failed ? LTMC_ERROR_IO : LTMC_ERROR_ENCODING; }

}  // namespace

extern "C" {

void ltmc_encoder_default_settings(ltmc_encoder_settings* settings) {
  if (settings) *settings = ltmc_encoder_settings{};
}

int ltmc_encoder_open(uint32_t vertex_count, const uint32_t* faces, size_t face_count,
                      const ltmc_encoder_settings* settings, ltmc_write_fn write, void* user, ltmc_encoder** out) {
  const int made = new_encoder(out);
  if (made != LTMC_OK) return made;
  ltmc_encoder* e = *out;
  return guarded(e, [&] {
    if (!write) return e->fail(LTMC_ERROR_INVALID_ARGUMENT, "no write function");
    e->write = write;
    e->user = user;
    return open_encoder(vertex_count, faces, face_count, settings, e);
  });
}

int ltmc_encoder_open_file(const char* path, uint32_t vertex_count, const uint32_t* faces, size_t face_count,
                           const ltmc_encoder_settings* settings, ltmc_encoder** out) {
  const int made = new_encoder(out);
  if (made != LTMC_OK) return made;
  ltmc_encoder* e = *out;
  return guarded(e, [&] {
    if (!path || !*path) return e->fail(LTMC_ERROR_INVALID_ARGUMENT, "no output path");
    e->path = path;
    std::error_code ec;
    if (std::filesystem::is_directory(e->path, ec)) return e->fail(LTMC_ERROR_IO, e->path + ": is a folder");
    const int status = open_encoder(vertex_count, faces, face_count, settings, e);
    if (status != LTMC_OK) return status;
    e->temporary = temporary_name(e->path);
    e->file = std::fopen(e->temporary.c_str(), "wb");
    if (!e->file) {
      e->temporary.clear();
      return e->fail(LTMC_ERROR_IO, e->path + ": cannot open for writing");
    }
    e->write = write_to_file;
    e->user = e->file;
    return LTMC_OK;
  });
}

int ltmc_encoder_set_uvs(ltmc_encoder* e, const float* uv, size_t count, uint32_t bits) {
  if (!e) return LTMC_ERROR_INVALID_ARGUMENT;
  if (e->sticky_status != LTMC_OK) return e->sticky_status;
  if (e->finished || e->live->frames_added() > 0) {
    e->message = "set_uvs: texture coordinates must come before the first frame";
    return LTMC_ERROR_STATE;
  }
  return guarded(e, [&] {
    const size_t needed = 6 * e->face_count;
    if (!uv || count != needed) {
      e->message = "set_uvs: " + std::to_string(count) + " values, not " + std::to_string(needed) +
                   " (u v per corner of the faces)";
      return LTMC_ERROR_INVALID_ARGUMENT;
    }
    if (bits > uint32_t(ltmc::format::kMaxTextureCoordinateBits)) {
      e->message = "set_uvs: bits " + std::to_string(bits) + " above " +
                   std::to_string(ltmc::format::kMaxTextureCoordinateBits);
      return LTMC_ERROR_INVALID_ARGUMENT;
    }
    for (size_t i = 0; i < count; ++i)
      if (!std::isfinite(uv[i])) {
        e->message = "set_uvs: the value for corner " + std::to_string(i / 2) + " is not finite";
        return LTMC_ERROR_INVALID_ARGUMENT;
      }
    e->live->set_texture_coordinates(std::vector<double>(uv, uv + count), bits == 0 ? 12 : int(bits));
    return LTMC_OK;
  });
}

int ltmc_encoder_push_frame(ltmc_encoder* e, const float* xyz, size_t count) {
  if (!e) return LTMC_ERROR_INVALID_ARGUMENT;
  if (e->sticky_status != LTMC_OK) return e->sticky_status;
  if (e->finished) return LTMC_ERROR_STATE;
  if (e->refused_status != LTMC_OK) return e->refused_status;
  return guarded(e, [&] {
    const uint32_t t = e->live->frames_added();
    if (!xyz || count != 3 * size_t(e->vertex_count)) {
      e->message = "frame " + std::to_string(t) + " has " + std::to_string(count) + " coordinates, not " +
                   std::to_string(3 * size_t(e->vertex_count)) + " (3 per vertex)";
      return e->refused_status = LTMC_ERROR_INVALID_ARGUMENT;
    }
    bool in_range = true;  // finite, and within what the encoder takes (check_frame)
    for (size_t i = 0; i < count && in_range; ++i)
      in_range = std::isfinite(xyz[i]) && std::fabs(xyz[i]) <= ltmc::kLargestCoordinate;
    if (e->live->add_frame(std::vector<double>(xyz, xyz + count))) return LTMC_OK;
    e->message = e->live->error();
    if (!in_range) return e->refused_status = LTMC_ERROR_INVALID_ARGUMENT;  // the file goes on to finish
    return e->fail(stopped_status(e), e->live->error());
  });
}

int ltmc_encoder_finish(ltmc_encoder* e) {
  if (!e) return LTMC_ERROR_INVALID_ARGUMENT;
  if (e->finished) return LTMC_ERROR_STATE;
  e->finished = true;
  if (e->sticky_status != LTMC_OK && !e->live) return e->sticky_status;  // a failed open
  return guarded(e, [&] {
    if (e->live->frames_added() == 0) {
      e->live.reset();  // nothing is written: a file path is left as it was
      return e->fail(e->refused_status != LTMC_OK ? e->refused_status : LTMC_ERROR_STATE,
                     e->message.empty() ? "no frame was pushed" : e->message);
    }
    const bool finished = e->live->finish();
    const std::string live_error = e->live->error();
    if (e->file) {
      const bool closed = std::fclose(e->file) == 0;
      e->file = nullptr;
      if (!closed) e->write_failed = true;
    }
    if (!e->write_failed && e->live->frames_sent() > 0 && !e->temporary.empty()) {
      std::error_code ec;
      std::filesystem::rename(e->temporary, e->path, ec);
      if (ec) return e->fail(LTMC_ERROR_IO, e->path + ": cannot move the output into place: " + ec.message());
      e->temporary.clear();
    }
    if (e->write_failed) return e->fail(LTMC_ERROR_IO, (e->path.empty() ? "the output" : e->path) + ": write error");
    // A GOP that could not be coded says more than a refused frame after it: the frames it held
    // are not in the file.
    if (!finished) return e->fail(LTMC_ERROR_ENCODING, live_error);
    if (e->refused_status != LTMC_OK) return e->refused_status;
    return LTMC_OK;
  });
}

int ltmc_encoder_get_stats(const ltmc_encoder* e, ltmc_encoder_stats* stats) {
  if (!e || !stats) return LTMC_ERROR_INVALID_ARGUMENT;
  *stats = ltmc_encoder_stats{};
  if (!e->live) return e->sticky_status != LTMC_OK ? e->sticky_status : LTMC_OK;
  try {
    const ltmc::PartSizes sizes = e->live->sizes();
    stats->bytes_written = e->bytes_written;
    stats->key_frame_bytes = sizes.key_frames;
    stats->connectivity_bytes = sizes.connectivity;
    stats->label_bytes = sizes.labels;
    stats->matrix_bytes = sizes.matrices;
    stats->anchor_bytes = sizes.anchors;
    stats->mode_bytes = sizes.modes;
    stats->container_bytes = sizes.container;
    stats->uv_bytes = sizes.texture_coordinates;
    stats->frames_pushed = e->live->frames_added();
    stats->frames_written = e->live->frames_sent();
    const std::vector<ltmc::GopRecord> gops = e->live->gop_records();
    stats->gops_written = uint32_t(gops.size());
    for (const ltmc::GopRecord& g : gops) {
      if (g.target_met) continue;
      ++stats->gops_missing_target;
      stats->farthest_figure = std::max(
          stats->farthest_figure, ltmc::target_figure(e->target, g.errors, g.bytes.total(), e->vertex_count, g.frames));
    }
    for (const ltmc::GopPace& p : e->live->gop_paces()) {
      if (p.late()) ++stats->gops_late;
      stats->lowest_effort = std::max(stats->lowest_effort, uint32_t(p.effort));
      stats->largest_lag_seconds = std::max(stats->largest_lag_seconds, p.lag_seconds);
    }
  } catch (const std::bad_alloc&) {
    return LTMC_ERROR_OUT_OF_MEMORY;
  }
  return LTMC_OK;
}

int ltmc_encoder_get_gop(const ltmc_encoder* e, uint32_t index, ltmc_encoder_gop* gop) {
  if (!e || !gop) return LTMC_ERROR_INVALID_ARGUMENT;
  *gop = ltmc_encoder_gop{};
  if (!e->live) return LTMC_ERROR_INVALID_ARGUMENT;
  try {
    const std::vector<ltmc::GopRecord> gops = e->live->gop_records();
    if (index >= gops.size()) return LTMC_ERROR_INVALID_ARGUMENT;
    const ltmc::GopRecord& g = gops[index];
    gop->first_frame = g.first_frame;
    gop->frames = g.frames;
    gop->bytes = g.bytes.total();
    gop->target_met = g.target_met ? 1 : 0;
    if (e->target.measure != ltmc::EncoderTarget::Measure::kNone)
      gop->figure = ltmc::target_figure(e->target, g.errors, g.bytes.total(), e->vertex_count, g.frames);
    // The pace of the GOP placed that this one (a piece, if it was split) belongs to.
    for (const ltmc::GopPace& p : e->live->gop_paces())
      if (p.first_frame <= g.first_frame && g.first_frame < p.first_frame + p.frames) {
        gop->search_effort = uint32_t(p.effort);
        gop->lag_seconds = float(p.lag_seconds);
      }
  } catch (const std::bad_alloc&) {
    return LTMC_ERROR_OUT_OF_MEMORY;
  }
  return LTMC_OK;
}

const char* ltmc_encoder_error_message(const ltmc_encoder* e) { return e ? e->message.c_str() : ""; }

void ltmc_encoder_close(ltmc_encoder* e) { delete e; }

}  // extern "C"
