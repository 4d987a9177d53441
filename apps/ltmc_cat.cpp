// ltmc-cat A.ltmc B.ltmc ... -o ALL.ltmc [-y]: joins .ltmc files of one mesh, without re-encoding.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "app_common.h"
#include "codec/common/key_frame_decoding.h"
#include "format/sequence_join.h"

int main(int argc, char** argv) {
  CLI::App cli{
      "Join .ltmc files of the same mesh (such as pieces from ltmc-enc --frames) into one, without "
      "re-encoding: their frames one after another."};
  std::vector<std::string> inputs;
  std::string output;
  bool overwrite = false;
  cli.add_option("FILES", inputs, "the .ltmc files, in frame order")->required();
  cli.add_option("-o,--output", output, "the joined .ltmc file to write")->required();
  cli.add_flag("-y,--overwrite", overwrite, "replace OUT if it exists");
  CLI11_PARSE(cli, argc, argv);

  try {
    if (!overwrite && std::filesystem::exists(output))
      throw std::runtime_error(output + ": exists (use -y to overwrite)");
    std::vector<std::vector<uint8_t>> files;
    std::vector<ltmc::format::JoinPiece> pieces;
    for (const std::string& input : inputs) files.push_back(ltmc::app::read_whole_file(input));
    for (size_t i = 0; i < inputs.size(); ++i) pieces.push_back({inputs[i], files[i].data(), files[i].size()});
    std::vector<uint8_t> joined;
    ltmc::format::JoinSummary summary;
    std::string error;
    if (!ltmc::format::join_sequences(pieces, joined, summary, error, {ltmc::key_frame_chunk_faces, ltmc::key_frame_vertex_map})) throw std::runtime_error(error);
    ltmc::app::write_file_atomically(output, joined);
    std::printf("%s: %u frames from %zu files, %u key frames, %zu bytes\n", output.c_str(), summary.frame_count,
                inputs.size(), summary.key_frames, joined.size());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ltmc-cat: %s\n", e.what());
    return 1;
  }
}
