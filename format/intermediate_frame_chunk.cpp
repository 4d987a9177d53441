#include "format/intermediate_frame_chunk.h"

#include "format/block_field.h"

namespace ltmc::format {
namespace {

// Labels are one byte when every cluster index fits in one, two bytes otherwise.
size_t label_width(uint32_t cluster_count) { return cluster_count <= 256 ? 1 : 2; }

}  // namespace

std::vector<uint8_t> serialize(const IntermediateFrameChunk& c, uint32_t face_count, IntermediateFrameLayout* layout) {
  ByteWriter w;
  w.u32(c.frame_index);
  w.u8(uint8_t((c.has_label_changes ? 1 : 0) | (c.anchors_compressed ? 2 : 0)));
  w.varint(c.cluster_count);
  size_t header_end = w.size();
  if (c.has_label_changes) {
    // A bit per face (set: the label changes), then the new labels: two runs that zstd models well.
    std::vector<uint8_t> raw((face_count + 7) / 8, 0);
    for (uint32_t f : c.changed_faces) raw[f >> 3] |= uint8_t(1u << (f & 7));
    size_t width = label_width(c.cluster_count);
    for (uint32_t label : c.new_labels) {
      raw.push_back(uint8_t(label));
      if (width == 2) raw.push_back(uint8_t(label >> 8));
    }
    write_block_field(w, raw);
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
    size_t width = label_width(c.cluster_count);
    size_t mask_bytes = (size_t(h.face_count) + 7) / 8;
    std::vector<uint8_t> raw;
    if (!read_block_field(r, kChunk, "label", "labels", mask_bytes + size_t(h.face_count) * width, raw, error)) return false;
    if (raw.size() < mask_bytes) return error = "intermediate frame: label block too short", false;
    for (uint32_t f = 0; f < h.face_count; ++f)
      if (raw[f >> 3] >> (f & 7) & 1) c.changed_faces.push_back(f);
    for (size_t bit = h.face_count; bit < mask_bytes * 8; ++bit)
      if (raw[bit >> 3] >> (bit & 7) & 1) return error = "intermediate frame: label mask padding is not zero", false;
    if (raw.size() != mask_bytes + c.changed_faces.size() * width)
      return error = "intermediate frame: label count does not match the mask", false;
    c.new_labels.resize(c.changed_faces.size());
    const uint8_t* p = raw.data() + mask_bytes;
    for (auto& label : c.new_labels) {
      label = width == 1 ? p[0] : uint32_t(p[0] | p[1] << 8);
      p += width;
      if (label >= c.cluster_count) return error = "intermediate frame: label past the cluster count", false;
    }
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
