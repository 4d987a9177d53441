// ltmc-info FILE [--json]: header fields, GOP layout, and bytes and bpvf per chunk type.
// Reads the container only; it does not decode geometry.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <map>

#include "bitstream/byte_reader.h"
#include "bitstream/byte_source.h"
#include "format/chunk_reader.h"
#include "format/container.h"
#include "format/seek_index_chunk.h"
#include "format/sequence_header.h"

int main(int argc, char** argv) {
  CLI::App cli{"Describe an .ltmc file: its header, GOP layout and the bytes of each chunk type."};
  std::string input;
  bool json = false;
  cli.add_option("FILE", input, "the .ltmc file")->required();
  cli.add_flag("--json", json, "print one JSON object");
  CLI11_PARSE(cli, argc, argv);

  std::FILE* file = std::fopen(input.c_str(), "rb");
  if (!file) {
    std::fprintf(stderr, "ltmc-info: %s: cannot open for reading\n", input.c_str());
    return 1;
  }
  ltmc::StdioSource source(file);
  ltmc::format::DecodeLimits limits;
  ltmc::format::ChunkReader reader(source, limits.max_chunk_size);
  ltmc::format::SequenceHeader header;
  std::map<std::string, std::pair<uint64_t, uint64_t>> per_type;  // name -> (count, bytes)
  std::vector<std::pair<uint32_t, uint64_t>> key_frames;          // frame, offset
  bool has_header = false, has_index = false, has_final = false;
  std::string error;
  ltmc::format::Chunk chunk;
  bool ok = reader.read_file_header();
  while (ok && reader.next(chunk)) {
    std::string name = ltmc::format::chunk_name(chunk.type);
    per_type[name].first += 1;
    per_type[name].second += chunk.payload.size() + ltmc::format::kChunkOverhead;
    if (chunk.type == ltmc::format::kSequenceHeaderChunk) {
      if (!ltmc::format::parse(chunk.payload, limits, header, error)) break;
      has_header = true;
    } else if (chunk.type == ltmc::format::kKeyFrameChunk) {
      key_frames.push_back({ltmc::ByteReader(chunk.payload.data(), chunk.payload.size()).u32(), chunk.offset});
    } else if (chunk.type == ltmc::format::kSeekIndexChunk) {
      std::vector<ltmc::format::SeekEntry> entries;
      has_index = has_header && ltmc::format::parse_seek_index(chunk.payload, header.frame_count, entries, error);
    } else if (chunk.type == ltmc::format::kFinalChunk) {
      has_final = true;
    }
  }
  std::fclose(file);
  if (error.empty()) error = reader.error();
  if (!has_header) {
    std::fprintf(stderr, "ltmc-info: %s: %s\n", input.c_str(), error.empty() ? "no sequence header" : error.c_str());
    return 1;
  }
  const uint64_t file_bytes = reader.offset();
  const double vertex_frames = double(header.vertex_count) * header.frame_count;
  auto bpvf = [&](uint64_t bytes) { return 8.0 * double(bytes) / vertex_frames; };
  if (json) {
    std::printf("{\"file\": \"%s\", \"version\": \"%u.%u\", \"bytes\": %llu, \"bpvf\": %.6g, \"vertices\": %u, "
                "\"faces\": %u, \"frames\": %u, \"fps\": %g, \"gop\": %u, \"max_clusters\": %u, \"key_frame_qp\": %u, "
                "\"seek_index\": %s, \"complete\": %s, \"key_frames\": [",
                input.c_str(), ltmc::format::kVersionMajor, reader.minor_version(),
                static_cast<unsigned long long>(file_bytes), bpvf(file_bytes), header.vertex_count, header.face_count,
                header.frame_count, header.frames_per_second, header.gop_length, header.max_clusters,
                header.key_frame_qp, has_index ? "true" : "false", has_final && error.empty() ? "true" : "false");
    for (size_t i = 0; i < key_frames.size(); ++i)
      std::printf("%s{\"frame\": %u, \"offset\": %llu}", i ? ", " : "", key_frames[i].first,
                  static_cast<unsigned long long>(key_frames[i].second));
    std::printf("], \"chunks\": {");
    bool first = true;
    for (const auto& [name, stats] : per_type) {
      std::printf("%s\"%s\": {\"count\": %llu, \"bytes\": %llu, \"bpvf\": %.6g}", first ? "" : ", ", name.c_str(),
                  static_cast<unsigned long long>(stats.first), static_cast<unsigned long long>(stats.second),
                  bpvf(stats.second));
      first = false;
    }
    std::printf("}}\n");
  } else {
    std::printf("%s: LTMC version %u.%u, %llu bytes, %.3f bpvf\n", input.c_str(), ltmc::format::kVersionMajor,
                reader.minor_version(), static_cast<unsigned long long>(file_bytes), bpvf(file_bytes));
    std::printf("  %u vertices, %u faces, %u frames at %g fps\n", header.vertex_count, header.face_count,
                header.frame_count, header.frames_per_second);
    std::printf("  GOP %u, up to %u clusters, key frames at Draco qp %u, matrix step 2^-%u\n", header.gop_length,
                header.max_clusters, header.key_frame_qp, header.matrix_step_log2);
    std::printf("  key frames at:");
    for (const auto& k : key_frames) std::printf(" %u", k.first);
    std::printf("\n  seek index: %s\n", has_index ? "yes" : "no");
    for (const auto& [name, stats] : per_type)
      std::printf("  %-5s %6llu chunks %10llu bytes %8.3f bpvf\n", name.c_str(),
                  static_cast<unsigned long long>(stats.first), static_cast<unsigned long long>(stats.second),
                  bpvf(stats.second));
  }
  if (!error.empty() || !has_final) {
    std::fprintf(stderr, "ltmc-info: %s: %s\n", input.c_str(),
                 error.empty() ? "the file ends without its final chunk" : error.c_str());
    return 1;
  }
  return 0;
}
