// ltmc-enc INPUT -o OUT.ltmc [--gop N] [--clusters K] [--key-qp B] [--frames A:B] [--threads N] [--report R.json] [-y]
// ltmc-enc - --rest MESH.obj -o OUT.ltmc|- [--max-delay N] [--realtime FPS] ...   raw float32 frames from stdin, coded as they come
// ltmc-enc INPUT --count-frames [--rest MESH.obj]                      the input's frame count, for scripts cutting pieces
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <CLI/CLI.hpp>
#include <cstdio>
#include <chrono>
#include <filesystem>
#include <optional>
#include <thread>

#include "app_common.h"
#include "codec/encoder/segment_encoding.h"
#include "codec/encoder/sequence_encoder.h"
#include "decoded_error.h"
#include "encode_report.h"
#include "ltmc/ltmc_encoder.h"
#include "mesh_file.h"
#include "raw_frame_reader.h"

namespace {

// --memory-limit's bytes: a count with an optional K, M or G (powers of 1024; 0: no limit). False
// if it is not one.
bool parse_memory_size(const std::string& text, uint64_t& bytes) {
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return false;
  }
  std::string suffix = text.substr(used);
  if (suffix.size() == 3 && (suffix[1] == 'i' || suffix[1] == 'I') && (suffix[2] == 'B' || suffix[2] == 'b'))
    suffix.resize(1);  // KiB, MiB, GiB
  else if (suffix.size() == 2 && (suffix[1] == 'B' || suffix[1] == 'b'))
    suffix.resize(1);  // KB, MB, GB
  double scale = 1;
  if (suffix == "K" || suffix == "k")
    scale = 1024.0;
  else if (suffix == "M" || suffix == "m")
    scale = 1024.0 * 1024;
  else if (suffix == "G" || suffix == "g")
    scale = 1024.0 * 1024 * 1024;
  else if (!suffix.empty())
    return false;
  const double total = value * scale;
  if (!(total >= 0 && total < 0x1p63)) return false;
  bytes = uint64_t(total);
  return true;
}

// The machine's available memory: /proc/meminfo's MemAvailable, else the free pages; 0 if unknown.
uint64_t available_memory() {
  if (std::FILE* meminfo = std::fopen("/proc/meminfo", "r")) {
    char line[256];
    unsigned long long kib = 0;
    bool found = false;
    while (!found && std::fgets(line, sizeof line, meminfo))
      found = std::sscanf(line, "MemAvailable: %llu kB", &kib) == 1;
    std::fclose(meminfo);
    if (found) return uint64_t(kib) * 1024;
  }
#if defined(_SC_AVPHYS_PAGES) && defined(_SC_PAGESIZE)
  const long pages = sysconf(_SC_AVPHYS_PAGES), page_size = sysconf(_SC_PAGESIZE);
  if (pages > 0 && page_size > 0) return uint64_t(pages) * uint64_t(page_size);
#endif
  return 0;
}

// The file's size by part, on `out` (stderr when the file itself goes to stdout).
void print_summary(std::FILE* out, const std::string& output, uint32_t frames, uint32_t vertex_count,
                   size_t face_count, const ltmc::PartSizes& sizes,
                   const std::vector<ltmc::SegmentInput>& segments = {}) {
  double vertex_frames = double(vertex_count) * frames;
  auto line = [&](const char* name, uint64_t bytes_of_part) {
    std::fprintf(out, "  %-13s %10llu bytes  %7.3f bpvf\n", name, static_cast<unsigned long long>(bytes_of_part),
                 8.0 * double(bytes_of_part) / vertex_frames);
  };
  if (segments.size() > 1) {  // bpvf over each segment's vertices
    vertex_frames = 0;
    uint32_t fewest = UINT32_MAX, most = 0;
    for (const ltmc::SegmentInput& segment : segments) {
      vertex_frames += double(segment.vertex_count) * segment.frame_count;
      fewest = std::min(fewest, segment.vertex_count);
      most = std::max(most, segment.vertex_count);
    }
    std::fprintf(out, "%s: %u frames in %zu segments, %u to %u vertices\n", output == "-" ? "stdout" : output.c_str(),
                 frames, segments.size(), fewest, most);
  } else {
    std::fprintf(out, "%s: %u frames, %u vertices, %zu faces\n", output == "-" ? "stdout" : output.c_str(), frames,
                 vertex_count, face_count);
  }
  line("key frames", sizes.key_frames);
  line("connectivity", sizes.connectivity);
  line("labels", sizes.labels);
  line("matrices", sizes.matrices);
  line("anchors", sizes.anchors);
  line("modes", sizes.modes);
  line("container", sizes.container);
  if (sizes.texture_coordinates > 0) line("uvs", sizes.texture_coordinates);
  line("total", sizes.total());
}

// A GOP that missed a target: where it starts, and the figure it reached at its nearest.
struct MissedGop {
  uint32_t first_frame;
  double figure;
};

// A target that some GOP cannot reach: it took the nearest, its finest setting. One line says so.
void report_missed_target(const std::string& target_text, const std::vector<MissedGop>& missed_gops) {
  if (missed_gops.empty()) return;
  std::string missed;
  double nearest = 0;  // the farthest of the missed GOPs' figures
  for (const MissedGop& g : missed_gops) {
    missed += (missed.empty() ? "" : ", ") + std::to_string(g.first_frame);
    nearest = std::max(nearest, g.figure);
  }
  std::fprintf(stderr,
               "ltmc-enc: --target %s is out of reach for the GOPs at frames %s, which reach %.4g at their nearest\n",
               target_text.c_str(), missed.c_str(), nearest);
}

std::vector<MissedGop> missed_gops(const ltmc::EncoderTarget& target, const std::vector<ltmc::GopRecord>& gops,
                                   uint32_t vertex_count) {
  std::vector<MissedGop> missed;
  for (const ltmc::GopRecord& g : gops)
    if (!g.target_met)
      missed.push_back({g.first_frame, ltmc::target_figure(target, g.errors, g.bytes.total(), vertex_count, g.frames)});
  return missed;
}

// The encoder API's settings for the options ltmc-enc parsed (every field given, zero as LTMC_NONE
// or a negative dead zone). With a target, what it chooses is left to it.
ltmc_encoder_settings encoder_settings(const ltmc::EncoderOptions& options, uint32_t max_delay, double realtime_fps) {
  ltmc_encoder_settings s;
  ltmc_encoder_default_settings(&s);
  auto or_none = [](int value) { return value == 0 ? int32_t(LTMC_NONE) : int32_t(value); };
  using Measure = ltmc::EncoderTarget::Measure;
  const bool with_target = options.target.measure != Measure::kNone;
  s.target = options.target.measure == Measure::kKg       ? LTMC_TARGET_KG
             : options.target.measure == Measure::kNormal ? LTMC_TARGET_NORMAL
             : options.target.measure == Measure::kVertex ? LTMC_TARGET_VERTEX
             : options.target.measure == Measure::kBpvf   ? LTMC_TARGET_BPVF
                                                          : LTMC_TARGET_NONE;
  s.target_value = with_target ? options.target.value : 0;
  s.gop_length = options.gop_length;
  s.max_delay = max_delay;
  s.realtime_fps = float(realtime_fps);
  s.threads = options.threads;
  if (!with_target) {
    s.clusters = options.clusters;
    s.residual_modes = or_none(int(options.residual_modes));
    s.mode_bits = options.mode_coefficient_step_log2;
  }
  s.key_frame_qp = options.key_frame_qp;
  s.extra_anchors = or_none(int(options.extra_anchors));
  s.anchor_bits = options.anchor_step_log2;
  s.matrix_bits = or_none(options.matrix_step_log2);
  s.matrix_dead_zone = options.matrix_dead_zone == 0 ? -1 : options.matrix_dead_zone;
  s.mode_dead_zone = options.mode_dead_zone == 0 ? -1 : options.mode_dead_zone;
  s.mode_min_energy = options.mode_min_energy;
  s.fps = options.frames_per_second;
  s.labels = options.labels_per_gop ? LTMC_LABELS_GOP : LTMC_LABELS_FRAME;
  s.flags = (options.key_frames_at_cuts ? 0u : LTMC_ENCODE_NO_CUTS) |
            (options.keep_face_order ? LTMC_ENCODE_KEEP_FACE_ORDER : 0u);
  return s;
}

// The file's bytes go to `out`, flushed at each GOP; a write error is remembered.
struct LiveOutput {
  std::FILE* out;
  bool failed = false;
  static int write(void* user, const void* data, size_t size) {
    LiveOutput& o = *static_cast<LiveOutput*>(user);
    o.failed = o.failed || std::fwrite(data, 1, size, o.out) != size || std::fflush(o.out) != 0;
    return o.failed ? 1 : 0;
  }
};

using EncoderHandle = std::unique_ptr<ltmc_encoder, void (*)(ltmc_encoder*)>;

// --realtime: how the groups of frames kept pace, one line on `out` for the summary; and one on
// stderr if some came out later than their budget (the encoder fell behind the input there).
void report_realtime(std::FILE* out, ltmc_encoder* encoder, const ltmc_encoder_stats& stats, double realtime_fps) {
  uint32_t fewest = 3, most = 0;  // search efforts: 0 the whole search, 3 the fewest settings
  for (uint32_t g = 0; g < stats.gops_written; ++g) {
    ltmc_encoder_gop gop;
    if (ltmc_encoder_get_gop(encoder, g, &gop) != LTMC_OK) continue;
    fewest = std::min(fewest, gop.search_effort);
    most = std::max(most, gop.search_effort);
  }
  std::fprintf(out, "  realtime      %g fps: %s, search effort %u to %u of 3, a group out at most %.2f s after its last frame\n",
               realtime_fps, stats.gops_late == 0 ? "kept up" : "fell behind", std::min(fewest, most), most,
               stats.largest_lag_seconds);
  if (stats.gops_late > 0)
    std::fprintf(stderr,
                 "ltmc-enc: --realtime %g could not keep up: %u groups of frames came out later than their "
                 "frames' time allows (at worst %.2f s after their last frame, at search effort %u of 3)\n",
                 realtime_fps, stats.gops_late, stats.largest_lag_seconds, stats.lowest_effort);
}

// ltmc-enc -: frames from standard input as a live producer writes them, each GOP's chunks
// written (and flushed) as soon as it is coded, through the encoder's C API (ltmc/ltmc_encoder.h).
// When the input stops early (inside a frame, or at a bad frame) the file still ends properly with
// the frames before, and the run fails with one line.
int encode_live(const ltmc::EncoderOptions& options, const std::string& rest, const std::string& output,
                bool overwrite, uint32_t max_delay, double realtime_fps, const std::string& target_text,
                bool with_texture_coordinates) {
  if (rest.empty()) throw std::runtime_error("live input (-) needs --rest MESH.obj for the faces and vertex count");
  ltmc::meshio::MeshData mesh = ltmc::meshio::read_mesh(rest);
  if (mesh.face_count() == 0) throw std::runtime_error(rest + ": the mesh has no faces");
  const uint32_t vertex_count = uint32_t(mesh.vertex_count());
  const bool to_stdout = output == "-";
  if (!to_stdout && !overwrite && std::filesystem::exists(output))
    throw std::runtime_error(output + ": exists (use -y to overwrite)");
  std::optional<ltmc::app::PendingOutput> pending;
  LiveOutput sink{stdout};
  if (!to_stdout) {
    pending.emplace(output);
    sink.out = std::fopen(pending->temporary_path().c_str(), "wb");
    if (!sink.out) throw std::runtime_error(output + ": cannot open for writing");
  }
  const ltmc_encoder_settings settings = encoder_settings(options, max_delay, realtime_fps);
  ltmc_encoder* opened = nullptr;
  const int open_status = ltmc_encoder_open(vertex_count, mesh.faces.data(), mesh.face_count(), &settings,
                                            &LiveOutput::write, &sink, &opened);
  EncoderHandle encoder(opened, &ltmc_encoder_close);
  if (open_status != LTMC_OK)
    throw std::runtime_error(encoder ? ltmc_encoder_error_message(encoder.get()) : "out of memory");
  if (with_texture_coordinates && !mesh.corner_uvs.empty()) {  // the rest mesh's, sent with frame 0
    const std::vector<float> uvs(mesh.corner_uvs.begin(), mesh.corner_uvs.end());
    if (ltmc_encoder_set_uvs(encoder.get(), uvs.data(), uvs.size(), uint32_t(options.texture_coordinate_bits)) !=
        LTMC_OK)
      throw std::runtime_error(ltmc_encoder_error_message(encoder.get()));
  }
  ltmc::app::RawFrameReader reader(stdin, vertex_count);
  std::string stopped;  // why the input stopped early
  std::vector<double> xyz;
  std::vector<float> frame;
  for (uint32_t t = 0;; ++t) {
    const ltmc::app::RawFrameReader::Result result = reader.next(xyz);
    if (result == ltmc::app::RawFrameReader::Result::kEnd) break;
    if (result == ltmc::app::RawFrameReader::Result::kPartial) {
      stopped = "standard input ended " + std::to_string(reader.partial_bytes()) + " bytes into frame " +
                std::to_string(t) + ", which takes " + std::to_string(reader.frame_bytes());
      break;
    }
    if (result == ltmc::app::RawFrameReader::Result::kError) {
      stopped = "standard input: read error in frame " + std::to_string(t);
      break;
    }
    frame.assign(xyz.begin(), xyz.end());  // the float32 values read, exactly
    if (ltmc_encoder_push_frame(encoder.get(), frame.data(), frame.size()) != LTMC_OK) {
      stopped = ltmc_encoder_error_message(encoder.get());
      break;
    }
  }
  const int finish_status = ltmc_encoder_finish(encoder.get());
  const std::string finish_error = ltmc_encoder_error_message(encoder.get());
  ltmc_encoder_stats stats;
  ltmc_encoder_get_stats(encoder.get(), &stats);
  if (!to_stdout && std::fclose(sink.out) != 0) sink.failed = true;
  const std::string name = to_stdout ? "stdout" : output;
  if (sink.failed) throw std::runtime_error(name + ": write error");
  if (stats.frames_written == 0)
    throw std::runtime_error(!stopped.empty()             ? stopped
                             : stats.frames_pushed == 0 ? std::string("standard input held no frame")
                                                          : finish_error);
  if (pending) pending->commit(overwrite);
  if (!stopped.empty() || finish_status != LTMC_OK) {
    std::fprintf(stderr, "ltmc-enc: %s; %s ends after frame %u\n", (stopped.empty() ? finish_error : stopped).c_str(),
                 name.c_str(), stats.frames_written - 1);
    return 1;
  }
  if (!target_text.empty()) {
    std::vector<MissedGop> missed;
    for (uint32_t g = 0; g < stats.gops_written; ++g) {
      ltmc_encoder_gop gop;
      if (ltmc_encoder_get_gop(encoder.get(), g, &gop) == LTMC_OK && !gop.target_met)
        missed.push_back({gop.first_frame, gop.figure});
    }
    report_missed_target(target_text, missed);
  }
  ltmc::PartSizes sizes;
  sizes.key_frames = stats.key_frame_bytes;
  sizes.connectivity = stats.connectivity_bytes;
  sizes.labels = stats.label_bytes;
  sizes.matrices = stats.matrix_bytes;
  sizes.anchors = stats.anchor_bytes;
  sizes.modes = stats.mode_bytes;
  sizes.container = stats.container_bytes;
  sizes.texture_coordinates = stats.uv_bytes;
  print_summary(to_stdout ? stderr : stdout, output, stats.frames_written, vertex_count, mesh.face_count(), sizes);
  if (realtime_fps > 0) report_realtime(to_stdout ? stderr : stdout, encoder.get(), stats, realtime_fps);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
#if defined(__GLIBC__)
  // The encoder allocates and frees buffers of megabytes over and over (a GOP's residuals, each
  // candidate's modes with a target). By default glibc gives each back to the kernel and faults it
  // in again when it is next needed, a sixth of the time of a target search on crane. Keep them.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
  CLI::App cli{"Encode a folder of mesh frames (.obj/.ply) into one .ltmc file."};
  std::string input, output;
  bool overwrite = false;
  ltmc::EncoderOptions options;
  std::string rest;
  cli.add_option("INPUT", input,
                 "folder of .obj or .ply frames (natural order), a printf pattern like f_%04d.obj, a .pc2/.mdd "
                 "point cache, or - for live input: raw float32 x y z per vertex, frame after frame, on stdin "
                 "(with --rest), each GOP written as soon as it is coded")
      ->required();
  cli.add_option("--rest", rest,
                 "for a point cache or live input (-): the mesh (.obj/.ply) giving the faces, same vertex order");
  auto* output_option = cli.add_option("-o,--output", output, "the .ltmc file to write, or - for stdout");
  bool count_frames = false;
  cli.add_flag("--count-frames", count_frames,
               "print the input's frame count (what --frames A:B counts in) and exit, encoding nothing; for scripts "
               "that cut the input into pieces")
      ->excludes(output_option);
  uint32_t max_delay = 0;
  auto* max_delay_option =
      cli.add_option("--max-delay", max_delay,
                     "live input (-): frames held at most before coding (the delay), so a GOP every min(--gop, N) "
                     "frames; from 1.5 --gop on, the GOPs of a whole-file encode (default: --gop)")
          ->check(CLI::Range(1u, 1u << 20));
  double realtime_fps = 0;
  auto* realtime_option =
      cli.add_option("--realtime", realtime_fps,
                     "live input (-): keep up with frames arriving at FPS per second: with --target, each group's "
                     "search tries fewer settings while groups take longer than their frames' time allows (never a "
                     "lower target), and one line says if it still fell behind. The bytes then depend on the "
                     "machine's speed and load, unlike those of every other encode")
          ->type_name("FPS");
  cli.add_option("--gop", options.gop_length, "frames per group: a key frame every N frames")
      ->check(CLI::Range(1u, 1u << 20))
      ->capture_default_str();
  cli.add_option("--clusters", options.clusters, "k-means clusters per intermediate frame")
      ->check(CLI::Range(1u, 65536u))
      ->capture_default_str();
  cli.add_option("--key-qp", options.key_frame_qp,
                 "Draco position quantisation bits for key frames (default: 11 with --labels gop, 14 with --labels frame)")
      ->check(CLI::Range(1, ltmc::kMaxKeyFrameQp));
  cli.add_option("--anchors", options.extra_anchors, "anchors spread over the mesh beyond the required ones")
      ->check(CLI::Range(0u, 4096u))
      ->capture_default_str();
  cli.add_option("--anchor-bits", options.anchor_step_log2,
                 "anchor positions are quantised to steps of (first frame's bounding-box diagonal) * 2^-B")
      ->check(CLI::Range(4, 30))
      ->capture_default_str();
  cli.add_option("--matrix-dead-zone", options.matrix_dead_zone,
                 "matrix residuals within 0.5 + Z steps of the prediction are sent as zero")
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  cli.add_option("--matrix-bits", options.matrix_step_log2, "cluster matrices are quantised to steps of 2^-B")
      ->check(CLI::Range(0, 24))
      ->capture_default_str();
  cli.add_option("--modes", options.residual_modes,
                 "residual modes per GOP: a low-rank correction of what the clusters miss (0: none)")
      ->check(CLI::Range(0u, 64u))
      ->capture_default_str();
  cli.add_option("--mode-bits", options.mode_coefficient_step_log2,
                 "mode coefficients are quantised to steps of (first frame's bounding-box diagonal) * 2^-B")
      ->check(CLI::Range(1, 30))
      ->capture_default_str();
  cli.add_option("--mode-dead-zone", options.mode_dead_zone,
                 "mode coefficients within 0.5 + Z steps of their neighbours' mean are sent as that mean")
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  cli.add_option("--mode-min-energy", options.mode_min_energy,
                 "send only the modes whose coefficients carry more than E squared steps per vertex")
      ->check(CLI::Range(0.0, 1e9))
      ->capture_default_str();
  bool no_cuts = false;
  cli.add_flag("--no-cuts", no_cuts,
               "key frames only every --gop frames, not also where the input cuts to another pose");
  cli.add_flag("--keep-face-order", options.keep_face_order,
               "keep the input's face order (a coded face list) instead of the first key frame's, which costs nothing");
  std::string vertex_order = "input";
  cli.add_option("--vertex-order", vertex_order,
                 "input: the decoder gives the input's vertex order; key-frame: each segment's vertices in its first "
                 "key frame's order, which saves the vertex map, for content whose vertex order carries nothing (a "
                 "remesh with a new mesh every frame)")
      ->check(CLI::IsMember({"input", "key-frame"}))
      ->capture_default_str();
  auto* fps_option = cli.add_option("--fps", options.frames_per_second, "frame rate recorded in the file (an MDD's own by default)")
      ->check(CLI::Range(0.001, 1e6))
      ->capture_default_str();
  std::string labels = "gop";
  cli.add_option("--labels", labels, "gop: one clustering per GOP on each face's trajectory; frame: the paper's, every frame")
      ->check(CLI::IsMember({"gop", "frame"}))
      ->capture_default_str();
  uint32_t threads = 0;
  cli.add_option("--threads", threads, "GOPs encoded at once (0: one per core); the bytes are the same for any number")
      ->check(CLI::Range(0u, 256u))
      ->capture_default_str();
  std::string report;
  cli.add_option("--report", report,
                 "also decode the result and write a JSON report: errors, and per frame its clusters, bytes per part "
                 "and errors");
  std::string frame_range;
  auto* frames_option =
      cli.add_option("--frames", frame_range,
                     "A:B: only frames A..B (inclusive, from 0), as a file of its own that ltmc-cat can join to the "
                     "pieces before and after it (same options, anchor step of the whole input's frame 0)");
  std::string mode;
  cli.add_option("--mode", mode,
                 "paper: the paper's setting, a new clustering every frame (--labels frame), no residual modes, "
                 "256 clusters (explicit options still win)")
      ->check(CLI::IsMember({"paper"}));
  std::string target;
  cli.add_option("--target", target,
                 "kg=P (KG error in percent), normal=D (mean normal error in degrees), vertex=E (largest vertex "
                 "error in mean edge lengths) or bpvf=B: each GOP chooses its clusters, mode step and residual modes "
                 "to meet it (instead of --clusters, --mode-bits, --modes)");
  std::string uv_policy = "check";
  cli.add_option("--uv", uv_policy,
                 "texture coordinates (OBJ vt, PLY texcoord / s t / u v), sent once: check: the first frame's, "
                 "and any later frame that has some must carry the same; first: the first frame's, later ones "
                 "unread; none: leave them out")
      ->check(CLI::IsMember({"check", "first", "none"}))
      ->capture_default_str();
  cli.add_option("--uv-bits", options.texture_coordinate_bits,
                 "texture coordinates are quantised to 2^B - 1 steps over their range in u and in v "
                 "(12: 1/4095 of the unit square)")
      ->check(CLI::Range(1, 24))
      ->capture_default_str();
  std::string memory_limit;
  cli.add_option("--memory-limit", memory_limit,
                 "the most memory the encode may take: bytes, or with K, M or G (powers of 1024), 0 for no limit "
                 "(default: the machine's available memory). What the GOPs need is estimated before any is coded: "
                 "fewer GOPs are then coded at once (the same bytes), or else shorter GOPs (one line on stderr says "
                 "so), and an input that does not fit even so is refused with the need and the limit")
      ->type_name("SIZE");
  cli.add_flag("-y,--overwrite", overwrite, "replace OUT if it exists");
  CLI11_PARSE(cli, argc, argv);
  if (output.empty() && !count_frames) {
    std::fprintf(stderr, "ltmc-enc: give -o OUT.ltmc (or - for stdout)\n");
    return 2;
  }
  if (!target.empty()) {
    std::string problem = ltmc::app::parse_target(target, options.target);
    for (const char* chosen : {"--clusters", "--mode-bits", "--modes", "--mode"})
      if (problem.empty() && cli.get_option(chosen)->count() > 0)
        problem = std::string("--target chooses what ") + chosen + " sets: give one or the other";
    if (!problem.empty()) {
      std::fprintf(stderr, "ltmc-enc: %s\n", problem.c_str());
      return 2;
    }
  }
  options.labels_per_gop = labels == "gop";
  options.key_frames_at_cuts = !no_cuts;
  options.key_frame_vertex_order = vertex_order == "key-frame";
  if (mode == "paper") {
    const uint32_t modes = options.residual_modes;
    ltmc::use_paper_setting(options);
    if (cli.get_option("--modes")->count() > 0) options.residual_modes = modes;
    if (cli.get_option("--labels")->count() > 0) options.labels_per_gop = labels == "gop";
    if (cli.get_option("--clusters")->count() == 0) options.clusters = 256;
  }
  options.threads = threads ? threads : std::max(1u, std::thread::hardware_concurrency());
  if (!memory_limit.empty()) {
    if (!parse_memory_size(memory_limit, options.memory_limit)) {
      std::fprintf(stderr, "ltmc-enc: --memory-limit %s: give bytes, or a size like 512M or 8G (0: no limit)\n",
                   memory_limit.c_str());
      return 2;
    }
  } else {
    options.memory_limit = available_memory();
  }
  options.notify = [](const std::string& note) { std::fprintf(stderr, "ltmc-enc: %s\n", note.c_str()); };

  try {
    if (realtime_option->count() > 0) {
      if (input != "-") throw std::runtime_error("--realtime is for live input (-)");
      if (!(realtime_fps > 0 && realtime_fps <= 1e6))
        throw std::runtime_error("--realtime FPS must be a frame rate above 0 (at most 1e6)");
    }
    if (input == "-") {
      for (const char* whole_input_only : {"--report", "--frames", "--count-frames"})
        if (cli.get_option(whole_input_only)->count() > 0)
          throw std::runtime_error(std::string(whole_input_only) + " needs a whole input, not live input (-)");
      return encode_live(options, rest, output, overwrite,
                         max_delay_option->count() > 0 ? max_delay : options.gop_length, realtime_fps, target,
                         uv_policy != "none");
    }
    if (max_delay_option->count() > 0) throw std::runtime_error("--max-delay is for live input (-)");
    if (!count_frames && output != "-" && !overwrite && std::filesystem::exists(output))
      throw std::runtime_error(output + ": exists (use -y to overwrite)");
    ltmc::app::MeshSequence sequence = ltmc::app::open_mesh_sequence(input, rest);
    if (count_frames) {
      std::printf("%u\n", sequence.frame_count);
      return 0;
    }
    if (uv_policy == "none") sequence.corner_uvs.clear();
    sequence.texture_coordinates_checked = uv_policy == "check";
    if (!sequence.corner_uvs.empty())
      options.texture_coordinates = std::make_shared<const std::vector<double>>(sequence.corner_uvs);
    const bool piece_only = frames_option->count() > 0;
    const ltmc::app::FrameRange range = piece_only ? ltmc::app::parse_frame_range(frame_range, sequence.frame_count)
                                                   : ltmc::app::FrameRange{0, sequence.frame_count - 1};
    const uint32_t frames = range.count();
    // Where the topology changes, a segment starts (format 1.8); a sequence of one mesh is one.
    ltmc::app::find_segments(sequence, uv_policy != "none", range.first, range.last);
    ltmc::FrameSource whole = ltmc::app::mesh_frame_source(sequence);
    // The segments within the range, their frames counted from its first. A piece takes its
    // segments' anchor steps from their first frames in the whole input, so that the pieces of a
    // segment have the same sequence header and join without a segment at each join.
    std::vector<ltmc::SegmentInput> segments;
    for (size_t s = 0; s < sequence.segments.size(); ++s) {
      const ltmc::app::MeshSequence::Segment& in = sequence.segments[s];
      const uint32_t end = s + 1 < sequence.segments.size() ? sequence.segments[s + 1].first_frame : range.last + 1;
      const uint32_t first = in.first_frame, last = end - 1;
      ltmc::SegmentInput segment;
      segment.first_frame = first - range.first;
      segment.frame_count = last - first + 1;
      segment.vertex_count = in.vertex_count;
      segment.faces = in.faces;
      if (!in.corner_uvs.empty()) segment.texture_coordinates = std::make_shared<const std::vector<double>>(in.corner_uvs);
      if (piece_only) {
        std::vector<double> first_frame;
        std::string error;
        if (sequence.cache || in.anchor_frame == range.first) {
          if (!whole(in.anchor_frame, first_frame, error)) throw std::runtime_error(error);
        } else {  // a frame before the piece: its mesh is this segment's, as find_segments found
          first_frame = ltmc::meshio::read_mesh(sequence.files.at(in.anchor_frame)).positions;
        }
        segment.anchor_step = ltmc::default_anchor_step(first_frame, options.anchor_step_log2);
      }
      segments.push_back(std::move(segment));
    }
    if (segments.size() > 1 && !report.empty())
      throw std::runtime_error("--report: the input's topology changes at frame " +
                               std::to_string(segments[1].first_frame + range.first) +
                               ", and the report measures a sequence of one topology; encode its segments apart");
    ltmc::FrameSource piece = [&](uint32_t t, std::vector<double>& xyz, std::string& e) {
      return whole(range.first + t, xyz, e);
    };
    if (fps_option->count() == 0 && sequence.frames_per_second > 0) options.frames_per_second = sequence.frames_per_second;
    const bool show_progress = isatty(2);
    ltmc::ProgressCallback progress = [&](uint32_t done) {
      if (show_progress) std::fprintf(stderr, "\rencoding frame %u/%u", done, frames);
    };
    if (!report.empty() && !overwrite && std::filesystem::exists(report))
      throw std::runtime_error(report + ": exists (use -y to overwrite)");
    std::vector<uint8_t> bytes;
    ltmc::PartSizes sizes;
    std::string error;
    std::vector<ltmc::FrameRecord> records;
    std::vector<ltmc::GopRecord> gops;  // measured only for the report or a target
    const auto started = std::chrono::steady_clock::now();
    bool ok = ltmc::encode_segments(options, segments, piece, bytes, sizes, error, progress, &records,
                                    report.empty() && target.empty() ? nullptr : &gops);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (show_progress) std::fprintf(stderr, "\n");
    if (!ok) throw std::runtime_error(error);
    if (!target.empty()) report_missed_target(target, missed_gops(options.target, gops, sequence.vertex_count));
    std::string report_json;
    if (!report.empty()) {
      ltmc::app::EncodeReportInput r;
      r.input = input;
      r.output = output;
      r.options = options;
      r.vertex_count = sequence.vertex_count;
      r.face_count = uint32_t(sequence.faces.size() / 3);
      r.frame_count = frames;
      r.sizes = sizes;
      r.frames = std::move(records);
      r.gops = std::move(gops);
      r.encode_seconds = seconds;
      r.errors = ltmc::app::measure_decoded_file(bytes, output, piece, sequence.faces, sequence.vertex_count, frames);
      report_json = ltmc::app::encode_report_json(r);
    }
    // The report is written first: if the file then fails, the run fails, and a report without
    // its file is removed again.
    if (!report.empty()) ltmc::app::write_file_atomically(report, std::vector<uint8_t>(report_json.begin(), report_json.end()));
    try {
      if (output == "-") {
        if (std::fwrite(bytes.data(), 1, bytes.size(), stdout) != bytes.size() || std::fflush(stdout) != 0)
          throw std::runtime_error("stdout: write error");
      } else {
        ltmc::app::write_file_atomically(output, bytes);
      }
    } catch (...) {
      if (!report.empty()) std::filesystem::remove(report);
      throw;
    }
    print_summary(output == "-" ? stderr : stdout, output, frames, sequence.vertex_count, sequence.faces.size() / 3,
                  sizes, segments);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ltmc-enc: %s\n", e.what());
    return 1;
  }
}
