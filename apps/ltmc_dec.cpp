// ltmc-dec IN.ltmc -o OUTDIR [--format obj|ply] [-y]
// ltmc-dec --stream IN.ltmc|-      float32 little-endian x y z per vertex, frames back to back
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "app_common.h"
#include "bitstream/byte_source.h"
#include "codec/decoder.h"
#include "mesh_file.h"

namespace {

// Frames go out as little-endian float32 whatever the host's byte order.
void write_little_endian(const std::vector<float>& xyz, std::vector<uint8_t>& buffer) {
  buffer.resize(xyz.size() * 4);
  for (size_t i = 0; i < xyz.size(); ++i) {
    uint32_t bits;
    std::memcpy(&bits, &xyz[i], 4);
    for (int b = 0; b < 4; ++b) buffer[4 * i + b] = uint8_t(bits >> (8 * b));
  }
}

std::string frame_name(uint32_t index, uint32_t count, const std::string& extension) {
  int width = std::max<int>(4, int(std::to_string(count > 0 ? count - 1 : 0).size()));
  char name[64];
  std::snprintf(name, sizeof name, "frame_%0*u.%s", width, index, extension.c_str());
  return name;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Decode an .ltmc file into mesh frames, or stream its frames to stdout."};
  std::string input, output_dir, file_format = "obj";
  bool stream = false, overwrite = false;
  cli.add_option("IN", input, "the .ltmc file, or - for stdin with --stream")->required();
  auto* out_option = cli.add_option("-o,--output", output_dir, "folder to write one file per frame into");
  cli.add_option("--format", file_format, "frame file format")->check(CLI::IsMember({"obj", "ply"}))->capture_default_str();
  auto* stream_flag = cli.add_flag("--stream", stream, "write raw float32 frames to stdout as they are decoded");
  cli.add_flag("-y,--overwrite", overwrite, "replace OUTDIR if it exists");
  stream_flag->excludes(out_option);
  ltmc::format::DecodeLimits limits;
  uint64_t max_memory_mib = limits.max_memory_bytes >> 20;
  cli.add_option("--max-memory", max_memory_mib, "refuse files whose decoding needs more MiB than this")
      ->check(CLI::Range(uint64_t(1), uint64_t(1) << 40))
      ->capture_default_str();
  CLI11_PARSE(cli, argc, argv);
  if (!stream && output_dir.empty()) {
    std::fprintf(stderr, "ltmc-dec: give -o OUTDIR or --stream\n");
    return 2;
  }

  std::FILE* file = nullptr;
  try {
    if (input == "-") {
      if (!stream) throw std::runtime_error("reading from stdin needs --stream");
      file = stdin;
    } else {
      file = std::fopen(input.c_str(), "rb");
      if (!file) throw std::runtime_error(input + ": cannot open for reading");
    }
    ltmc::StdioSource source(file);
    limits.max_memory_bytes = max_memory_mib << 20;
    ltmc::SequenceDecoder decoder(source, limits);
    const std::string name = input == "-" ? "stdin" : input;
    if (!decoder.open()) throw std::runtime_error(name + ": " + decoder.error());
    const uint32_t count = decoder.header().frame_count;
    std::vector<float> xyz;

    if (stream) {
      std::vector<uint8_t> buffer;
      while (true) {
        auto status = decoder.next_frame(xyz);
        if (status == ltmc::SequenceDecoder::Status::kEnd) break;
        if (status == ltmc::SequenceDecoder::Status::kError) throw std::runtime_error(name + ": " + decoder.error());
        write_little_endian(xyz, buffer);
        if (std::fwrite(buffer.data(), 1, buffer.size(), stdout) != buffer.size() || std::fflush(stdout) != 0)
          throw std::runtime_error("stdout: write error");
      }
    } else {
      if (!overwrite && std::filesystem::exists(output_dir))
        throw std::runtime_error(output_dir + ": exists (use -y to overwrite)");
      ltmc::app::PendingOutput pending(output_dir);
      std::filesystem::create_directories(pending.temporary_path());
      while (true) {
        auto status = decoder.next_frame(xyz);
        if (status == ltmc::SequenceDecoder::Status::kEnd) break;
        if (status == ltmc::SequenceDecoder::Status::kError) throw std::runtime_error(name + ": " + decoder.error());
        uint32_t index = decoder.frames_decoded() - 1;
        std::string path = (std::filesystem::path(pending.temporary_path()) / frame_name(index, count, file_format)).string();
        if (file_format == "obj")
          ltmc::meshio::write_obj(path, xyz.data(), xyz.size() / 3, decoder.faces());
        else
          ltmc::meshio::write_ply(path, xyz.data(), xyz.size() / 3, decoder.faces());
      }
      pending.commit(overwrite);
    }
    if (file && file != stdin) std::fclose(file);
    return 0;
  } catch (const std::exception& e) {
    if (file && file != stdin) std::fclose(file);
    std::fprintf(stderr, "ltmc-dec: %s\n", e.what());
    return 1;
  }
}
