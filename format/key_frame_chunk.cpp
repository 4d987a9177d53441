#include "format/key_frame_chunk.h"

#include <cmath>

#include "bitstream/byte_reader.h"
#include "bitstream/byte_writer.h"
#include "format/block_field.h"

namespace ltmc::format {
namespace {

// Ascending indices as gaps: first value, then differences minus one.
void write_ascending(ByteWriter& w, const std::vector<uint32_t>& values) {
  w.varint(values.size());
  uint64_t previous = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    w.varint(i == 0 ? values[i] : values[i] - previous - 1);
    previous = values[i];
  }
}

bool read_ascending(ByteReader& r, uint64_t max_count, uint64_t bound, std::vector<uint32_t>& values, const char* what,
                    std::string& error) {
  uint64_t count = r.varint();
  if (!r.ok() || count > max_count || count > r.remaining()) {
    error = std::string("key frame: ") + what + " count is out of range";
    return false;
  }
  values.resize(count);
  uint64_t previous = 0;
  for (uint64_t i = 0; i < count; ++i) {
    uint64_t gap = r.varint();
    uint64_t value = (i == 0) ? gap : previous + 1 + gap;
    if (!r.ok() || gap >= bound || value >= bound) {
      error = std::string("key frame: ") + what + " index out of range";
      return false;
    }
    values[i] = static_cast<uint32_t>(value);
    previous = value;
  }
  return true;
}

// The two blocks of a map coded by neighbours (1.6): exactly V varint symbols (bound 5·V bytes),
// then exactly one svarint per zero symbol (bound 5 bytes each), within the signed 32-bit range.
// Whether a symbol names a candidate and an entry a point is for the codec, which has the faces.
bool read_neighbour_code(ByteReader& r, uint32_t vertex_count, VertexMapNeighbourCode& code, std::string& error) {
  std::vector<uint8_t> raw;
  if (!read_block_field(r, "key frame", "vertex map symbol", "vertex map symbols", size_t(vertex_count) * 5, raw, error))
    return false;
  ByteReader symbols(raw.data(), raw.size());
  code.symbols.resize(vertex_count);
  size_t escape_count = 0;
  for (uint32_t& s : code.symbols) {
    const uint64_t value = symbols.varint();
    if (!symbols.ok()) break;
    if (value > UINT32_MAX) return error = "key frame: vertex map symbol out of range", false;
    s = uint32_t(value);
    escape_count += s == 0;
  }
  if (!symbols.ok() || !symbols.at_end()) return error = "key frame: vertex map symbols have the wrong length", false;
  code.escapes.resize(escape_count);
  std::vector<uint8_t> escapes;
  if (!read_block_field(r, "key frame", "vertex map escape", "vertex map escapes", escape_count * 5, escapes, error))
    return false;
  ByteReader e(escapes.data(), escapes.size());
  if (!read_svarints(e, "key frame", "vertex map escape", code.escapes, error)) return false;
  if (!e.ok() || !e.at_end()) return error = "key frame: vertex map escapes have the wrong length", false;
  return true;
}

// The vertex map field(s): two blocks by neighbours (1.6), else one of values or deltas (1.4).
void write_vertex_map(ByteWriter& w, const KeyFrameChunk& c, bool neighbours) {
  if (neighbours) {
    ByteWriter symbols;
    for (uint32_t s : c.vertex_map_code.symbols) symbols.varint(s);
    write_block_field(w, symbols.data());
    write_block_field(w, svarint_bytes(c.vertex_map_code.escapes));
    return;
  }
  ByteWriter map;
  uint32_t previous = 0;
  for (uint32_t v : c.vertex_map) {
    if (c.vertex_map_as_deltas)
      map.svarint(int64_t(v) - int64_t(previous));
    else
      map.varint(v);
    previous = v;
  }
  write_block_field(w, map.data());
}

}  // namespace

size_t vertex_map_bytes(const KeyFrameChunk& chunk, bool by_neighbours) {
  ByteWriter w;
  write_vertex_map(w, chunk, by_neighbours);
  return w.size();
}

std::vector<uint8_t> serialize(const KeyFrameChunk& c, KeyFrameLayout* layout) {
  ByteWriter w;
  w.u32(c.frame_index);
  const bool neighbours = c.has_vertex_map && c.vertex_map_by_neighbours;
  const bool deltas = c.has_vertex_map && c.vertex_map_as_deltas && !neighbours;
  w.u8(uint8_t((c.has_vertex_map ? 1 : 0) | (c.modes.mode_count > 0 ? 2 : 0) | (deltas ? 4 : 0) |
               (c.split_mode_coefficients ? 8 : 0) | (neighbours ? kVertexMapNeighboursFlag : 0) |
               (c.mode_coefficients_depth_first ? kModeCoefficientsDepthFirstFlag : 0) |
               (c.mode_values_by_mode ? kModeValuesByModeFlag : 0)));
  size_t header_end = w.size();
  w.varint(c.draco_mesh.size());
  w.bytes(c.draco_mesh);
  if (c.has_vertex_map) write_vertex_map(w, c, neighbours);
  w.varint(c.loose_positions.size() / 3);
  for (float p : c.loose_positions) w.f32(p);
  write_ascending(w, c.skipped_faces);
  size_t geometry_end = w.size();
  write_ascending(w, c.anchors);
  size_t anchors_end = w.size();
  if (c.modes.mode_count > 0) write_residual_mode_fields(w, c.modes, c.split_mode_coefficients);
  if (layout) {
    layout->header_bytes = header_end;
    layout->geometry_bytes = geometry_end - header_end;
    layout->anchor_bytes = anchors_end - geometry_end;
    layout->mode_bytes = w.size() - anchors_end;
  }
  return w.take();
}

bool parse(const std::vector<uint8_t>& payload, const SequenceHeader& h, const DecodeLimits& limits, KeyFrameChunk& c,
           std::string& error, DecodeErrorKind* kind) {
  if (kind) *kind = DecodeErrorKind::kMalformed;
  ByteReader r(payload.data(), payload.size());
  c.frame_index = r.u32();
  uint8_t flags = r.u8();
  if (!r.ok()) return error = "key frame chunk is cut short", false;
  if (flags & ~(15 | kVertexMapNeighboursFlag | kModeCoefficientsDepthFirstFlag | kModeValuesByModeFlag))
    return error = "key frame: unknown flags", false;
  if (c.frame_index >= h.frame_count) return error = "key frame: frame index past the frame count", false;
  c.has_vertex_map = (flags & 1) != 0;
  c.vertex_map_as_deltas = (flags & 4) != 0;
  c.split_mode_coefficients = (flags & 8) != 0;
  c.vertex_map_by_neighbours = (flags & kVertexMapNeighboursFlag) != 0;
  c.mode_coefficients_depth_first = (flags & kModeCoefficientsDepthFirstFlag) != 0;
  c.mode_values_by_mode = (flags & kModeValuesByModeFlag) != 0;
  if (c.vertex_map_as_deltas && !c.has_vertex_map) return error = "key frame: map deltas without a vertex map", false;
  if (c.vertex_map_by_neighbours && !c.has_vertex_map)
    return error = "key frame: map by neighbours without a vertex map", false;
  if (c.vertex_map_by_neighbours && c.vertex_map_as_deltas)
    return error = "key frame: map both by neighbours and as deltas", false;
  uint64_t draco_size = r.varint();
  if (!r.ok() || draco_size > r.remaining()) return error = "key frame: Draco mesh size past the chunk", false;
  const uint8_t* draco = r.bytes(draco_size);
  c.draco_mesh.assign(draco, draco + draco_size);
  c.vertex_map.clear();
  c.vertex_map_code = VertexMapNeighbourCode{};
  if (c.vertex_map_by_neighbours) {
    if (!read_neighbour_code(r, h.vertex_count, c.vertex_map_code, error)) return false;
  } else if (c.has_vertex_map) {
    std::vector<uint8_t> raw;
    if (!read_block_field(r, "key frame", "vertex map", "vertex map", size_t(h.vertex_count) * 5, raw, error))
      return false;
    ByteReader m(raw.data(), raw.size());
    c.vertex_map.resize(h.vertex_count);
    const int64_t most = int64_t(limits.max_vertices);
    int64_t previous = 0;
    for (auto& v : c.vertex_map) {
      int64_t value;
      if (c.vertex_map_as_deltas) {
        const int64_t delta = m.svarint();  // checked before the sum, which then cannot overflow
        if (delta < -most || delta > most) return error = "key frame: vertex map entry out of range", false;
        value = previous + delta;
      } else {
        const uint64_t raw_value = m.varint();
        value = raw_value > uint64_t(most) ? -1 : int64_t(raw_value);
      }
      if (!m.ok()) break;
      if (value < 0 || value > most) return error = "key frame: vertex map entry out of range", false;
      v = static_cast<uint32_t>(value);
      previous = value;
    }
    if (!m.ok() || !m.at_end()) return error = "key frame: vertex map has the wrong length", false;
  }
  uint64_t loose = r.varint();
  if (!r.ok() || loose > h.vertex_count || loose * 12 > r.remaining())
    return error = "key frame: loose vertex count out of range", false;
  c.loose_positions.resize(loose * 3);
  for (float& p : c.loose_positions) {
    p = r.f32();
    if (!std::isfinite(p)) return error = "key frame: loose vertex position is not finite", false;
  }
  if (!read_ascending(r, h.face_count, h.face_count, c.skipped_faces, "skipped face", error)) return false;
  if (!read_ascending(r, std::min(h.vertex_count, limits.max_anchors), h.vertex_count, c.anchors, "anchor", error))
    return false;
  c.modes = ResidualModeFields{};
  if ((flags & 2) && !read_residual_mode_fields(r, h, limits, c.frame_index, c.split_mode_coefficients, "key frame",
                                                c.modes, error, kind))
    return false;
  if (!r.ok()) return error = "key frame chunk is cut short", false;
  if (!r.at_end()) return error = "key frame chunk has bytes after its last field", false;
  return true;
}

}  // namespace ltmc::format
