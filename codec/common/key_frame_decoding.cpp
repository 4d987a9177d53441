#include "codec/common/key_frame_decoding.h"

#include <algorithm>
#include <array>

#include "codec/common/draco_points.h"
#include "codec/common/vertex_map_neighbours.h"

namespace ltmc {

bool decode_key_frame(const uint8_t* draco_mesh, size_t size, uint32_t max_faces,
                      const format::VertexMapNeighbourCode* map_code, std::vector<uint32_t>& vertex_map,
                      const std::vector<float>& loose_positions, std::vector<double>& positions, std::string& error,
                      const std::vector<uint32_t>* point_vertices, std::vector<uint32_t>* faces) {
  std::vector<float> points;
  std::vector<uint32_t> draco_faces;
  if (faces && size == 0) return error = "key frame: no Draco mesh to take the faces from", false;
  const bool want_faces = faces || map_code;
  if (size > 0 && !decode_draco_points(draco_mesh, size, max_faces, points, error, want_faces ? &draco_faces : nullptr))
    return false;
  if (map_code && !vertex_map_from_neighbours(*map_code, draco_faces, uint32_t(points.size() / 3), vertex_map, error))
    return false;
  if (!positions_of_vertices(points, vertex_map, loose_positions, positions, error)) return false;
  return !faces || faces_in_vertices(draco_faces, uint32_t(points.size() / 3), max_faces, vertex_map, *point_vertices,
                                     *faces, error);
}

bool key_frame_faces(const uint8_t* draco_mesh, size_t size, uint32_t face_count, const std::vector<uint32_t>& vertex_map,
                     const std::vector<uint32_t>& point_vertices, std::vector<uint32_t>& faces, std::string& error) {
  std::vector<float> points;
  std::vector<uint32_t> draco_faces;
  if (size == 0) return error = "key frame: no Draco mesh to take the faces from", false;
  if (!decode_draco_points(draco_mesh, size, face_count, points, error, &draco_faces)) return false;
  return faces_in_vertices(draco_faces, uint32_t(points.size() / 3), face_count, vertex_map, point_vertices, faces,
                           error);
}

bool key_frame_vertex_map(const format::KeyFrameChunk& key, uint32_t max_faces, std::vector<uint32_t>& vertex_map,
                          std::string& error) {
  if (!key.vertex_map_by_neighbours) return vertex_map = key.vertex_map, true;
  std::vector<float> points;
  std::vector<uint32_t> draco_faces;
  if (key.draco_mesh.empty()) return error = "key frame: a map by neighbours without a Draco mesh", false;
  return decode_draco_points(key.draco_mesh.data(), key.draco_mesh.size(), max_faces, points, error, &draco_faces) &&
         vertex_map_from_neighbours(key.vertex_map_code, draco_faces, uint32_t(points.size() / 3), vertex_map, error);
}

bool key_frame_chunk_faces(const format::KeyFrameChunk& key, const std::vector<uint32_t>& point_vertices,
                           uint32_t face_count, std::vector<uint32_t>& faces, std::string& error) {
  if (!key.vertex_map_by_neighbours)
    return key_frame_faces(key.draco_mesh.data(), key.draco_mesh.size(), face_count, key.vertex_map, point_vertices,
                           faces, error);
  std::vector<uint32_t> vertex_map;
  return key_frame_vertex_map(key, face_count, vertex_map, error) &&
         key_frame_faces(key.draco_mesh.data(), key.draco_mesh.size(), face_count, vertex_map, point_vertices, faces,
                         error);
}

bool same_triangles(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
  if (a.size() != b.size()) return false;
  // Each triangle rotated to start at its smallest corner (orientation kept), then sorted.
  auto canonical = [](const std::vector<uint32_t>& faces) {
    std::vector<std::array<uint32_t, 3>> t(faces.size() / 3);
    for (size_t f = 0; f < t.size(); ++f) {
      const uint32_t* p = &faces[3 * f];
      int first = p[1] < p[0] ? (p[2] < p[1] ? 2 : 1) : (p[2] < p[0] ? 2 : 0);
      t[f] = {p[first], p[(first + 1) % 3], p[(first + 2) % 3]};
    }
    std::sort(t.begin(), t.end());
    return t;
  };
  return canonical(a) == canonical(b);
}

}  // namespace ltmc
