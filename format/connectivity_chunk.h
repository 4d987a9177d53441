#pragma once
// CONN: the triangles in the input's order, shared by every frame. Draco reorders faces inside key
// frames, so the input order travels here once.
#include <cstdint>
#include <string>
#include <vector>

namespace ltmc::format {

// faces: 3 vertex indices per triangle. Returns the chunk payload (one zstd block).
std::vector<uint8_t> serialize_connectivity(const std::vector<uint32_t>& faces);
// Checks the face count and that every index is below vertex_count.
bool parse_connectivity(const std::vector<uint8_t>& payload, uint32_t vertex_count, uint32_t face_count,
                        std::vector<uint32_t>& faces, std::string& error);

}  // namespace ltmc::format
