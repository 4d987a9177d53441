// Draco meshes as the decoder reads them: the header check, the points and faces, and what the
// vertex map and CONK's listed points make of them (spec §3.2b, §3.3).
#include "codec/common/draco_points.h"

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "bitstream/byte_reader.h"

namespace ltmc {
namespace {

// Draco allocates what its own header declares before checking it against the data, so the
// header is read here first: it must be what encode_key_frame writes (bitstream 2.2, an
// edgebreaker triangle mesh, no metadata) and declare no more faces than the sequence has, nor
// more vertices than three per face.
bool check_draco_header(const uint8_t* data, size_t size, uint32_t max_faces, std::string& error) {
  ByteReader r(data, size);
  const uint8_t* magic = r.bytes(5);
  uint8_t major = r.u8(), minor = r.u8(), encoder_type = r.u8(), method = r.u8();
  uint16_t flags = r.u16();
  r.u8();  // traversal type
  uint64_t vertices = r.varint(), faces = r.varint();
  if (!r.ok() || std::memcmp(magic, "DRACO", 5) != 0) return error = "Draco mesh: bad header", false;
  if (major != 2 || minor != 2 || encoder_type != 1 || method != 1 || flags != 0)
    return error = "Draco mesh: not a version 2.2 edgebreaker mesh without metadata", false;
  if (faces > max_faces || vertices > 3 * uint64_t(max_faces))
    return error = "Draco mesh: declares more faces or vertices than the sequence has", false;
  return true;
}

}  // namespace

// Decoded Draco points as float x y z, in Draco's order; with `faces`, also its faces as point indices.
bool decode_draco_points(const uint8_t* data, size_t size, uint32_t max_faces, std::vector<float>& points,
                         std::string& error, std::vector<uint32_t>* faces) {
  if (!check_draco_header(data, size, max_faces, error)) return false;
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(data), size);
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) {
    error = std::string("Draco mesh: ") + decoded.status().error_msg();
    return false;
  }
  std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  const draco::PointAttribute* position = mesh->GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (!position || position->num_components() != 3 || position->data_type() != draco::DT_FLOAT32) {
    error = "Draco mesh has no 3-component float positions";
    return false;
  }
  points.resize(size_t(mesh->num_points()) * 3);
  for (uint32_t p = 0; p < mesh->num_points(); ++p) {
    if (!position->ConvertValue<float, 3>(position->mapped_index(draco::PointIndex(p)), &points[3 * p])) {
      error = "Draco mesh positions cannot be read as floats";
      return false;
    }
  }
  if (faces) {
    faces->resize(size_t(mesh->num_faces()) * 3);
    for (uint32_t f = 0; f < mesh->num_faces(); ++f) {
      const draco::Mesh::Face& face = mesh->face(draco::FaceIndex(f));
      for (int c = 0; c < 3; ++c) (*faces)[3 * f + c] = face[c].value();
    }
  }
  return true;
}

// The input vertex the map puts on each point, the lowest if several (UINT32_MAX for none).
std::vector<uint32_t> vertices_of_points(const std::vector<uint32_t>& vertex_map, uint32_t point_count) {
  std::vector<uint32_t> vertex_of_point(point_count, UINT32_MAX);
  for (uint32_t i = uint32_t(vertex_map.size()); i-- > 0;)
    if (vertex_map[i] != 0 && vertex_map[i] <= point_count) vertex_of_point[vertex_map[i] - 1] = i;
  return vertex_of_point;
}

// Draco's faces (point indices) in input vertices: a listed point's vertex, else the map's.
bool faces_in_vertices(const std::vector<uint32_t>& draco_faces, uint32_t point_count, uint32_t face_count,
                       const std::vector<uint32_t>& vertex_map, const std::vector<uint32_t>& point_vertices,
                       std::vector<uint32_t>& faces, std::string& error) {
  if (draco_faces.size() != size_t(face_count) * 3)
    return error = "key frame: the Draco mesh does not hold the sequence's face count", false;
  std::vector<uint32_t> vertex_of_point = vertices_of_points(vertex_map, point_count);
  for (size_t k = 0; k + 1 < point_vertices.size(); k += 2) {
    if (point_vertices[k] >= point_count || point_vertices[k + 1] >= vertex_map.size())
      return error = "key frame: a listed point lies past the Draco mesh or the vertices", false;
    vertex_of_point[point_vertices[k]] = point_vertices[k + 1];
  }
  faces.resize(draco_faces.size());
  for (size_t c = 0; c < draco_faces.size(); ++c) {
    if (draco_faces[c] >= point_count || vertex_of_point[draco_faces[c]] == UINT32_MAX)
      return error = "key frame: a Draco face corner holds no input vertex", false;
    faces[c] = vertex_of_point[draco_faces[c]];
  }
  return true;
}

// Key positions in the input's vertex order: each vertex's Draco point, or its loose position.
bool positions_of_vertices(const std::vector<float>& points, const std::vector<uint32_t>& vertex_map,
                           const std::vector<float>& loose_positions, std::vector<double>& positions,
                           std::string& error) {
  const size_t point_count = points.size() / 3;
  size_t loose = 0;
  positions.resize(vertex_map.size() * 3);
  for (size_t i = 0; i < vertex_map.size(); ++i) {
    const float* p;
    if (vertex_map[i] == 0) {
      if (3 * loose + 3 > loose_positions.size()) {
        error = "key frame: fewer loose positions than the vertex map needs";
        return false;
      }
      p = &loose_positions[3 * loose++];
    } else {
      if (vertex_map[i] > point_count) {
        error = "key frame: vertex map names a point past the Draco mesh";
        return false;
      }
      p = &points[3 * (vertex_map[i] - 1)];
    }
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(p[k])) {
        error = "key frame: position is not finite";
        return false;
      }
      positions[3 * i + k] = p[k];
    }
  }
  if (3 * loose != loose_positions.size()) {
    error = "key frame: more loose positions than the vertex map needs";
    return false;
  }
  return true;
}

}  // namespace ltmc
