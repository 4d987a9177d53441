#include "format/label_changes.h"

namespace ltmc::format {

void write_label_changes(ByteWriter& w, uint32_t face_count, uint32_t cluster_count,
                         const std::vector<uint32_t>& changed_faces, const std::vector<uint32_t>& new_labels) {
  // A bit per face (set: the label changes), then the new labels: two runs that zstd models well.
  std::vector<uint8_t> mask((size_t(face_count) + 7) / 8, 0);
  for (uint32_t f : changed_faces) mask[f >> 3] |= uint8_t(1u << (f & 7));
  w.bytes(mask);
  const size_t width = label_width(cluster_count);
  for (uint32_t label : new_labels) {
    w.u8(uint8_t(label));
    if (width == 2) w.u8(uint8_t(label >> 8));
  }
}

bool read_label_changes(ByteReader& r, const char* chunk, uint32_t face_count, uint32_t cluster_count,
                        std::vector<uint32_t>& changed_faces, std::vector<uint32_t>& new_labels, std::string& error) {
  const std::string prefix = std::string(chunk) + ": ";
  const size_t mask_bytes = (size_t(face_count) + 7) / 8;
  const uint8_t* mask = r.bytes(mask_bytes);
  if (!mask) return error = prefix + "label block too short", false;
  changed_faces.clear();
  for (uint32_t f = 0; f < face_count; ++f)
    if (mask[f >> 3] >> (f & 7) & 1) changed_faces.push_back(f);
  for (size_t bit = face_count; bit < mask_bytes * 8; ++bit)
    if (mask[bit >> 3] >> (bit & 7) & 1) return error = prefix + "label mask padding is not zero", false;
  const size_t width = label_width(cluster_count);
  if (changed_faces.size() * width > r.remaining())
    return error = prefix + "label count does not match the mask", false;
  new_labels.resize(changed_faces.size());
  for (auto& label : new_labels) {
    label = width == 1 ? r.u8() : r.u16();
    if (label >= cluster_count) return error = prefix + "label past the cluster count", false;
  }
  return true;
}

}  // namespace ltmc::format
