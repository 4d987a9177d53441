// Triangle mesh files: reading OBJ / PLY frames and writing decoded frames.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace ltmc::meshio {

// Thrown for every read/write failure. what() is one line that starts with the file path,
// e.g. "frames/3.obj: line 17: face index 9000 is past the 2904 vertices".
struct MeshFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct MeshData {
  std::vector<double> positions;  // 3 per vertex, x y z
  std::vector<uint32_t> faces;    // 3 per triangle, 0-based vertex indices
  std::vector<uint8_t> colors;    // 3 per vertex, red green blue, from a PLY that has them; else empty
  // 2 per face corner (3 per triangle, in `faces`' order), u v: from OBJ's vt (f v/vt) or PLY's
  // texcoord / s t / u v; empty when the file has none.
  std::vector<double> corner_uvs;
  size_t vertex_count() const { return positions.size() / 3; }
  size_t face_count() const { return faces.size() / 3; }
};

// Reads an .obj or .ply file (format chosen by the extension, case-insensitive).
// Safe on arbitrary bytes; throws MeshFileError for an unreadable file, malformed numbers,
// NaN/Inf coordinates, face indices out of range (or 0 in OBJ), faces with fewer than 3 corners,
// an unknown extension or a mesh without vertices.
//
// Polygons with n > 3 corners are triangulated as a fan: (v0,v1,v2), (v0,v2,v3), ... (v0,v[n-2],v[n-1]).
// Degenerate triangles (repeated indices) are kept as they are.
//
// OBJ: only `v`, `vt` and `f` lines are used; `vt` gives u and v (0 if left out), and a face
// corner a/t or a/t/n names vt number t (negative: counting back), fanned like the positions.
// They are read when every corner names a vt (a file where some corners name none is read
// without them); vt values must be finite and t within the vt lines, else MeshFileError. `v` uses the first three numbers (w / colours ignored);
// `f` corners may be a, a/b, a//c or a/b/c, negative indices count back from the last vertex read.
// Positive indices may refer to vertices defined later in the file. All other lines are ignored.
// PLY: ascii, binary_little_endian, binary_big_endian. Element `vertex` needs scalar x, y, z
// (any scalar type); element `face` (optional) needs an integer list `vertex_indices` or
// `vertex_index`. Vertex colours are read when red, green and blue are all present (integer
// types clamped to 0..255, float types scaled from 0..1). Texture coordinates are read per vertex
// (scalar s and t, or u and v, or texture_u and texture_v) or per face corner (a list `texcoord`
// on the face, u v per corner, which wins over per-vertex ones); they must be finite. Other properties and elements are skipped. Element counts are checked against
// the file size before anything is allocated.
MeshData read_mesh(const std::string& path);

// Write one frame: `xyz` holds 3 floats per vertex, `faces` 3 0-based indices per triangle.
// OBJ: "v x y z" (%.9g, so float values round-trip exactly), then "f a b c" 1-based.
// PLY: binary_little_endian, float x y z, then uchar red green blue if `rgb` (3 bytes per vertex)
// is given, face list uchar/int vertex_indices. MeshLab and Blender show the colours.
// Writes `path` directly (no temporary file). Throws MeshFileError on any I/O failure, on a face
// list whose length is not a multiple of 3 or whose indices are out of range, and on NaN/Inf
// coordinates (read_mesh would reject the file).
// Texture coordinates to write with a frame: a table of (u, v) pairs and the table entry of each
// face corner (3 per triangle, the faces' order), as a decoder gives them.
struct TextureCoordinates {
  std::vector<float> uv;          // 2 per entry
  std::vector<uint32_t> corners;  // 3 per face
};
// True when every vertex's corners name entries of equal (u, v): the coordinates are then one
// per vertex (a PLY's s t). `per_vertex` gets 2 per vertex (0 0 for a vertex on no face).
bool texture_coordinates_per_vertex(const TextureCoordinates& uvs, const std::vector<uint32_t>& faces,
                                    size_t vertex_count, std::vector<float>& per_vertex);

// OBJ with `uvs`: "vt u v" lines, and faces "f a/t b/t c/t".
void write_obj(const std::string& path, const float* xyz, size_t vertex_count,
               const std::vector<uint32_t>& faces, const TextureCoordinates* uvs = nullptr);
// PLY with `uv_per_vertex` (2 floats per vertex): float s t after x y z.
void write_ply(const std::string& path, const float* xyz, size_t vertex_count,
               const std::vector<uint32_t>& faces, const uint8_t* rgb = nullptr,
               const float* uv_per_vertex = nullptr);

}  // namespace ltmc::meshio
