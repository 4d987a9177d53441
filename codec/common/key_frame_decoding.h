#pragma once
// Key frames through Draco, the side both use: decoding a key frame as the decoder will, and its
// faces. Draco's edgebreaker reorders (and may split or drop) vertices, so the encoder matches every
// input vertex to the decoded point that holds its position and stores that map
// (encoder/key_frame_encoding.h); the decoder applies it to give back the input's order.
#include <cstdint>
#include <string>
#include <vector>

#include "format/key_frame_chunk.h"

namespace ltmc {

// Decodes the Draco mesh and applies the map. With `map_code` (a KEYF whose map is coded by
// neighbours, format 1.6), first forms `vertex_map` from it over the same decode's faces; without,
// `vertex_map` is the map in force. Safe on untrusted bytes: the Draco header must declare at most
// max_faces faces (the sequence's) and 3·max_faces vertices, every map entry is checked against
// the decoded point count, and the loose positions must match the map's zeros. With `faces`, also
// the key frame's faces from the same decode, as key_frame_faces gives them (then max_faces must
// be the sequence's face count, and point_vertices is required).
bool decode_key_frame(const uint8_t* draco_mesh, size_t size, uint32_t max_faces,
                      const format::VertexMapNeighbourCode* map_code, std::vector<uint32_t>& vertex_map,
                      const std::vector<float>& loose_positions, std::vector<double>& positions, std::string& error,
                      const std::vector<uint32_t>* point_vertices = nullptr, std::vector<uint32_t>* faces = nullptr);

// A parsed KEYF's own vertex map: as it was parsed, or formed from its neighbour code over its
// Draco faces (one Draco decode). The KEYF must carry a map. Safe on untrusted bytes.
bool key_frame_vertex_map(const format::KeyFrameChunk& key, uint32_t max_faces, std::vector<uint32_t>& vertex_map,
                          std::string& error);

// The key frame's faces (CONK, spec §3.2): the Draco mesh's faces in Draco's order, each corner the
// input vertex that stands on that point: a point vertex's listed vertex, else the one the vertex
// map puts there (the lowest, if several). Fails unless there are exactly face_count faces and
// every corner's point has an input vertex.
bool key_frame_faces(const uint8_t* draco_mesh, size_t size, uint32_t face_count, const std::vector<uint32_t>& vertex_map,
                     const std::vector<uint32_t>& point_vertices, std::vector<uint32_t>& faces, std::string& error);

// The same for a parsed KEYF that carries its vertex map (coded in any of its ways).
bool key_frame_chunk_faces(const format::KeyFrameChunk& key, const std::vector<uint32_t>& point_vertices,
                           uint32_t face_count, std::vector<uint32_t>& faces, std::string& error);

// True if a and b hold the same triangles, each with the same orientation, in any order and with
// any rotation of their corners.
bool same_triangles(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b);

}  // namespace ltmc
