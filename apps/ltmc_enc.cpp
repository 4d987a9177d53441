// ltmc-enc INPUT -o OUT.ltmc [--gop N] [--clusters K] [--key-qp B] [--threads N] [-y]
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "app_common.h"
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
  cli.add_option("--matrix-bits", options.matrix_step_log2, "cluster matrices are quantised to steps of 2^-B")
      ->check(CLI::Range(0, 24))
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
  cli.add_flag("-y,--overwrite", overwrite, "replace OUT if it exists");
  CLI11_PARSE(cli, argc, argv);
  options.labels_per_gop = labels == "gop";
  options.threads = threads ? threads : std::max(1u, std::thread::hardware_concurrency());

  try {
    if (!overwrite && std::filesystem::exists(output))
      throw std::runtime_error(output + ": exists (use -y to overwrite)");
    ltmc::app::MeshSequence sequence = ltmc::app::open_mesh_sequence(input, rest);
    const uint32_t frames = sequence.frame_count;
    if (fps_option->count() == 0 && sequence.frames_per_second > 0) options.frames_per_second = sequence.frames_per_second;
    const bool show_progress = isatty(2);
    ltmc::ProgressCallback progress = [&](uint32_t done) {
      if (show_progress) std::fprintf(stderr, "\rencoding frame %u/%u", done, frames);
    };
    std::vector<uint8_t> bytes;
    ltmc::PartSizes sizes;
    std::string error;
    bool ok = ltmc::encode_sequence(options, sequence.faces, sequence.vertex_count, frames,
                                    ltmc::app::mesh_frame_source(sequence), bytes, sizes, error, progress);
    if (show_progress) std::fprintf(stderr, "\n");
    if (!ok) throw std::runtime_error(error);
    ltmc::app::write_file_atomically(output, bytes);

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
    line("container", sizes.container);
    line("total", sizes.total());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ltmc-enc: %s\n", e.what());
    return 1;
  }
}
