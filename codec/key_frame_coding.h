#pragma once
// Key frames through Draco. Draco's edgebreaker reorders (and may split or drop) vertices, so the
// encoder matches every input vertex to the decoded point that holds its position and stores that
// map; the decoder applies it to give back the input's order.
#include <cstdint>
#include <string>
#include <vector>

namespace ltmc {

struct CodedKeyFrame {
  std::vector<uint8_t> draco_mesh;
  std::vector<uint32_t> vertex_map;    // per input vertex: decoded Draco point + 1, or 0 (loose)
  std::vector<float> loose_positions;  // x y z per loose vertex, in vertex order
  std::vector<double> decoded;         // what the decoder will reconstruct, 3 per vertex, input order
};

// positions: 3 per vertex; faces: 3 per triangle. qp: Draco's position quantisation bits (1..30).
bool encode_key_frame(const std::vector<double>& positions, const std::vector<uint32_t>& faces, int qp,
                      CodedKeyFrame& out, std::string& error);

// Decodes the Draco mesh and applies the map. Safe on untrusted bytes: the Draco header must declare
// at most max_faces faces (the sequence's) and 3·max_faces vertices, every map entry is checked
// against the decoded point count, and the loose positions must match the map's zeros.
bool decode_key_frame(const uint8_t* draco_mesh, size_t size, uint32_t max_faces, const std::vector<uint32_t>& vertex_map,
                      const std::vector<float>& loose_positions, std::vector<double>& positions, std::string& error);

}  // namespace ltmc
