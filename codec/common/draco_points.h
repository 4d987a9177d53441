#pragma once
// Reading a key frame's Draco mesh (decoder side, shared with the encoder, which decodes what it
// wrote to know what the decoder will see). Safe on untrusted bytes.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ltmc {

// Decoded Draco points as float x y z, in Draco's order; with `faces`, also its faces as point
// indices. The Draco header is checked first (bitstream 2.2 edgebreaker, no metadata, at most
// max_faces faces and 3·max_faces vertices), since Draco allocates what its header declares.
bool decode_draco_points(const uint8_t* data, size_t size, uint32_t max_faces, std::vector<float>& points,
                         std::string& error, std::vector<uint32_t>* faces = nullptr);

// The input vertex the map puts on each point, the lowest if several (UINT32_MAX for none).
std::vector<uint32_t> vertices_of_points(const std::vector<uint32_t>& vertex_map, uint32_t point_count);

// Draco's faces (point indices) in input vertices: a listed point's vertex, else the map's.
bool faces_in_vertices(const std::vector<uint32_t>& draco_faces, uint32_t point_count, uint32_t face_count,
                       const std::vector<uint32_t>& vertex_map, const std::vector<uint32_t>& point_vertices,
                       std::vector<uint32_t>& faces, std::string& error);

// Key positions in the input's vertex order: each vertex's Draco point, or its loose position.
bool positions_of_vertices(const std::vector<float>& points, const std::vector<uint32_t>& vertex_map,
                           const std::vector<float>& loose_positions, std::vector<double>& positions,
                           std::string& error);

}  // namespace ltmc
