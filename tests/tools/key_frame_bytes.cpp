// key_frame_bytes FILE.ltmc...: where the bytes of .ltmc files go, with each KEYF split into its
// fields (Draco mesh, vertex map, loose positions, skipped faces, anchors), one line per file and
// the mean over the files. For the baseline of frames coded one by one
// (tests/bench/per_frame_baseline.sh): what LTMC spends beyond the Draco mesh. The map's line also
// says what it would cost as deltas or plain values, and how many entries the neighbour code had
// to escape, which tells how coherent the input's vertex order is. A measurement tool, built only
// when asked for by name; it reads the format's chunks as they stand at format 1.7.
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "bitstream/byte_source.h"
#include "bitstream/byte_writer.h"
#include "codec/common/draco_points.h"
#include "codec/common/vertex_map_neighbours.h"
#include "format/chunk_reader.h"
#include "format/container.h"
#include "format/key_frame_chunk.h"
#include "format/sequence_header.h"

namespace {

using Bytes = std::map<std::string, double>;

// The parts that add up to the file, in the order printed.
const char* const kParts[] = {"file_header", "SEQH",       "CONK",  "KEYF_chunk",    "KEYF_flags",
                              "draco",       "vertex_map", "loose", "skipped_faces", "anchors",
                              "KEYF_rest",   "sidx",       "FEND",  "other"};
// Not parts of the file: what the map would cost otherwise, and counts.
const char* const kFigures[] = {"map_as_deltas", "map_as_values", "map_escapes", "skipped_count", "vertices"};

size_t varint_bytes(uint64_t value) {
  ltmc::ByteWriter w;
  w.varint(value);
  return w.size();
}

// Bytes of an ascending list as the KEYF writes it: a count, then gaps.
size_t ascending_bytes(const std::vector<uint32_t>& values) {
  ltmc::ByteWriter w;
  w.varint(values.size());
  for (size_t i = 0; i < values.size(); ++i) w.varint(i == 0 ? values[i] : values[i] - values[i - 1] - 1);
  return w.size();
}

void add_key_frame(const std::vector<uint8_t>& payload, const ltmc::format::SequenceHeader& header, Bytes& b) {
  ltmc::format::KeyFrameChunk k;
  std::string error;
  if (!ltmc::format::parse(payload, header, ltmc::format::DecodeLimits{}, k, error)) throw std::runtime_error(error);
  const size_t draco = varint_bytes(k.draco_mesh.size()) + k.draco_mesh.size();
  const size_t map = k.has_vertex_map ? ltmc::format::vertex_map_bytes(k, k.vertex_map_by_neighbours) : 0;
  const size_t loose = varint_bytes(k.loose_positions.size() / 3) + 4 * k.loose_positions.size();
  const size_t skipped = ascending_bytes(k.skipped_faces), anchors = ascending_bytes(k.anchors);
  b["KEYF_chunk"] += ltmc::format::kChunkOverhead;
  b["KEYF_flags"] += 5;  // frame index and flags
  b["draco"] += draco;
  b["vertex_map"] += map;
  b["loose"] += loose;
  b["skipped_faces"] += skipped;
  b["anchors"] += anchors;
  b["KEYF_rest"] += payload.size() - 5 - draco - map - loose - skipped - anchors;  // residual modes
  b["skipped_count"] += k.skipped_faces.size();
  if (!k.has_vertex_map) return;
  if (k.vertex_map_by_neighbours) {  // the map itself, for its other codings
    std::vector<float> points;
    std::vector<uint32_t> faces;
    if (!ltmc::decode_draco_points(k.draco_mesh.data(), k.draco_mesh.size(), header.face_count, points, error,
                                   &faces) ||
        !ltmc::vertex_map_from_neighbours(k.vertex_map_code, faces, uint32_t(points.size() / 3), k.vertex_map, error))
      throw std::runtime_error(error);
    b["map_escapes"] += k.vertex_map_code.escapes.size();
  }
  k.vertex_map_as_deltas = true;
  b["map_as_deltas"] += ltmc::format::vertex_map_bytes(k, false);
  k.vertex_map_as_deltas = false;
  b["map_as_values"] += ltmc::format::vertex_map_bytes(k, false);
}

Bytes file_bytes(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) throw std::runtime_error("cannot open");
  ltmc::StdioSource source(file);
  ltmc::format::ChunkReader reader(source, ltmc::format::DecodeLimits{}.max_chunk_size);
  Bytes b;
  ltmc::format::SequenceHeader header;
  ltmc::format::Chunk chunk;
  std::string error;
  bool read = reader.read_file_header();
  b["file_header"] = ltmc::format::kFileHeaderSize;
  while (read && reader.next(chunk)) {
    const std::string name = ltmc::format::chunk_name(chunk.type);
    const double whole = double(chunk.payload.size() + ltmc::format::kChunkOverhead);
    if (name == "KEYF") {
      add_key_frame(chunk.payload, header, b);
    } else if (name == "SEQH" || name == "CONK" || name == "sidx" || name == "FEND") {
      if (name == "SEQH" && !ltmc::format::parse(chunk.payload, ltmc::format::DecodeLimits{}, header, error))
        throw std::runtime_error(error);
      b[name] += whole;
    } else {
      b["other"] += whole;
    }
  }
  std::fclose(file);
  if (!reader.error().empty()) throw std::runtime_error(reader.error());
  b["vertices"] = header.vertex_count;
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: key_frame_bytes FILE.ltmc...\n");
    return 2;
  }
  Bytes sum;
  for (int a = 1; a < argc; ++a) {
    Bytes b;
    try {
      b = file_bytes(argv[a]);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "key_frame_bytes: %s: %s\n", argv[a], e.what());
      return 1;
    }
    double total = 0;
    std::printf("%s:", argv[a]);
    for (const char* part : kParts) {
      std::printf(" %s %g", part, b[part]);
      total += b[part];
      sum[part] += b[part];
    }
    for (const char* figure : kFigures) {
      std::printf(" %s %g", figure, b[figure]);
      sum[figure] += b[figure];
    }
    std::printf(" total %g\n", total);
    sum["total"] += total;
  }
  const double n = argc - 1;
  std::printf("mean of %d files (bytes; bits per vertex):\n", argc - 1);
  for (const char* part : kParts)
    std::printf("  %-14s %9.1f  %6.3f\n", part, sum[part] / n, 8 * sum[part] / sum["vertices"]);
  std::printf("  %-14s %9.1f  %6.3f\n", "total", sum["total"] / n, 8 * sum["total"] / sum["vertices"]);
  for (const char* figure : kFigures) std::printf("  %-14s %9.1f\n", figure, sum[figure] / n);
  return 0;
}
