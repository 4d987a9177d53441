#pragma once
// TEXC (format 1.5): the texture coordinates, once for the whole sequence. They do not move with
// the mesh, so no frame carries them. A table of quantised (u, v) pairs and, for every corner of
// every face in the decoder's face order, the table entry it takes: a vertex on a seam has
// corners on different entries. The chunk sits between SEQH and the connectivity chunk, so a
// player has them before its first frame, and key-frame Draco coding is left as it was.
#include <cstdint>
#include <string>
#include <vector>

#include "format/container.h"

namespace ltmc::format {

constexpr uint32_t kTextureCoordinatesChunk = fourcc('T', 'E', 'X', 'C');
constexpr int kMaxTextureCoordinateBits = 24;  // a binary32 coordinate has no more to give

struct TextureCoordinatesChunk {
  uint8_t bits = 12;              // quantised values lie in 0 … 2^bits − 1
  double minimum[2] = {0, 0};     // u, v of quantised value 0
  double step[2] = {1, 1};        // u, v per quantisation step, finite and above 0
  std::vector<uint32_t> values;   // 2 per table entry: quantised u, v
  std::vector<uint32_t> corners;  // 3 per face, the decoder's face order: the table entry of each corner

  uint32_t entry_count() const { return uint32_t(values.size() / 2); }
  // The coordinates of table entry `e`: minimum + value · step in binary64, handed out as binary32.
  float u(uint32_t e) const { return float(minimum[0] + double(values[2 * e]) * step[0]); }
  float v(uint32_t e) const { return float(minimum[1] + double(values[2 * e + 1]) * step[1]); }
};

// TEXC's fixed fields, readable without the faces (for tools that describe a file): its bits and
// table size. False with `error` if they are cut short or out of range.
bool read_texture_coordinates_summary(const std::vector<uint8_t>& payload, uint8_t& bits, uint32_t& entry_count,
                                      std::string& error);

// The payload, for the decoder's faces `faces` (3 vertex indices per face; the corners of
// `chunk` are theirs). The table is written in the order its entries are first used by the
// corners, one entry per vertex and coordinate pair: an entry that corners of two vertices share
// is written once for each. Entries no corner uses are left out.
std::vector<uint8_t> serialize(const TextureCoordinatesChunk& chunk, const std::vector<uint32_t>& faces);

// Checks every field (R20) against the decoder's faces (all below vertex_count); the table comes
// out in the order of serialize, so that two chunks of the same coordinates on the same faces
// parse to equal structures. Safe on untrusted bytes.
bool parse_texture_coordinates(const std::vector<uint8_t>& payload, const std::vector<uint32_t>& faces,
                               uint32_t vertex_count, TextureCoordinatesChunk& chunk, std::string& error);

}  // namespace ltmc::format
