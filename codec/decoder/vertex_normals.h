#pragma once
// A frame's vertex normals, for players that shade what the decoder gives (ltmc_vertex_normals in
// the C API; the web decoder's worker).
#include <cstddef>
#include <cstdint>

namespace ltmc {

// Area-weighted vertex normals, as three.js's BufferGeometry.computeVertexNormals forms them: each
// triangle (a, b, c) adds (c − b) × (a − b), twice its area along its normal, to its three vertices,
// and each sum is scaled to unit length; a vertex in no triangle (or whose sum is zero) gets 0 0 0.
// `xyz` and `normals` hold 3 × vertex_count floats, `faces` 3 × face_count indices, each below
// vertex_count (the caller checks). The arithmetic is in double and the sums are rounded to float
// as they are formed, as JavaScript does with a Float32Array, so the result is three.js's.
void vertex_normals(const float* xyz, uint32_t vertex_count, const uint32_t* faces, size_t face_count, float* normals);

}  // namespace ltmc
