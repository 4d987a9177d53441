#pragma once
// An intermediate frame's label changes (spec §3.4): a bitmask of ⌈F/8⌉ bytes, set for each face
// whose cluster label changes, then the new labels in face order, one byte each (k ≤ 256) or two.
// INTF holds one frame's in a block of its own; INTG (1.6) the frames' one after another in one.
#include <cstdint>
#include <string>
#include <vector>

#include "bitstream/byte_reader.h"
#include "bitstream/byte_writer.h"

namespace ltmc::format {

// Labels are one byte when every cluster index fits in one, two bytes otherwise.
inline size_t label_width(uint32_t cluster_count) { return cluster_count <= 256 ? 1 : 2; }
// The most bytes one frame's label changes can take.
inline uint64_t label_changes_bound(uint32_t face_count, uint32_t cluster_count) {
  return (uint64_t(face_count) + 7) / 8 + uint64_t(face_count) * label_width(cluster_count);
}

// `changed_faces` ascending, each below face_count; `new_labels` one per changed face.
void write_label_changes(ByteWriter& w, uint32_t face_count, uint32_t cluster_count,
                         const std::vector<uint32_t>& changed_faces, const std::vector<uint32_t>& new_labels);
// One frame's label changes from `r`: the mask, then as many labels as it has set bits. Rejects set
// padding bits, labels cut short and a label ≥ cluster_count ("<chunk>: …"); leaves `r` after them.
bool read_label_changes(ByteReader& r, const char* chunk, uint32_t face_count, uint32_t cluster_count,
                        std::vector<uint32_t>& changed_faces, std::vector<uint32_t>& new_labels, std::string& error);

}  // namespace ltmc::format
