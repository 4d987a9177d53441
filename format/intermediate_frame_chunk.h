#pragma once
// INTF: one intermediate frame. Which faces changed cluster since the previous frame, one matrix
// per cluster, and the anchors' positions; all as integers predicted from the previous frame.
#include <cstdint>
#include <string>
#include <vector>

#include "format/sequence_header.h"

namespace ltmc::format {

struct IntermediateFrameChunk {
  uint32_t frame_index = 0;
  // False: every face keeps the label it had in the previous frame of the GOP (all 0 at its start).
  bool has_label_changes = false;
  std::vector<uint32_t> changed_faces;  // ascending face indices whose label changes
  std::vector<uint32_t> new_labels;     // their new labels, each below cluster_count
  uint32_t cluster_count = 0;
  std::vector<int32_t> matrix_residuals;  // 9 per cluster, row-major, against the previous frame's
  std::vector<int32_t> anchor_residuals;  // x y z per anchor, against the previous frame's
  // True (format 1.1, flag bit 1): the anchor residuals are a zstd block of their own; false (1.0):
  // plain svarints at the end of the chunk, a byte or more each.
  bool anchors_compressed = true;
};

struct IntermediateFrameLayout {
  size_t label_bytes = 0;
  size_t matrix_bytes = 0;
  size_t anchor_bytes = 0;
  size_t header_bytes = 0;
};

std::vector<uint8_t> serialize(const IntermediateFrameChunk& chunk, uint32_t face_count,
                               IntermediateFrameLayout* layout = nullptr);
// anchor_count comes from the GOP's key frame. Checks counts, indices and label values.
bool parse(const std::vector<uint8_t>& payload, const SequenceHeader& header, uint32_t anchor_count,
           IntermediateFrameChunk& chunk, std::string& error);

}  // namespace ltmc::format
