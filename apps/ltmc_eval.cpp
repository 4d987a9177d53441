// ltmc-eval ORIG DECODED [--json] [--heatmap F.ply]: error of a decoded sequence against the original.
// DECODED is a mesh sequence (folder or pattern) or an .ltmc file, decoded in memory.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "app_common.h"
#include "bitstream/byte_source.h"
#include "codec/decoder/sequence_decoder.h"
#include "codec/encoder/error_measures.h"
#include "decoded_error.h"
#include "error_heatmap.h"
#include "mesh_file.h"

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Measure the error of a decoded mesh sequence against its original."};
  std::string original_input, decoded_input;
  bool json = false;
  cli.add_option("ORIG", original_input, "original frames: folder or printf pattern")->required();
  cli.add_option("DECODED", decoded_input, "decoded frames: folder, printf pattern, or an .ltmc file")->required();
  cli.add_flag("--json", json, "print one JSON object");
  std::string rest, csv;
  cli.add_option("--rest", rest, "the faces for point-cache (.pc2/.mdd) inputs");
  cli.add_option("--csv", csv, "write per-frame values (Eq. 12, largest vertex error, normal error) to this file");
  std::string heatmap_path;
  int64_t heatmap_frame = -1;
  auto* heatmap_option =
      cli.add_option("--heatmap", heatmap_path,
                     "write one decoded frame as a PLY coloured by vertex error: blue 0, red the frame's largest");
  cli.add_option("--heatmap-frame", heatmap_frame,
                 "the frame for --heatmap, from 0 (default: the largest Eq. 12 error)")
      ->check(CLI::NonNegativeNumber)
      ->needs(heatmap_option);
  CLI11_PARSE(cli, argc, argv);

  try {
    ltmc::app::MeshSequence original = ltmc::app::open_mesh_sequence(original_input, rest);
    ltmc::FrameSource original_frames = ltmc::app::mesh_frame_source(original);
    ltmc::ErrorAccumulator errors(original.faces);
    std::vector<double> a, b;
    std::string error;
    const uint32_t frames = original.frame_count;
    if (heatmap_frame >= int64_t(frames))
      throw std::runtime_error("--heatmap-frame " + std::to_string(heatmap_frame) + ": the sequence has " +
                               std::to_string(frames) + " frames (0.." + std::to_string(frames - 1) + ")");
    ltmc::app::ErrorHeatmap heatmap(heatmap_frame);
    auto add_frame = [&](uint32_t t) {
      errors.add_frame(a, b);
      if (!heatmap_path.empty()) heatmap.offer(t, a, b);
    };

    ltmc::ErrorSummary s;
    if (ends_with(decoded_input, ".ltmc")) {
      s = ltmc::app::measure_decoded_file(
          ltmc::app::read_whole_file(decoded_input), decoded_input, original_frames, original.faces,
          original.vertex_count, frames,
          [&](uint32_t t, const std::vector<double>& o, const std::vector<double>& d) {
            if (!heatmap_path.empty()) heatmap.offer(t, o, d);
          });
    } else {
      ltmc::app::MeshSequence decoded = ltmc::app::open_mesh_sequence(
          decoded_input, !rest.empty() || original.cache ? rest : original.files[0]);
      if (decoded.frame_count != frames || decoded.vertex_count != original.vertex_count)
        throw std::runtime_error(decoded_input + ": frame or vertex count differs from " + original_input);
      ltmc::FrameSource decoded_frames = ltmc::app::mesh_frame_source(decoded);
      for (uint32_t t = 0; t < frames; ++t) {
        if (!original_frames(t, a, error)) throw std::runtime_error(error);
        // Decoded frames need not repeat the original's faces exactly (a decoder may write its own).
        if (decoded.cache) {
          if (!decoded_frames(t, b, error)) throw std::runtime_error(error);
        } else {
          b = ltmc::meshio::read_mesh(decoded.files[t]).positions;
        }
        if (b.size() != a.size()) throw std::runtime_error(decoded_input + ": vertex count differs at frame " + std::to_string(t));
        add_frame(t);
      }
      s = errors.summary();
    }
    if (!csv.empty()) {
      std::string table = "frame,eq12,max_vertex_error,normal_error_deg\n";
      char line[128];
      for (uint32_t t = 0; t < s.frames; ++t) {
        std::snprintf(line, sizeof line, "%u,%.6g,%.6g,%.6g\n", t, s.eq12_per_frame[t], s.max_vertex_error_per_frame[t],
                      s.normal_error_per_frame[t]);
        table += line;
      }
      ltmc::app::write_file_atomically(csv, std::vector<uint8_t>(table.begin(), table.end()));
    }
    const double red = heatmap_path.empty() ? 0 : heatmap.write_ply(heatmap_path, original.faces, s.mean_edge);
    if (json)
      std::printf(
          "{\"frames\": %u, \"kg_percent\": %.6g, \"eq12_mean\": %.6g, \"eq12_max\": %.6g, \"max_vertex_error\": %.6g, "
          "\"normal_error_deg\": %.6g, \"finite\": %s}\n",
          s.frames, s.kg_percent, s.eq12_mean, s.eq12_max, s.max_vertex_error, s.normal_error_deg,
          s.finite ? "true" : "false");
    else
      std::printf(
          "frames %u\nKG error %.4f %%\nEq. 12 mean %.4f, max %.4f\nlargest vertex error %.4f mean edges\n"
          "normal error %.3f deg\n%s",
          s.frames, s.kg_percent, s.eq12_mean, s.eq12_max, s.max_vertex_error, s.normal_error_deg,
          s.finite ? "" : "NON-FINITE coordinates in the decoded frames\n");
    if (!heatmap_path.empty() && !json)
      std::printf("heatmap %s: frame %lld, red at %.4f mean edges\n", heatmap_path.c_str(), (long long)heatmap.frame(),
                  red);
    return s.finite ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ltmc-eval: %s\n", e.what());
    return 1;
  }
}
