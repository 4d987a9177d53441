#pragma once
// The encoder's side of key frames (key_frame_encoding.cpp): the Draco mesh, the vertex map by
// position matching, and what the decoder will reconstruct from them.
#include <cstdint>
#include <string>
#include <vector>

#include "format/key_frame_chunk.h"

namespace ltmc {

struct CodedKeyFrame {
  std::vector<uint8_t> draco_mesh;
  std::vector<uint32_t> vertex_map;    // per input vertex: decoded Draco point + 1, or 0 (loose)
  format::VertexMapNeighbourCode vertex_map_code;  // the same map coded by Draco's neighbours (format 1.6)
  std::vector<float> loose_positions;  // x y z per loose vertex, in vertex order
  std::vector<double> decoded;         // what the decoder will reconstruct, 3 per vertex, input order
  // (point, vertex) pairs, points ascending: the points whose input vertex the map does not tell
  // (coincident input vertices, Draco's copies of non-manifold ones), as the faces show it. CONK
  // carries them, so that the decoder can take the key frame's faces (key_frame_faces).
  std::vector<uint32_t> point_vertices;
  // The Draco mesh's faces in input vertices, in Draco's order (what key_frame_faces gives the
  // decoder), or empty if some corner cannot be told.
  std::vector<uint32_t> faces;
};

// Whether the key frame's map costs fewer bytes coded by neighbours (format 1.6) than as deltas.
bool vertex_map_smaller_by_neighbours(const std::vector<uint32_t>& vertex_map,
                                      const format::VertexMapNeighbourCode& code);

// positions: 3 per vertex; faces: 3 per triangle. qp: Draco's position quantisation bits (1..kMaxKeyFrameQp).
bool encode_key_frame(const std::vector<double>& positions, const std::vector<uint32_t>& faces, int qp,
                      CodedKeyFrame& out, std::string& error);

}  // namespace ltmc
