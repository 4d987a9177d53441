#pragma once
// KEYF: a key frame. Its positions as a Draco mesh, the map from the input's vertex order to
// Draco's point order, and what the decoder's solver needs that depends only on this frame:
// the faces it must leave out and the anchor vertices.
#include <cstdint>
#include <string>
#include <vector>

#include "format/residual_modes_chunk.h"
#include "format/sequence_header.h"

namespace ltmc::format {

// The vertex map coded by mesh neighbours (format 1.6, flag bit 4, spec §3.3): per input vertex a
// symbol, 0 for an escape or k for the k-th candidate point; per escape, the entry's difference
// from the one before. The format layer reads and writes the two streams; the map itself follows
// only with the key frame's Draco faces (codec/common/vertex_map_neighbours.h).
constexpr uint8_t kVertexMapNeighboursFlag = 16;  // KEYF flag bit 4, since 1.6 (bit 3: split_mode_coefficients)
constexpr uint8_t kModeCoefficientsDepthFirstFlag = 32;  // KEYF flag bit 5, since 1.7
constexpr uint8_t kModeValuesByModeFlag = 64;            // KEYF flag bit 6, since 1.7

struct VertexMapNeighbourCode {
  std::vector<uint32_t> symbols;  // V
  std::vector<int32_t> escapes;   // one per zero symbol
};

struct KeyFrameChunk {
  uint32_t frame_index = 0;
  std::vector<uint8_t> draco_mesh;
  // False: the map is the previous key frame's (Draco's point order depends only on connectivity,
  // so it rarely changes). The first key frame must carry one.
  bool has_vertex_map = true;
  // How the map is coded (format 1.4, flag bit 2): each entry as its difference from the one
  // before, which costs half as much, since Draco's order follows the input's in runs. Parsing
  // sets it from the flag; serialising writes it.
  bool vertex_map_as_deltas = true;
  // Format 1.6 (flag bit 4): the map as `vertex_map_code`, in place of values or deltas. Parsing
  // then leaves `vertex_map` empty (the decoder forms it with the Draco faces); serialising writes
  // `vertex_map_code` and ignores `vertex_map_as_deltas`.
  bool vertex_map_by_neighbours = false;
  VertexMapNeighbourCode vertex_map_code;
  std::vector<uint32_t> vertex_map;     // per input vertex: Draco point index + 1, or 0 if Draco dropped it
  std::vector<float> loose_positions;   // x y z of each vertex mapped to 0, in vertex order
  std::vector<uint32_t> skipped_faces;  // faces degenerate in this key frame, ascending
  std::vector<uint32_t> anchors;        // anchor vertices, ascending
  // Format 1.6 (flag bit 3): the GOP's mode coefficients, here or in the RMOD after it, as a
  // significance mask and the nonzero ones (significance_split.h).
  bool split_mode_coefficients = false;
  // Format 1.7 (flag bit 5): the GOP's mode coefficients are sent and predicted along the
  // depth-first walk of the mesh (codec/common/coefficient_order.h) instead of the input's order.
  bool mode_coefficients_depth_first = false;
  // Format 1.7 (flag bit 6): the GOP's mode values mode by mode, each predicted by the frame before
  // (codec/common/residual_modes.h), instead of frame by frame by constant velocity.
  bool mode_values_by_mode = false;
  // Format 1.2 (flag bit 1): the GOP's residual modes, inside the KEYF. Since 1.3 the encoder
  // sends them in an RMOD chunk after the KEYF instead (residual_modes_chunk.h).
  ResidualModeFields modes;
};

// Bytes of the payload taken by each part, for the encoder's breakdown.
struct KeyFrameLayout {
  size_t geometry_bytes = 0;  // Draco mesh, vertex map, loose positions, skipped faces
  size_t anchor_bytes = 0;
  size_t mode_bytes = 0;    // the residual modes: values and coefficients
  size_t header_bytes = 0;  // frame index and flags
};

std::vector<uint8_t> serialize(const KeyFrameChunk& chunk, KeyFrameLayout* layout = nullptr);
// The bytes of the chunk's vertex map as serialize would write it by neighbours (from
// vertex_map_code) or not (from vertex_map, as deltas or values), for an encoder that keeps the
// smaller.
size_t vertex_map_bytes(const KeyFrameChunk& chunk, bool by_neighbours);
// Checks every count against the header and limits, every index against the vertex/face counts,
// ascending order, and that positions are finite. Does not decode the Draco mesh.
// `kind`, if given, tells a limit (kLimit) from a malformed field (kMalformed).
bool parse(const std::vector<uint8_t>& payload, const SequenceHeader& header, const DecodeLimits& limits,
           KeyFrameChunk& chunk, std::string& error, DecodeErrorKind* kind = nullptr);

}  // namespace ltmc::format
