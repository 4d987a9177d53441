#pragma once
// SEGM (since 1.8, spec §3.2c): the start of a segment, a run of GOPs over one mesh, in a file
// whose topology changes (a volumetric capture in tracked segments, a remeshed simulation). It
// gives the segment's vertex and face counts and anchor step; its TEXC, CONN or CONK and first
// KEYF follow, as a file's do after SEQH.
#include <cstdint>
#include <string>
#include <vector>

#include "format/container.h"
#include "format/decode_error.h"
#include "format/sequence_header.h"

namespace ltmc::format {

constexpr uint32_t kSegmentChunk = fourcc('S', 'E', 'G', 'M');

struct SegmentChunk {
  uint32_t frame_index = 0;  // the segment's first frame
  uint32_t vertex_count = 0;
  uint32_t face_count = 0;
  double anchor_step = 0;
};

std::vector<uint8_t> serialize(const SegmentChunk& segment);
// Checked against the file's header as bounds (chunk_bounds: its frame count and max_clusters)
// and the limits, as SEQH's counts are (R22, R17). False with `error` and `kind` (kLimit or
// kMalformed).
bool parse(const std::vector<uint8_t>& payload, const SequenceHeader& bounds, const DecodeLimits& limits,
           SegmentChunk& segment, std::string& error, DecodeErrorKind* kind = nullptr);

// The header that the segment's chunks are read against: the file's, with the segment's counts
// and anchor step.
SequenceHeader segment_header(const SequenceHeader& file, const SegmentChunk& segment);

}  // namespace ltmc::format
