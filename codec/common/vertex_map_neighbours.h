#pragma once
// The vertex map coded by mesh neighbours (format 1.6, spec §3.3): consecutive input vertices are
// usually neighbours in the mesh, while Draco numbers its points in its own traversal order, so
// each entry is coded as its rank among the not yet named Draco points next to the points of the
// last few input vertices, or as an escape (the 1.4 delta) where it is not among them. Both sides
// build the same candidate lists from the key frame's Draco faces.
#include <cstdint>
#include <string>
#include <vector>

#include "format/key_frame_chunk.h"

namespace ltmc {

// Codes `vertex_map` (entries 0 … point_count) over the Draco faces (point indices, 3 per face).
format::VertexMapNeighbourCode code_vertex_map_by_neighbours(const std::vector<uint32_t>& vertex_map,
                                                             const std::vector<uint32_t>& draco_faces,
                                                             uint32_t point_count);

// Forms the map from its code. Safe on untrusted input: a symbol past its candidate list, an
// escape count other than the zero symbols', or an entry outside 0 … point_count fails (R13).
bool vertex_map_from_neighbours(const format::VertexMapNeighbourCode& code, const std::vector<uint32_t>& draco_faces,
                                uint32_t point_count, std::vector<uint32_t>& vertex_map, std::string& error);

}  // namespace ltmc
