#pragma once
// CONN: the triangles in the input's order, shared by every frame. Draco reorders faces inside key
// frames, so the input order travels here once. CONK (format 1.2) instead says that the faces are
// the first key frame's, in Draco's order: the connectivity then costs nothing beyond the Draco
// mesh that carries it anyway.
#include <cstdint>
#include <string>
#include <vector>

namespace ltmc::format {

// faces: 3 vertex indices per triangle. Returns the chunk payload (one zstd block).
std::vector<uint8_t> serialize_connectivity(const std::vector<uint32_t>& faces);
// Checks the face count and that every index is below vertex_count.
bool parse_connectivity(const std::vector<uint8_t>& payload, uint32_t vertex_count, uint32_t face_count,
                        std::vector<uint32_t>& faces, std::string& error);

// CONK's payload: a flags byte (all bits reserved), then the point vertexs: (Draco point, input
// vertex) pairs, points ascending, for the points of the first key frame that its vertex map does
// not name (Draco's copies of non-manifold vertices).
std::vector<uint8_t> serialize_key_frame_connectivity(const std::vector<uint32_t>& point_vertices);
// Checks the order, that vertices lie below vertex_count and points below 3 · face_count (the most
// a Draco mesh of the sequence may hold).
bool parse_key_frame_connectivity(const std::vector<uint8_t>& payload, uint32_t vertex_count, uint32_t face_count,
                                  std::vector<uint32_t>& point_vertices, std::string& error);

}  // namespace ltmc::format
