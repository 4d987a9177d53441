// ltmc-dec IN.ltmc -o OUTDIR [--format obj|ply] [-y]
// ltmc-dec --stream IN.ltmc|-      float32 little-endian x y z per vertex, frames back to back
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>

#include "app_common.h"
#include "bitstream/byte_source.h"
#include "codec/decoder/sequence_decoder.h"
#include "mesh_file.h"
#include "point_cache.h"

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

// PC2's 32-byte header (NOTES §6), for --stream --format pc2: the frames that follow are the raw stream.
std::vector<uint8_t> pc2_header(uint32_t vertex_count, uint32_t frame_count) {
  std::vector<uint8_t> h(32, 0);
  std::memcpy(h.data(), "POINTCACHE2", 12);
  auto put = [&](size_t at, uint32_t v) {
    for (int b = 0; b < 4; ++b) h[at + b] = uint8_t(v >> (8 * b));
  };
  const float one = 1.0f;
  uint32_t one_bits;
  std::memcpy(&one_bits, &one, 4);
  put(12, 1);             // version
  put(16, vertex_count);
  put(20, 0);             // start frame 0.0f
  put(24, one_bits);      // sampling 1.0f
  put(28, frame_count);
  return h;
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
  auto* out_option = cli.add_option("-o,--output", output_dir,
                                    "a folder to write one file per frame into, or one .pc2 or .mdd point cache");
  auto* format_option = cli.add_option("--format", file_format,
                                       "frame files (obj, ply) with -o, with the file's texture coordinates (obj: vt and "
                                       "f v/vt; ply: s t when no vertex is on a seam, else none, with a warning); raw "
                                       "or pc2 with --stream")
                            ->check(CLI::IsMember({"obj", "ply", "raw", "pc2"}));
  auto* stream_flag = cli.add_flag("--stream", stream, "write raw float32 frames to stdout as they are decoded");
  bool segments = false;
  cli.add_flag("--segments", segments,
               "with --stream --format raw, also a file whose topology changes: each frame with its segment's vertex "
               "count, back to back (ltmc-info --json lists the segments)");
  cli.add_flag("-y,--overwrite", overwrite, "replace OUTDIR if it exists");
  stream_flag->excludes(out_option);
  ltmc::format::DecodeLimits limits;
  uint64_t max_memory_mib = limits.max_memory_bytes >> 20;
  cli.add_option("--max-memory", max_memory_mib, "refuse files whose decoding needs more MiB than this")
      ->check(CLI::Range(uint64_t(1), uint64_t(1) << 40))
      ->capture_default_str();
  uint32_t threads = 0;
  cli.add_option("--threads", threads,
                 "decoder threads: with 2, the next GOP's key frame and system are prepared while the current GOP "
                 "is decoded (a file, not stdin); the frames are the same bits")
      ->check(CLI::Range(0u, 256u))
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
    decoder.set_threads(threads);
    if (stream && format_option->count() == 0) file_format = "raw";
    if (stream && file_format != "raw" && file_format != "pc2")
      throw std::runtime_error("--stream writes --format raw or pc2, not " + file_format);
    if (!stream && (file_format == "raw" || file_format == "pc2"))
      throw std::runtime_error("-o writes obj or ply frames, or a point cache named .pc2 or .mdd");
    const std::string name = input == "-" ? "stdin" : input;
    if (!decoder.open()) throw std::runtime_error(name + ": " + decoder.error());
    // 0 only for an open-ended file (a live stream) whose end has not been read: from a pipe, or
    // a file that does not end in its final chunk yet.
    const uint32_t count = decoder.header().frame_count;
    const bool point_cache = stream ? file_format == "pc2" : ltmc::meshio::is_point_cache_path(output_dir);
    if (count == 0 && point_cache)
      throw std::runtime_error(name + ": open-ended (a live stream): its frame count comes at its end, but a point "
                                      "cache's header needs it first" +
                               (stream ? std::string(" (use --format raw)") : std::string()));
    // One vertex count for the whole file: a raw stream and a point cache have no place for another.
    if (segments && (!stream || file_format != "raw")) throw std::runtime_error("--segments is for --stream --format raw");
    const bool one_vertex_count = (stream && !segments) || point_cache;
    const std::string one_topology_only =
        std::string(stream ? "--stream" : "a point cache") +
        " needs one vertex count for the whole file; decode it to frame files with -o DIR --format obj";
    uint32_t change = 0;
    if (one_vertex_count && decoder.first_topology_change(change))
      throw std::runtime_error(name + ": the topology changes at frame " + std::to_string(change) + ", and " +
                               one_topology_only);
    std::vector<float> xyz;
    // From a pipe the change is met when it comes: the frames before it are out, and the run fails.
    auto check_one_topology = [&] {
      if (one_vertex_count && decoder.segment() > 0)
        throw std::runtime_error(name + ": the topology changes at frame " + std::to_string(decoder.frames_decoded() - 1) +
                                 ", and " + one_topology_only);
    };

    if (stream) {
      std::vector<uint8_t> buffer;
      if (file_format == "pc2") {
        buffer = pc2_header(decoder.header().vertex_count, count);
        if (std::fwrite(buffer.data(), 1, buffer.size(), stdout) != buffer.size())
          throw std::runtime_error("stdout: write error");
      }
      while (true) {
        auto status = decoder.next_frame(xyz);
        if (status == ltmc::SequenceDecoder::Status::kEnd) break;
        if (status == ltmc::SequenceDecoder::Status::kError) throw std::runtime_error(name + ": " + decoder.error());
        check_one_topology();
        write_little_endian(xyz, buffer);
        if (std::fwrite(buffer.data(), 1, buffer.size(), stdout) != buffer.size() || std::fflush(stdout) != 0)
          throw std::runtime_error("stdout: write error");
      }
    } else {
      if (!overwrite && std::filesystem::exists(output_dir))
        throw std::runtime_error(output_dir + ": exists (use -y to overwrite)");
      ltmc::app::PendingOutput pending(output_dir);
      if (ltmc::meshio::is_point_cache_path(output_dir)) {
        // One point-cache file, through a temporary name so a failure leaves nothing behind.
        ltmc::meshio::PointCacheWriter writer(pending.temporary_path(), decoder.header().vertex_count, count,
                                              decoder.header().frames_per_second);
        while (true) {
          auto status = decoder.next_frame(xyz);
          if (status == ltmc::SequenceDecoder::Status::kEnd) break;
          if (status == ltmc::SequenceDecoder::Status::kError) throw std::runtime_error(name + ": " + decoder.error());
          check_one_topology();
          writer.write_frame(xyz.data());
        }
        writer.finish();
        pending.commit(overwrite);
        if (file && file != stdin) std::fclose(file);
        return 0;
      }
      std::filesystem::create_directories(pending.temporary_path());
      // Texture coordinates (1.5) go into every frame file: OBJ takes them per corner; PLY per
      // vertex, so a file with seams (a vertex with two coordinates) writes PLY frames without them.
      // Each segment (1.8) has its own faces and coordinates, taken at its first frame.
      std::optional<ltmc::meshio::TextureCoordinates> uvs;
      std::vector<float> uv_per_vertex;
      auto take_texture_coordinates = [&] {
        uvs.reset();
        uv_per_vertex.clear();
        const ltmc::format::TextureCoordinatesChunk* chunk = decoder.texture_coordinates();
        if (!chunk) return;
        uvs.emplace();
        for (uint32_t e = 0; e < chunk->entry_count(); ++e) uvs->uv.insert(uvs->uv.end(), {chunk->u(e), chunk->v(e)});
        uvs->corners = chunk->corners;
        if (file_format == "ply" &&
            !ltmc::meshio::texture_coordinates_per_vertex(*uvs, decoder.faces(), decoder.header().vertex_count,
                                                          uv_per_vertex)) {
          std::fprintf(stderr,
                       "ltmc-dec: warning: %s: the texture coordinates have seams (a vertex with two), which PLY's "
                       "per-vertex s t cannot hold; the PLY frames are written without them (--format obj keeps them)\n",
                       name.c_str());
          uv_per_vertex.clear();
        }
      };
      uint32_t segment = UINT32_MAX;
      while (true) {
        auto status = decoder.next_frame(xyz);
        if (status == ltmc::SequenceDecoder::Status::kEnd) break;
        if (status == ltmc::SequenceDecoder::Status::kError) throw std::runtime_error(name + ": " + decoder.error());
        if (decoder.segment() != segment) segment = decoder.segment(), take_texture_coordinates();
        uint32_t index = decoder.frames_decoded() - 1;
        std::string path = (std::filesystem::path(pending.temporary_path()) / frame_name(index, count, file_format)).string();
        if (file_format == "obj")
          ltmc::meshio::write_obj(path, xyz.data(), xyz.size() / 3, decoder.faces(), uvs ? &*uvs : nullptr);
        else
          ltmc::meshio::write_ply(path, xyz.data(), xyz.size() / 3, decoder.faces(), nullptr,
                                  uv_per_vertex.empty() ? nullptr : uv_per_vertex.data());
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
