#pragma once
// The input's per-corner texture coordinates as TEXC (format 1.5) holds them: quantised over their
// bounding box, deduplicated into a table, and each corner moved to the decoder's face order.
#include <cstdint>
#include <string>
#include <vector>

#include "format/texture_coordinates_chunk.h"

namespace ltmc {

// `corner_uvs` holds 2 values (u, v) per corner of `input_faces` (3 corners per face, in the
// input's order); `file_faces` are the faces the decoder gives, the same triangles in the file's
// order, each with its corners in the input's cyclic order (CONK's or CONN's). Each axis is
// quantised to 2^bits − 1 steps over its range in the input, so a decoded coordinate is within
// half a step of the input's; the corners of one vertex whose quantised values are equal share a
// table entry (a vertex on a seam has more than one).
// False with `error` for a non-finite coordinate, a size mismatch or a face of `file_faces` that
// is not one of the input's.
bool code_texture_coordinates(const std::vector<uint32_t>& input_faces, const std::vector<double>& corner_uvs,
                              const std::vector<uint32_t>& file_faces, int bits, format::TextureCoordinatesChunk& chunk,
                              std::string& error);

}  // namespace ltmc
