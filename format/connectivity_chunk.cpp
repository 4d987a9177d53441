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
  // The deltas are untrusted and may be anything in int64; the corners they lead to are valid
  // vertex indices or the face is refused. A delta is range-checked before it is added, so the
  // sums stay within ±2^33 and cannot overflow.
  auto corner = [vertex_count](int64_t base, int64_t delta, int64_t& out) {
    if (delta <= -int64_t(vertex_count) || delta >= int64_t(vertex_count)) return false;
    out = base + delta;
    return out >= 0 && out < int64_t(vertex_count);
  };
  int64_t previous = 0;
  for (size_t f = 0; f < face_count; ++f) {
    const int64_t d0 = r.svarint(), d1 = r.svarint(), d2 = r.svarint();
    if (!r.ok()) break;
    int64_t a = 0, b = 0, c = 0;
    if (!corner(previous, d0, a) || !corner(a, d1, b) || !corner(a, d2, c)) {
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

std::vector<uint8_t> serialize_key_frame_connectivity(const std::vector<uint32_t>& point_vertices) {
  ByteWriter w;
  w.u8(0);
  w.varint(point_vertices.size() / 2);
  uint64_t previous = 0;
  for (size_t k = 0; k + 1 < point_vertices.size(); k += 2) {
    w.varint(k == 0 ? point_vertices[k] : point_vertices[k] - previous - 1);
    w.varint(point_vertices[k + 1]);
    previous = point_vertices[k];
  }
  return w.take();
}

bool parse_key_frame_connectivity(const std::vector<uint8_t>& payload, uint32_t vertex_count, uint32_t face_count,
                                  std::vector<uint32_t>& point_vertices, std::string& error) {
  ByteReader r(payload.data(), payload.size());
  uint8_t flags = r.u8();
  uint64_t count = r.varint();
  if (!r.ok()) return error = "connectivity from the key frame: the chunk is cut short", false;
  if (flags != 0) return error = "connectivity from the key frame: unknown flags", false;
  const uint64_t point_bound = uint64_t(face_count) * 3;
  if (count > point_bound || count * 2 > r.remaining())
    return error = "connectivity from the key frame: point count out of range", false;
  point_vertices.resize(count * 2);
  uint64_t previous = 0;
  for (uint64_t k = 0; k < count; ++k) {
    uint64_t gap = r.varint(), vertex = r.varint();
    uint64_t point = k == 0 ? gap : previous + 1 + gap;
    if (!r.ok() || gap >= point_bound || point >= point_bound || vertex >= vertex_count)
      return error = "connectivity from the key frame: a point vertex is out of range", false;
    point_vertices[2 * k] = uint32_t(point);
    point_vertices[2 * k + 1] = uint32_t(vertex);
    previous = point;
  }
  if (!r.at_end()) return error = "connectivity from the key frame: bytes after the point vertices", false;
  return true;
}

}  // namespace ltmc::format
