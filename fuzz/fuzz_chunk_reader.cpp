// Fuzz target: the container layer. Reads the file header and every chunk with ChunkReader, and
// parses each known payload (SEQH, CONN, KEYF, RMOD, INTF, INTG, sidx, FEND) with its format parser, checking what the parsers promise about what
// they accept (indices in range, ascending lists, finite floats, sizes matching counts).
// Input: raw .ltmc bytes. Each input runs as it is and, if that changes it, once more with every
// chunk's CRC recomputed (chunk_crc_repair.h), so that mutated payloads reach their parsers.
// libFuzzer builds mutate inputs as chunks and zstd blocks (structure_mutator.h).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bitstream/byte_source.h"
#include "fuzz/chunk_crc_repair.h"
#include "format/chunk_reader.h"
#include "format/connectivity_chunk.h"
#include "format/container.h"
#include "format/intermediate_frame_chunk.h"
#include "format/intermediate_gop_chunk.h"
#include "format/decode_error.h"
#include "format/key_frame_chunk.h"
#include "format/residual_modes_chunk.h"
#include "format/seek_index_chunk.h"
#include "format/segment_chunk.h"
#include "format/sequence_header.h"
#ifdef LTMC_FUZZ_STRUCTURE_MUTATOR
#include "fuzz/structure_mutator.h"
#endif

namespace {

using namespace ltmc;

// Any broken promise is a bug the fuzzer must report.
void check(bool condition) {
  if (!condition) __builtin_trap();
}

bool ascending_below(const std::vector<uint32_t>& values, uint64_t bound) {
  for (size_t i = 0; i < values.size(); ++i) {
    if (values[i] >= bound) return false;
    if (i > 0 && values[i] <= values[i - 1]) return false;
  }
  return true;
}

// Small enough that no header can make the parsers allocate much.
format::DecodeLimits fuzz_limits() {
  format::DecodeLimits limits;
  limits.max_vertices = 1u << 16;
  limits.max_faces = 1u << 17;
  limits.max_clusters = 1024;
  limits.max_anchors = 1u << 16;
  limits.max_chunk_size = 1u << 20;
  return limits;
}

void check_header(const format::SequenceHeader& h, const format::DecodeLimits& limits) {
  check(h.vertex_count > 0 && h.vertex_count <= limits.max_vertices);
  check(h.face_count > 0 && h.face_count <= limits.max_faces);
  check(h.frame_count <= limits.max_frames);  // 0: open-ended (1.4)
  check(h.max_clusters > 0 && h.max_clusters <= limits.max_clusters);
  check(std::isfinite(h.frames_per_second) && h.frames_per_second > 0);
  check(std::isfinite(h.anchor_step) && h.anchor_step > 0);
  check(h.matrix_step_log2 <= 30);
}

// What the residual mode fields promise once parsed, in a KEYF (1.2) or an RMOD (1.3).
void check_modes(const format::ResidualModeFields& modes, const format::SequenceHeader& h) {
  check(modes.mode_count <= format::kMaxResidualModes);
  check(modes.coefficient_residuals.size() == size_t(h.vertex_count) * modes.mode_count);
  check(modes.mode_value_residuals.size() == size_t(modes.mode_frames) * 3 * modes.mode_count);
  if (modes.mode_count > 0) check(modes.mode_step_log2 >= 1 && modes.mode_step_log2 <= format::kMaxModeStepLog2);
}

void check_key_frame(const format::KeyFrameChunk& key, const format::SequenceHeader& h,
                     const format::DecodeLimits& limits) {
  check(key.frame_index < h.frame_count);
  if (key.has_vertex_map && key.vertex_map_by_neighbours) {  // 1.6: the map follows with the Draco faces
    check(key.vertex_map.empty() && !key.vertex_map_as_deltas);
    check(key.vertex_map_code.symbols.size() == h.vertex_count);
    size_t escapes = 0;
    for (uint32_t s : key.vertex_map_code.symbols) escapes += s == 0;
    check(key.vertex_map_code.escapes.size() == escapes);
  } else if (key.has_vertex_map) {
    check(key.vertex_map.size() == h.vertex_count);
    for (uint32_t v : key.vertex_map) check(v <= limits.max_vertices);
  } else {
    check(key.vertex_map.empty());
  }
  check(key.loose_positions.size() % 3 == 0 && key.loose_positions.size() / 3 <= h.vertex_count);
  for (float p : key.loose_positions) check(std::isfinite(p));
  check(key.skipped_faces.size() <= h.face_count && ascending_below(key.skipped_faces, h.face_count));
  check(key.anchors.size() <= limits.max_anchors && ascending_below(key.anchors, h.vertex_count));
  check_modes(key.modes, h);
}

void check_intermediate(const format::IntermediateFrameChunk& frame, const format::SequenceHeader& h,
                        uint32_t anchor_count) {
  check(frame.frame_index < h.frame_count);
  check(frame.cluster_count > 0 && frame.cluster_count <= h.max_clusters);
  check(frame.changed_faces.size() == frame.new_labels.size());
  if (!frame.has_label_changes) check(frame.changed_faces.empty());
  check(ascending_below(frame.changed_faces, h.face_count));
  for (uint32_t label : frame.new_labels) check(label < frame.cluster_count);
  check(frame.matrix_residuals.size() == size_t(frame.cluster_count) * 9);
  check(frame.anchor_residuals.size() == size_t(anchor_count) * 3);
}

void read_all(const uint8_t* data, size_t size) {
  const format::DecodeLimits limits = fuzz_limits();
  MemorySource source(data, size);
  format::ChunkReader reader(source, limits.max_chunk_size);
  if (!reader.read_file_header()) {
    check(!reader.error().empty() && reader.error_kind() != format::DecodeErrorKind::kNone);
    return;
  }
  check(reader.offset() == format::kFileHeaderSize);

  bool have_header = false;
  format::SequenceHeader header;
  uint32_t anchor_count = 0;  // from the last key frame that parsed
  bool split_mode_coefficients = false;  // likewise, its flag bit 3 (its RMOD's layout)
  format::Chunk chunk;
  uint64_t previous_end = reader.offset();
  while (reader.next(chunk)) {
    check(chunk.offset == previous_end);
    check(chunk.payload.size() <= limits.max_chunk_size);
    check(reader.offset() == chunk.offset + format::kChunkOverhead + chunk.payload.size());
    previous_end = reader.offset();
    check(!format::chunk_name(chunk.type).empty());
    std::string error;
    switch (chunk.type) {
      case format::kSequenceHeaderChunk: {
        format::SequenceHeader parsed;
        if (format::parse(chunk.payload, limits, parsed, error)) {
          check_header(parsed, limits);
          check(format::serialize(parsed) == chunk.payload);  // the header has one encoding
          header = parsed;
          have_header = true;
        } else {
          check(!error.empty());
        }
        break;
      }
      case format::kConnectivityChunk: {
        if (!have_header) break;
        std::vector<uint32_t> faces;
        if (format::parse_connectivity(chunk.payload, header.vertex_count, header.face_count, faces, error)) {
          check(faces.size() == size_t(header.face_count) * 3);
          for (uint32_t v : faces) check(v < header.vertex_count);
        } else {
          check(!error.empty());
        }
        break;
      }
      case format::kKeyFrameChunk: {
        if (!have_header) break;
        format::KeyFrameChunk key;
        if (format::parse(chunk.payload, header, limits, key, error)) {
          check_key_frame(key, header, limits);
          anchor_count = uint32_t(key.anchors.size());
          split_mode_coefficients = key.split_mode_coefficients;
        } else {
          check(!error.empty());
        }
        break;
      }
      case format::kResidualModesChunk: {
        if (!have_header) break;
        format::ResidualModesChunk modes;
        modes.split_coefficients = split_mode_coefficients;
        if (format::parse(chunk.payload, header, limits, modes, error)) {
          check(modes.modes.mode_count >= 1 && modes.frame_index < header.frame_count);
          check_modes(modes.modes, header);
        } else {
          check(!error.empty());
        }
        break;
      }
      case format::kIntermediateFrameChunk: {
        if (!have_header) break;
        format::IntermediateFrameChunk frame;
        if (format::parse(chunk.payload, header, anchor_count, frame, error)) {
          check_intermediate(frame, header, anchor_count);
        } else {
          check(!error.empty());
        }
        break;
      }
      case format::kIntermediateGopChunk: {  // 1.6: the GOP's intermediate frames in one chunk
        if (!have_header) break;
        format::IntermediateGopFrames frames;
        if (frames.parse(chunk.payload, header, limits, anchor_count, error)) {
          const uint32_t n = frames.frame_count();
          check(n >= 1 && uint64_t(frames.first_frame_index()) + n <= header.frame_count);
          format::IntermediateGopChunk again{frames.first_frame_index(), {}};
          while (frames.frames_left() > 0) {
            format::IntermediateFrameChunk frame;
            frames.next(frame);
            check_intermediate(frame, header, anchor_count);
            check(frame.frame_index == again.frame_index + again.frames.size());
            again.frames.push_back(std::move(frame));
          }
          // What it accepts, written again, parses to the same frames.
          format::IntermediateGopFrames reparsed;
          check(reparsed.parse(format::serialize(again, header.face_count), header, limits, anchor_count, error) &&
                reparsed.frame_count() == n);
        } else {
          check(!error.empty());
        }
        break;
      }
      case format::kSegmentChunk: {  // 1.8: read against the header as bounds; the next chunks take its counts
        if (!have_header) break;
        format::SegmentChunk segment;
        if (format::parse(chunk.payload, format::chunk_bounds(header, limits), limits, segment, error)) {
          check(segment.vertex_count > 0 && segment.vertex_count <= limits.max_vertices);
          check(segment.face_count > 0 && segment.face_count <= limits.max_faces);
          check(std::isfinite(segment.anchor_step) && segment.anchor_step > 0);
          check(format::serialize(segment) == chunk.payload);  // one encoding, as SEQH's
          header = format::segment_header(header, segment);
        } else {
          check(!error.empty());
        }
        break;
      }
      case format::kFinalChunk: {
        uint32_t frame_count = 0;
        bool parsed = format::parse_final(chunk.payload, frame_count);
        check(parsed == (chunk.payload.size() == 4));
        if (parsed) check(format::serialize_final(frame_count) == chunk.payload);
        break;
      }
      case format::kSeekIndexChunk: {
        if (!have_header) break;
        std::vector<format::SeekEntry> entries;
        std::vector<format::SeekSegment> segments;  // 1.8: listed after the entries in a segmented file
        if (format::parse_seek_index(chunk.payload, header.frame_count, entries, error,
                                     header.segmented ? &segments : nullptr)) {
          check(entries.size() <= header.frame_count);
          for (size_t i = 0; i < entries.size(); ++i) {
            check(entries[i].frame_index < header.frame_count);
            if (i > 0) check(entries[i].frame_index > entries[i - 1].frame_index && entries[i].offset > entries[i - 1].offset);
          }
          for (size_t i = 0; i < segments.size(); ++i) {
            const uint32_t e = segments[i].first_entry;
            check(e > 0 && e < entries.size() && (i == 0 || e > segments[i - 1].first_entry));
            check(segments[i].offset > entries[e - 1].offset && segments[i].offset < entries[e].offset);
          }
        } else {
          check(!error.empty());
        }
        break;
      }
      default:
        break;
    }
  }
  // A stop is either a clean end (the reader consumed everything) or damage with a message.
  if (reader.error().empty())
    check(reader.offset() == size && reader.at_end());
  else
    check(reader.error_kind() != format::DecodeErrorKind::kNone);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  read_all(data, size);
  std::vector<uint8_t> repaired(data, data + size);
  if (fuzz::repair_chunk_crcs(repaired)) read_all(repaired.data(), repaired.size());
  return 0;
}

#ifdef LTMC_FUZZ_STRUCTURE_MUTATOR
// libFuzzer only: mutations that keep chunks and zstd blocks well formed (structure_mutator.h).
extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned int seed) {
  return ltmc::fuzz::mutate_ltmc_input(data, size, max_size, seed, 0);
}

extern "C" size_t LLVMFuzzerCustomCrossOver(const uint8_t* data1, size_t size1, const uint8_t* data2, size_t size2,
                                            uint8_t* out, size_t max_out_size, unsigned int seed) {
  return ltmc::fuzz::cross_over_ltmc_inputs(data1, size1, data2, size2, out, max_out_size, seed, 0);
}
#endif
