// ltmc-bench INPUT [encoder options] [--draco-qp 6,8,10,12,14] [--baseline spectral,global] [--json FILE] [--runs N]
// LTMC and per-frame Draco side by side on the same frames: rate, error, speed and decoder memory.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "app_common.h"
#include "bench/baseline_global.h"
#include "bench/baseline_spectral.h"
#include "bench/bench_report.h"
#include "bench/decoder_memory.h"
#include "bench/draco_method.h"
#include "bench/ltmc_method.h"

namespace {

// "6,8,10" -> {6, 8, 10}; "none" or "" -> {}. Throws std::runtime_error naming the option.
std::vector<int> parse_qp_list(const std::string& text) {
  std::vector<int> values;
  if (text.empty() || text == "none") return values;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) {
    size_t used = 0;
    int qp = -1;
    try {
      qp = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || qp < 1 || qp > 30)
      throw std::runtime_error("--draco-qp: '" + item + "' is not a quantisation from 1 to 30");
    values.push_back(qp);
  }
  return values;
}

// The list in its order, each value once: every method has one entry (and one JSON key).
template <typename T>
std::vector<T> without_repeats(const std::vector<T>& values) {
  std::vector<T> once;
  for (const T& v : values)
    if (std::find(once.begin(), once.end(), v) == once.end()) once.push_back(v);
  return once;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Compare LTMC with per-frame Draco (and the paper's baselines) on the same frames."};
  std::string input, rest, json, draco_qp = "6,8,10,12,14";
  ltmc::EncoderOptions options;
  std::vector<uint32_t> cluster_counts{options.clusters};
  std::vector<std::string> label_modes{"gop"}, baselines;
  int runs = 5;
  uint32_t frame_limit = 0, spectral_coefficients = 1000, global_clusters = 256;
  cli.add_option("INPUT", input, "folder of .obj or .ply frames, a printf pattern, or a .pc2/.mdd point cache")
      ->required();
  cli.add_option("--rest", rest, "for a point cache: the mesh giving the faces, same vertex order");
  cli.add_option("--frames", frame_limit, "use only the first N frames (0: all)")->check(CLI::Range(0u, 1u << 24));
  cli.add_option("--gop", options.gop_length, "LTMC: frames per group")
      ->check(CLI::Range(1u, 1u << 20))
      ->capture_default_str();
  cli.add_option("--clusters", cluster_counts, "LTMC: k-means clusters; a list (16,64,256) gives one entry each")
      ->delimiter(',')
      ->check(CLI::Range(1u, 65536u))
      ->capture_default_str();
  cli.add_option("--key-qp", options.key_frame_qp,
                 "LTMC: Draco quantisation bits for key frames (default: 11 with labels per GOP, 14 per frame)")
      ->check(CLI::Range(1, ltmc::kMaxKeyFrameQp));
  cli.add_option("--labels", label_modes, "LTMC: gop, frame (the paper's setting: labels every frame, no residual modes), or both as gop,frame")
      ->delimiter(',')
      ->check(CLI::IsMember({"gop", "frame"}))
      ->capture_default_str();
  cli.add_option("--modes", options.residual_modes, "LTMC: residual modes per GOP (0: none)")
      ->check(CLI::Range(0u, 64u))
      ->capture_default_str();
  cli.add_option("--matrix-bits", options.matrix_step_log2, "LTMC: matrices quantised to steps of 2^-B")
      ->check(CLI::Range(0, 24))
      ->capture_default_str();
  cli.add_option("--anchors", options.extra_anchors, "LTMC: anchors beyond the required ones")
      ->check(CLI::Range(0u, 4096u))
      ->capture_default_str();
  cli.add_option("--threads", options.threads, "LTMC: GOPs encoded at once (the same bytes for any number)")
      ->check(CLI::Range(1u, 256u))
      ->capture_default_str();
  bool no_ltmc = false;
  cli.add_flag("--no-ltmc", no_ltmc, "leave LTMC out (Draco and baselines only)");
  cli.add_option("--draco-qp", draco_qp, "Draco position quantisations, one entry each (none: no Draco)")
      ->capture_default_str();
  cli.add_option("--baseline", baselines, "the paper's baselines: spectral, global, or both as spectral,global")
      ->delimiter(',')
      ->check(CLI::IsMember({"spectral", "global"}));
  cli.add_option("--spectral-coefficients", spectral_coefficients, "spectral baseline: eigenfunctions kept")
      ->check(CLI::Range(1u, 100000u))
      ->capture_default_str();
  cli.add_option("--global-clusters", global_clusters, "global baseline: vertex clusters")
      ->check(CLI::Range(1u, 65536u))
      ->capture_default_str();
  auto* runs_option = cli.add_option("--runs", runs, "timed decode runs (and encode runs, when given)")
                          ->check(CLI::Range(1, 1000))
                          ->capture_default_str();
  cli.add_option("--json", json, "also write the results to FILE as one JSON object");
  CLI11_PARSE(cli, argc, argv);

  try {
    const std::vector<int> qps = without_repeats(parse_qp_list(draco_qp));
    cluster_counts = without_repeats(cluster_counts);
    label_modes = without_repeats(label_modes);
    baselines = without_repeats(baselines);
    if (!json.empty()) {
      std::filesystem::path parent = std::filesystem::absolute(json).parent_path();
      if (!std::filesystem::is_directory(parent)) throw std::runtime_error(json + ": no such folder");
    }
    // Forked first, while this process holds no frames (see decoder_memory.h).
    ltmc::bench::DecoderMemoryProbe probe({ltmc::bench::decode_ltmc_only, ltmc::bench::decode_draco_frames_only});
    enum { kLtmcDecoder = 0, kDracoDecoder = 1 };

    ltmc::app::MeshSequence files = ltmc::app::open_mesh_sequence(input, rest);
    ltmc::bench::BenchSequence sequence;
    sequence.input = input;
    sequence.faces = files.faces;
    sequence.vertex_count = files.vertex_count;
    const uint32_t frames = frame_limit ? std::min(frame_limit, files.frame_count) : files.frame_count;
    ltmc::FrameSource source = ltmc::app::mesh_frame_source(files);
    sequence.frames.resize(frames);
    for (uint32_t t = 0; t < frames; ++t) {
      std::string error;
      if (!source(t, sequence.frames[t], error)) throw std::runtime_error(error);
    }

    ltmc::bench::BenchRun run;
    run.sequence = &sequence;
    run.decode_runs = runs;
    run.encode_runs = runs_option->count() ? runs : 1;
    run.decoder_floor_mib = double(probe.peak_kib(-1, {})) / 1024.0;
    const bool show_progress = isatty(2);
    auto progress = [&](const std::string& what) {
      if (show_progress) std::fprintf(stderr, "ltmc-bench: %s\n", what.c_str());
    };
    for (const std::string& mode : no_ltmc ? std::vector<std::string>{} : label_modes)
      for (uint32_t k : cluster_counts) {
        ltmc::EncoderOptions o = options;
        o.clusters = k;
        if (mode == "frame") ltmc::use_paper_setting(o);
        progress("LTMC K=" + std::to_string(k) + " labels " + mode);
        run.methods.push_back(
            ltmc::bench::run_ltmc(sequence, o, run.encode_runs, run.decode_runs, &probe, kLtmcDecoder));
      }
    for (int qp : qps) {
      progress("Draco qp " + std::to_string(qp));
      run.methods.push_back(
          ltmc::bench::run_draco(sequence, qp, run.encode_runs, run.decode_runs, &probe, kDracoDecoder));
    }
    for (const std::string& baseline : baselines) {
      progress(baseline + " baseline");
      if (baseline == "spectral")
        run.methods.push_back(ltmc::bench::run_spectral_baseline(sequence, spectral_coefficients));
      else
        run.methods.push_back(ltmc::bench::run_global_baseline(sequence, global_clusters, options.kmeans_iterations));
    }

    ltmc::bench::print_table(run, stdout);
    ltmc::bench::print_paper_parity(run, stdout);
    if (!json.empty()) {
      std::string text = ltmc::bench::to_json(run);
      ltmc::app::write_file_atomically(json, std::vector<uint8_t>(text.begin(), text.end()));
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ltmc-bench: %s\n", e.what());
    return 1;
  }
}
