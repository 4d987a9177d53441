// ltmc-enc INPUT -o OUT.ltmc [--gop N] [--clusters K] [--key-qp B] [--frames A:B] [--threads N] [--report R.json] [-y]
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <chrono>
#include <filesystem>
#include <thread>

#include "app_common.h"
#include "decoded_error.h"
#include "encode_report.h"
#include "codec/encoder.h"

int main(int argc, char** argv) {
  CLI::App cli{"Encode a folder of mesh frames (.obj/.ply) into one .ltmc file."};
  std::string input, output;
  bool overwrite = false;
  ltmc::EncoderOptions options;
  std::string rest;
  cli.add_option("INPUT", input,
                 "folder of .obj or .ply frames (natural order), a printf pattern like f_%04d.obj, or a .pc2/.mdd "
                 "point cache")
      ->required();
  cli.add_option("--rest", rest, "for a point cache: the mesh (.obj/.ply) giving the faces, same vertex order");
  cli.add_option("-o,--output", output, "the .ltmc file to write")->required();
  cli.add_option("--gop", options.gop_length, "frames per group: a key frame every N frames")
      ->check(CLI::Range(1u, 1u << 20))
      ->capture_default_str();
  cli.add_option("--clusters", options.clusters, "k-means clusters per intermediate frame")
      ->check(CLI::Range(1u, 65536u))
      ->capture_default_str();
  cli.add_option("--key-qp", options.key_frame_qp, "Draco position quantisation bits for key frames")
      ->check(CLI::Range(1, 30))
      ->capture_default_str();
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
  cli.add_flag("-y,--overwrite", overwrite, "replace OUT if it exists");
  CLI11_PARSE(cli, argc, argv);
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
  if (mode == "paper") {
    const uint32_t modes = options.residual_modes;
    ltmc::use_paper_setting(options);
    if (cli.get_option("--modes")->count() > 0) options.residual_modes = modes;
    if (cli.get_option("--labels")->count() > 0) options.labels_per_gop = labels == "gop";
    if (cli.get_option("--clusters")->count() == 0) options.clusters = 256;
  }
  options.threads = threads ? threads : std::max(1u, std::thread::hardware_concurrency());

  try {
    if (!overwrite && std::filesystem::exists(output))
      throw std::runtime_error(output + ": exists (use -y to overwrite)");
    ltmc::app::MeshSequence sequence = ltmc::app::open_mesh_sequence(input, rest);
    const bool piece_only = frames_option->count() > 0;
    const ltmc::app::FrameRange range = piece_only ? ltmc::app::parse_frame_range(frame_range, sequence.frame_count)
                                                   : ltmc::app::FrameRange{0, sequence.frame_count - 1};
    const uint32_t frames = range.count();
    ltmc::FrameSource whole = ltmc::app::mesh_frame_source(sequence);
    if (piece_only) {  // every piece quantises anchors alike, so their sequence headers match
      std::vector<double> first_frame;
      std::string error;
      if (!whole(0, first_frame, error)) throw std::runtime_error(error);
      options.anchor_step = ltmc::default_anchor_step(first_frame, options.anchor_step_log2);
    }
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
    bool ok = ltmc::encode_sequence(options, sequence.faces, sequence.vertex_count, frames, piece, bytes, sizes, error,
                                    progress, &records,
                                    report.empty() && target.empty() ? nullptr : &gops);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (show_progress) std::fprintf(stderr, "\n");
    if (!ok) throw std::runtime_error(error);
    if (!target.empty()) {
      // A target that some GOP cannot reach: it took the nearest, its finest setting.
      std::string missed;
      double nearest = 0;  // the farthest of the missed GOPs' figures
      for (const ltmc::GopRecord& g : gops) {
        if (g.target_met) continue;
        missed += (missed.empty() ? "" : ", ") + std::to_string(g.first_frame);
        nearest = std::max(nearest, ltmc::target_figure(options.target, g.errors, g.bytes.total(),
                                                        sequence.vertex_count, g.frames));
      }
      if (!missed.empty())
        std::fprintf(stderr,
                     "ltmc-enc: --target %s is out of reach for the GOPs at frames %s, which reach %.4g at their "
                     "nearest\n",
                     target.c_str(), missed.c_str(), nearest);
    }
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
      ltmc::app::write_file_atomically(output, bytes);
    } catch (...) {
      if (!report.empty()) std::filesystem::remove(report);
      throw;
    }

    const double vertex_frames = double(sequence.vertex_count) * frames;
    auto line = [&](const char* name, uint64_t bytes_of_part) {
      std::printf("  %-13s %10llu bytes  %7.3f bpvf\n", name, static_cast<unsigned long long>(bytes_of_part),
                  8.0 * double(bytes_of_part) / vertex_frames);
    };
    std::printf("%s: %u frames, %u vertices, %zu faces\n", output.c_str(), frames, sequence.vertex_count,
                sequence.faces.size() / 3);
    line("key frames", sizes.key_frames);
    line("connectivity", sizes.connectivity);
    line("labels", sizes.labels);
    line("matrices", sizes.matrices);
    line("anchors", sizes.anchors);
    line("modes", sizes.modes);
    line("container", sizes.container);
    line("total", sizes.total());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ltmc-enc: %s\n", e.what());
    return 1;
  }
}
