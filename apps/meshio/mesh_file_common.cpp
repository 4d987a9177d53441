#include "mesh_file_common.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace ltmc::meshio::detail {

[[noreturn]] void fail(const std::string& path, const std::string& msg) {
  throw MeshFileError(path + ": " + msg);
}

[[noreturn]] void fail_line(const std::string& path, size_t line, const std::string& msg) {
  throw MeshFileError(path + ": line " + std::to_string(line) + ": " + msg);
}

std::string read_whole_file(const std::string& path) {
  // fopen opens a folder on Linux, and its size is then nonsense: say what it is instead.
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) fail(path, "is a folder, not a mesh file");
  FilePtr f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) fail(path, std::string("cannot open: ") + std::strerror(errno));
  std::string data;
  // Size hint only; the read loop below is what counts (the file may be a pipe or change).
  if (std::fseek(f.get(), 0, SEEK_END) == 0) {
    const long size = std::ftell(f.get());
    if (size > 0) data.reserve(static_cast<size_t>(size) + 1);
    std::rewind(f.get());
  }
  char buf[1 << 16];
  for (;;) {
    const size_t n = std::fread(buf, 1, sizeof buf, f.get());
    data.append(buf, n);
    if (n < sizeof buf) break;
  }
  if (std::ferror(f.get())) fail(path, std::string("read error: ") + std::strerror(errno));
  return data;
}

void add_polygon(std::vector<uint32_t>& faces, const std::vector<uint32_t>& poly) {
  for (size_t i = 1; i + 1 < poly.size(); ++i) {
    faces.push_back(poly[0]);
    faces.push_back(poly[i]);
    faces.push_back(poly[i + 1]);
  }
}

void check_frame(const std::string& path, const float* xyz, size_t vertex_count,
                 const std::vector<uint32_t>& faces) {
  if (faces.size() % 3 != 0)
    fail(path, "face list length " + std::to_string(faces.size()) + " is not a multiple of 3");
  if (vertex_count > 0 && !xyz) fail(path, "no vertex data");
  for (size_t i = 0; i < 3 * vertex_count; ++i) {
    if (!std::isfinite(xyz[i]))
      fail(path, "vertex " + std::to_string(i / 3) + " has a non-finite coordinate");
  }
  for (uint32_t f : faces) {
    if (f >= vertex_count)
      fail(path, "face index " + std::to_string(f) + " is past the " + std::to_string(vertex_count) +
                     " vertices");
  }
}

void check_texture_coordinates(const std::string& path, const TextureCoordinates& uvs, size_t corner_count) {
  if (uvs.corners.size() != corner_count || uvs.uv.size() % 2 != 0)
    fail(path, "texture coordinates: not one table entry per face corner");
  for (float value : uvs.uv)
    if (!std::isfinite(value)) fail(path, "a texture coordinate is not finite");
  for (uint32_t entry : uvs.corners)
    if (entry >= uvs.uv.size() / 2)
      fail(path, "texture coordinate entry " + std::to_string(entry) + " is past the " +
                     std::to_string(uvs.uv.size() / 2) + " entries");
}

}  // namespace ltmc::meshio::detail

namespace ltmc::meshio {

bool texture_coordinates_per_vertex(const TextureCoordinates& uvs, const std::vector<uint32_t>& faces,
                                    size_t vertex_count, std::vector<float>& per_vertex) {
  per_vertex.assign(2 * vertex_count, 0.0f);
  std::vector<uint8_t> seen(vertex_count, 0);
  for (size_t c = 0; c < faces.size() && c < uvs.corners.size(); ++c) {
    const uint32_t v = faces[c], e = uvs.corners[c];
    if (v >= vertex_count || size_t(e) * 2 + 1 >= uvs.uv.size()) return false;
    const float u = uvs.uv[2 * size_t(e)], w = uvs.uv[2 * size_t(e) + 1];
    if (seen[v] && (per_vertex[2 * v] != u || per_vertex[2 * v + 1] != w)) return false;
    seen[v] = 1;
    per_vertex[2 * v] = u;
    per_vertex[2 * v + 1] = w;
  }
  return true;
}

}  // namespace ltmc::meshio
