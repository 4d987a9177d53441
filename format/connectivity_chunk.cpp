#include "format/connectivity_chunk.h"

#include "bitstream/byte_reader.h"
#include "bitstream/byte_writer.h"
#include "bitstream/zstd_block.h"

namespace ltmc::format {

// Each face as three signed deltas: its first corner against the previous face's first corner, and
// the other two against its own first corner. Neighbouring faces share vertices, so the deltas are small.
std::vector<uint8_t> serialize_connectivity(const std::vector<uint32_t>& faces) {
  ByteWriter w;
  int64_t previous = 0;
  for (size_t f = 0; f + 2 < faces.size(); f += 3) {
    int64_t a = faces[f], b = faces[f + 1], c = faces[f + 2];
    w.svarint(a - previous);
    w.svarint(b - a);
    w.svarint(c - a);
    previous = a;
  }
  return zstd_compress_block(w.data(), 19);
}

bool parse_connectivity(const std::vector<uint8_t>& payload, uint32_t vertex_count, uint32_t face_count,
                        std::vector<uint32_t>& faces, std::string& error) {
  std::vector<uint8_t> raw;
  // Each delta is a varint of at most 10 bytes; a larger block is malformed.
  if (!zstd_decompress_block(payload.data(), payload.size(), size_t(face_count) * 30, raw, error)) {
    error = "connectivity: " + error;
    return false;
  }
  ByteReader r(raw.data(), raw.size());
  faces.assign(size_t(face_count) * 3, 0);
  int64_t previous = 0;
  for (size_t f = 0; f < face_count; ++f) {
    int64_t a = previous + r.svarint();
    int64_t b = a + r.svarint();
    int64_t c = a + r.svarint();
    if (!r.ok()) break;
    if (a < 0 || b < 0 || c < 0 || a >= vertex_count || b >= vertex_count || c >= vertex_count) {
      error = "connectivity: face " + std::to_string(f) + " names a vertex past the " + std::to_string(vertex_count) +
              " vertices";
      return false;
    }
    faces[3 * f] = uint32_t(a);
    faces[3 * f + 1] = uint32_t(b);
    faces[3 * f + 2] = uint32_t(c);
    previous = a;
  }
  if (!r.ok() || !r.at_end()) {
    error = "connectivity: the face list has the wrong length";
    return false;
  }
  return true;
}

}  // namespace ltmc::format
