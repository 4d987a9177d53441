// ltmc-info FILE [--json]: header fields, GOP layout, bytes and bpvf per chunk type, and per GOP
// its settings (cluster counts, residual modes and their steps) and bytes. Parses the chunks; it
// does not decode geometry.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <map>

#include "bitstream/byte_reader.h"
#include "bitstream/byte_source.h"
#include "format/chunk_reader.h"
#include "format/container.h"
#include "format/intermediate_frame_chunk.h"
#include "format/intermediate_gop_chunk.h"
#include "format/key_frame_chunk.h"
#include "format/residual_modes_chunk.h"
#include "format/seek_index_chunk.h"
#include "format/segment_chunk.h"
#include "format/texture_coordinates_chunk.h"
#include "format/sequence_header.h"

namespace {

// One GOP as the file gives it.
struct GopInfo {
  uint32_t first_frame = 0, frames = 0;
  uint64_t bytes = 0;  // its KEYF, RMOD and INTF or INTG chunks
  uint32_t anchors = 0, max_clusters = 0;
  uint32_t vertex_count = 0;  // its segment's
  ltmc::format::ResidualModeFields modes;  // mode_count 0: none
  bool split_mode_coefficients = false;    // its KEYF's flag bit 3: how its RMOD lays them out
};

// One segment (format 1.8): a run of GOPs over one mesh; a file of one topology is one.
struct SegmentInfo {
  uint32_t first_frame = 0, frames = 0, vertex_count = 0, face_count = 0;
  uint64_t bytes = 0;  // its chunks, from its SEQH (with the file header) or SEGM to the next SEGM, sidx or FEND
};

}  // namespace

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
  ltmc::format::SequenceHeader bounds;  // an open-ended file's frame count is FEND's
  uint32_t frames_seen = 0, final_count = 0;
  std::map<std::string, std::pair<uint64_t, uint64_t>> per_type;  // name -> (count, bytes)
  std::vector<std::pair<uint32_t, uint64_t>> key_frames;          // frame, offset
  std::vector<GopInfo> gops;
  std::vector<SegmentInfo> segments;
  bool has_header = false, has_index = false, has_final = false;
  uint32_t uv_count = 0;  // TEXC's table entries (format 1.5), 0 without texture coordinates
  uint8_t uv_bits = 0;
  uint64_t uv_bytes = 0;  // the TEXC chunk, header and CRC included
  std::string error;
  ltmc::format::Chunk chunk;
  bool ok = reader.read_file_header();
  while (ok && reader.next(chunk)) {
    std::string name = ltmc::format::chunk_name(chunk.type);
    per_type[name].first += 1;
    per_type[name].second += chunk.payload.size() + ltmc::format::kChunkOverhead;
    const uint32_t frames_before = frames_seen;
    if (chunk.type == ltmc::format::kSequenceHeaderChunk) {
      if (!ltmc::format::parse(chunk.payload, limits, header, error)) break;
      bounds = ltmc::format::chunk_bounds(header, limits);
      has_header = true;
      segments.push_back({0, 0, header.vertex_count, header.face_count, ltmc::format::kFileHeaderSize});
    } else if (chunk.type == ltmc::format::kSegmentChunk && has_header) {
      ltmc::format::SegmentChunk segment;
      if (!ltmc::format::parse(chunk.payload, bounds, limits, segment, error)) break;
      bounds = ltmc::format::segment_header(bounds, segment);
      segments.push_back({segment.frame_index, 0, segment.vertex_count, segment.face_count, 0});
    } else if (chunk.type == ltmc::format::kKeyFrameChunk && has_header) {
      ltmc::format::KeyFrameChunk key;
      if (!ltmc::format::parse(chunk.payload, bounds, limits, key, error)) break;
      ++frames_seen;
      key_frames.push_back({key.frame_index, chunk.offset});
      GopInfo gop;
      gop.first_frame = key.frame_index;
      gop.frames = 1;
      gop.anchors = uint32_t(key.anchors.size());
      gop.modes = std::move(key.modes);  // format 1.2 keeps them here
      gop.split_mode_coefficients = key.split_mode_coefficients;
      gop.vertex_count = bounds.vertex_count;
      gop.bytes = chunk.payload.size() + ltmc::format::kChunkOverhead;
      gops.push_back(std::move(gop));
    } else if (chunk.type == ltmc::format::kResidualModesChunk && has_header && !gops.empty()) {
      ltmc::format::ResidualModesChunk modes;
      modes.split_coefficients = gops.back().split_mode_coefficients;
      if (!ltmc::format::parse(chunk.payload, bounds, limits, modes, error)) break;
      gops.back().modes = std::move(modes.modes);
      gops.back().bytes += chunk.payload.size() + ltmc::format::kChunkOverhead;
    } else if (chunk.type == ltmc::format::kIntermediateFrameChunk && has_header && !gops.empty()) {
      ltmc::format::IntermediateFrameChunk frame;
      if (!ltmc::format::parse(chunk.payload, bounds, gops.back().anchors, frame, error)) break;
      ++frames_seen;
      gops.back().max_clusters = std::max(gops.back().max_clusters, frame.cluster_count);
      gops.back().frames += 1;
      gops.back().bytes += chunk.payload.size() + ltmc::format::kChunkOverhead;
    } else if (chunk.type == ltmc::format::kIntermediateGopChunk && has_header && !gops.empty()) {
      ltmc::format::IntermediateGopFrames frames;  // format 1.6: the GOP's intermediate frames at once
      if (!frames.parse(chunk.payload, bounds, limits, gops.back().anchors, error)) break;
      frames_seen += frames.frame_count();
      gops.back().frames += frames.frame_count();
      gops.back().bytes += chunk.payload.size() + ltmc::format::kChunkOverhead;
      ltmc::format::IntermediateFrameChunk frame;
      while (frames.frames_left() > 0) {
        frames.next(frame);
        gops.back().max_clusters = std::max(gops.back().max_clusters, frame.cluster_count);
      }
    } else if (chunk.type == ltmc::format::kTextureCoordinatesChunk) {
      if (!ltmc::format::read_texture_coordinates_summary(chunk.payload, uv_bits, uv_count, error)) break;
      uv_bytes = chunk.payload.size() + ltmc::format::kChunkOverhead;
    } else if (chunk.type == ltmc::format::kSeekIndexChunk) {
      std::vector<ltmc::format::SeekEntry> entries;
      std::vector<ltmc::format::SeekSegment> indexed_segments;
      // In an open-ended file the index follows the last frame: the frames seen bound it.
      has_index = has_header && ltmc::format::parse_seek_index(
                                    chunk.payload, header.frame_count ? header.frame_count : frames_seen, entries, error,
                                    header.segmented ? &indexed_segments : nullptr);
      continue;
    } else if (chunk.type == ltmc::format::kFinalChunk) {
      has_final = ltmc::format::parse_final(chunk.payload, final_count);
      continue;
    }
    if (!segments.empty()) {
      segments.back().bytes += chunk.payload.size() + ltmc::format::kChunkOverhead;
      segments.back().frames += frames_seen - frames_before;
    }
  }
  std::fclose(file);
  if (error.empty()) error = reader.error();
  if (!has_header) {
    std::fprintf(stderr, "ltmc-info: %s: %s\n", input.c_str(), error.empty() ? "no sequence header" : error.c_str());
    return 1;
  }
  const uint64_t file_bytes = reader.offset();
  const bool open_ended = header.frame_count == 0;
  // An open-ended file's count: its FEND's, or the frames it holds so far.
  const uint32_t frame_count = !open_ended ? header.frame_count : has_final ? final_count : frames_seen;
  // Each segment's frames count with its own vertices (frames not seen yet, the first segment's).
  double vertex_frames = 0;
  uint32_t frames_in_segments = 0;
  for (const SegmentInfo& segment : segments) {
    vertex_frames += double(segment.vertex_count) * segment.frames;
    frames_in_segments += segment.frames;
  }
  if (frame_count > frames_in_segments) vertex_frames += double(header.vertex_count) * (frame_count - frames_in_segments);
  auto bpvf = [&](uint64_t bytes) { return 8.0 * double(bytes) / vertex_frames; };
  auto gop_bpvf = [&](const GopInfo& g) { return 8.0 * double(g.bytes) / (double(g.vertex_count) * g.frames); };
  auto segment_bpvf = [&](const SegmentInfo& g) {
    return 8.0 * double(g.bytes) / (double(g.vertex_count) * std::max(g.frames, 1u));
  };
  if (json) {
    std::printf("{\"file\": \"%s\", \"version\": \"%u.%u\", \"bytes\": %llu, \"bpvf\": %.6g, \"vertices\": %u, "
                "\"faces\": %u, \"frames\": %u, \"fps\": %g, \"gop\": %u, \"max_clusters\": %u, \"key_frame_qp\": %u, "
                "\"open_ended\": %s, \"seek_index\": %s, \"complete\": %s, \"uv_count\": %u, \"uv_bits\": %u, "
                "\"uv_bytes\": %llu, \"uv_bpvf\": %.6g, \"key_frames\": [",
                input.c_str(), ltmc::format::kVersionMajor, reader.minor_version(),
                static_cast<unsigned long long>(file_bytes), bpvf(file_bytes), header.vertex_count, header.face_count,
                frame_count, header.frames_per_second, header.gop_length, header.max_clusters, header.key_frame_qp,
                open_ended ? "true" : "false", has_index ? "true" : "false",
                has_final && error.empty() ? "true" : "false", uv_count, unsigned(uv_bits),
                static_cast<unsigned long long>(uv_bytes), bpvf(uv_bytes));
    for (size_t i = 0; i < key_frames.size(); ++i)
      std::printf("%s{\"frame\": %u, \"offset\": %llu}", i ? ", " : "", key_frames[i].first,
                  static_cast<unsigned long long>(key_frames[i].second));
    std::printf("], \"segments\": [");
    for (size_t i = 0; i < segments.size(); ++i) {
      const SegmentInfo& g = segments[i];
      std::printf("%s{\"first_frame\": %u, \"frames\": %u, \"vertices\": %u, \"faces\": %u, \"bytes\": %llu, "
                  "\"bpvf\": %.6g}",
                  i ? ", " : "", g.first_frame, g.frames, g.vertex_count, g.face_count,
                  static_cast<unsigned long long>(g.bytes), segment_bpvf(g));
    }
    std::printf("], \"chunks\": {");
    bool first = true;
    for (const auto& [name, stats] : per_type) {
      std::printf("%s\"%s\": {\"count\": %llu, \"bytes\": %llu, \"bpvf\": %.6g}", first ? "" : ", ", name.c_str(),
                  static_cast<unsigned long long>(stats.first), static_cast<unsigned long long>(stats.second),
                  bpvf(stats.second));
      first = false;
    }
    std::printf("}, \"gops\": [");
    for (size_t i = 0; i < gops.size(); ++i) {
      const GopInfo& g = gops[i];
      std::printf("%s{\"first_frame\": %u, \"frames\": %u, \"bytes\": %llu, \"bpvf\": %.6g, \"clusters\": %u, "
                  "\"anchors\": %u, \"modes\": %u, \"mode_coefficient_step_shift\": %d, \"mode_value_step_log2\": %d}",
                  i ? ", " : "", g.first_frame, g.frames, static_cast<unsigned long long>(g.bytes), gop_bpvf(g),
                  g.max_clusters, g.anchors, g.modes.mode_count, g.modes.coefficient_step_shift, g.modes.mode_step_log2);
    }
    std::printf("]}\n");
  } else {
    std::printf("%s: LTMC version %u.%u, %llu bytes, %.3f bpvf\n", input.c_str(), ltmc::format::kVersionMajor,
                reader.minor_version(), static_cast<unsigned long long>(file_bytes), bpvf(file_bytes));
    if (header.segmented)
      std::printf("  %zu segments (the topology changes), %u frames at %g fps\n", segments.size(), frame_count,
                  header.frames_per_second);
    else
      std::printf("  %u vertices, %u faces, %u frames at %g fps%s\n", header.vertex_count, header.face_count,
                  frame_count, header.frames_per_second,
                  !open_ended ? "" : has_final ? " (open-ended: the count is FEND's)" : " so far (open-ended, no FEND yet)");
    if (header.segmented) {
      std::printf("  segments (first frame, frames: vertices, faces; bytes, bpvf)\n");
      for (const SegmentInfo& g : segments)
        std::printf("  %6u %5u: %8u vertices, %8u faces; %9llu bytes %8.3f bpvf\n", g.first_frame, g.frames,
                    g.vertex_count, g.face_count, static_cast<unsigned long long>(g.bytes), segment_bpvf(g));
    }
    std::printf("  GOP %u, up to %u clusters, key frames at Draco qp %u, matrix step 2^-%u\n", header.gop_length,
                header.max_clusters, header.key_frame_qp, header.matrix_step_log2);
    std::printf("  key frames at:");
    for (const auto& k : key_frames) std::printf(" %u", k.first);
    std::printf("\n  seek index: %s\n", has_index ? "yes" : "no");
    if (uv_count > 0)
      std::printf("  texture coordinates: %u pairs at %u bits, %llu bytes, %.3f bpvf\n", uv_count, unsigned(uv_bits),
                  static_cast<unsigned long long>(uv_bytes), bpvf(uv_bytes));
    else
      std::printf("  texture coordinates: none\n");
    for (const auto& [name, stats] : per_type)
      std::printf("  %-5s %6llu chunks %10llu bytes %8.3f bpvf\n", name.c_str(),
                  static_cast<unsigned long long>(stats.first), static_cast<unsigned long long>(stats.second),
                  bpvf(stats.second));
    std::printf("  GOPs (first frame, frames: bytes, bpvf; clusters, anchors; residual modes)\n");
    for (const GopInfo& g : gops) {
      std::printf("  %6u %5u: %9llu bytes %8.3f bpvf; %4u clusters, %4u anchors; ", g.first_frame, g.frames,
                  static_cast<unsigned long long>(g.bytes), gop_bpvf(g), g.max_clusters, g.anchors);
      if (g.modes.mode_count > 0)
        std::printf("%u modes, coefficient step anchor step · 2^%d, values 2^-%d\n", g.modes.mode_count,
                    g.modes.coefficient_step_shift, g.modes.mode_step_log2);
      else
        std::printf("no modes\n");
    }
  }
  if (!error.empty() || !has_final) {
    std::fprintf(stderr, "ltmc-info: %s: %s\n", input.c_str(),
                 error.empty() ? "the file ends without its final chunk" : error.c_str());
    return 1;
  }
  return 0;
}
