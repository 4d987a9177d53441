#include "format/intermediate_frame_chunk.h"

#include "format/block_field.h"
#include "format/label_changes.h"

namespace ltmc::format {

std::vector<uint8_t> serialize(const IntermediateFrameChunk& c, uint32_t face_count, IntermediateFrameLayout* layout) {
  ByteWriter w;
  w.u32(c.frame_index);
  w.u8(uint8_t((c.has_label_changes ? 1 : 0) | (c.anchors_compressed ? 2 : 0)));
  w.varint(c.cluster_count);
  size_t header_end = w.size();
  if (c.has_label_changes) {
    ByteWriter labels;
    write_label_changes(labels, face_count, c.cluster_count, c.changed_faces, c.new_labels);
    write_block_field(w, labels.take());
  }
  size_t labels_end = w.size();
  write_block_field(w, svarint_bytes(c.matrix_residuals));
  size_t matrices_end = w.size();
  if (c.anchors_compressed) {
    write_block_field(w, svarint_bytes(c.anchor_residuals));
  } else {
    w.bytes(svarint_bytes(c.anchor_residuals));
  }
  if (layout) {
    layout->header_bytes = header_end;
    layout->label_bytes = labels_end - header_end;
    layout->matrix_bytes = matrices_end - labels_end;
    layout->anchor_bytes = w.size() - matrices_end;
  }
  return w.take();
}

bool parse(const std::vector<uint8_t>& payload, const SequenceHeader& h, uint32_t anchor_count,
           IntermediateFrameChunk& c, std::string& error) {
  constexpr const char* kChunk = "intermediate frame";
  ByteReader r(payload.data(), payload.size());
  c.frame_index = r.u32();
  uint8_t flags = r.u8();
  uint64_t clusters = r.varint();
  if (!r.ok()) return error = "intermediate frame chunk is cut short", false;
  if (flags > 3) return error = "intermediate frame: unknown flags", false;
  if (c.frame_index >= h.frame_count) return error = "intermediate frame: frame index past the frame count", false;
  if (clusters == 0 || clusters > h.max_clusters)
    return error = "intermediate frame: cluster count is zero or above the header's maximum", false;
  c.cluster_count = uint32_t(clusters);
  c.has_label_changes = (flags & 1) != 0;
  c.anchors_compressed = (flags & 2) != 0;
  c.changed_faces.clear();
  c.new_labels.clear();
  if (c.has_label_changes) {
    std::vector<uint8_t> raw;
    const uint64_t bound = label_changes_bound(h.face_count, c.cluster_count);
    if (!read_block_field(r, kChunk, "label", "labels", bound, raw, error)) return false;
    ByteReader labels(raw.data(), raw.size());
    if (!read_label_changes(labels, kChunk, h.face_count, c.cluster_count, c.changed_faces, c.new_labels, error))
      return false;
    if (!labels.at_end()) return error = "intermediate frame: label count does not match the mask", false;
  }
  c.matrix_residuals.resize(size_t(c.cluster_count) * 9);
  if (!read_svarint_block(r, kChunk, "matrix", "matrices", "matrix entry", c.matrix_residuals, error)) return false;
  c.anchor_residuals.resize(size_t(anchor_count) * 3);
  if (c.anchors_compressed) {
    if (!read_svarint_block(r, kChunk, "anchor", "anchors", "anchor residual", c.anchor_residuals, error)) return false;
  } else {
    if (size_t(anchor_count) * 3 > r.remaining()) return error = "intermediate frame: anchors cut short", false;
    if (!read_svarints(r, kChunk, "anchor residual", c.anchor_residuals, error)) return false;
  }
  if (!r.ok()) return error = "intermediate frame chunk is cut short", false;
  if (!r.at_end()) return error = "intermediate frame chunk has bytes after its last field", false;
  return true;
}

}  // namespace ltmc::format
