#include "codec/key_frame_coding.h"

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <cmath>
#include <limits>
#include <memory>

#include "bitstream/byte_reader.h"
#include "codec/point_matching.h"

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

// Decoded Draco points as float x y z, in Draco's order; with `faces`, also its faces as point indices.
bool decode_draco_points(const uint8_t* data, size_t size, uint32_t max_faces, std::vector<float>& points,
                         std::string& error, std::vector<uint32_t>* faces = nullptr) {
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

// The key frame as a Draco mesh: every input vertex a point; faces that repeat a corner carry no
// surface (Draco's connectivity coder would drop them anyway) and are left out.
std::unique_ptr<draco::Mesh> draco_mesh_of(const std::vector<double>& positions, const std::vector<uint32_t>& faces,
                                           std::vector<uint8_t>& referenced) {
  const size_t n = positions.size() / 3, face_count = faces.size() / 3;
  auto mesh = std::make_unique<draco::Mesh>();
  mesh->set_num_points(uint32_t(n));
  draco::GeometryAttribute attribute;
  attribute.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, sizeof(float) * 3, 0);
  draco::PointAttribute* position = mesh->attribute(mesh->AddAttribute(attribute, true, uint32_t(n)));
  for (size_t i = 0; i < n; ++i) {
    float p[3] = {float(positions[3 * i]), float(positions[3 * i + 1]), float(positions[3 * i + 2])};
    position->SetAttributeValue(draco::AttributeValueIndex(uint32_t(i)), p);
  }
  referenced.assign(n, 0);
  for (size_t j = 0; j < face_count; ++j) {
    uint32_t a = faces[3 * j], b = faces[3 * j + 1], c = faces[3 * j + 2];
    if (a == b || b == c || a == c) continue;
    mesh->AddFace({draco::PointIndex(a), draco::PointIndex(b), draco::PointIndex(c)});
    referenced[a] = referenced[b] = referenced[c] = 1;
  }
  return mesh;
}

bool encode_draco(const draco::Mesh& mesh, int qp, std::vector<uint8_t>& out, std::string& error) {
  out.clear();
  if (mesh.num_faces() == 0) return true;
  draco::Encoder encoder;
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, qp);
  encoder.SetSpeedOptions(3, 3);  // draco_encoder's -cl 7
  draco::EncoderBuffer buffer;
  draco::Status status = encoder.EncodeMeshToBuffer(mesh, &buffer);
  if (!status.ok()) return error = std::string("Draco encoder: ") + status.error_msg(), false;
  out.assign(buffer.data(), buffer.data() + buffer.size());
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

// The input vertex of every point of the Draco mesh that position matching cannot tell:
// coincident input vertices (which match the same point) and Draco's copies of non-manifold
// vertices (which no vertex matches). The faces decide: an input triangle (a, b, c) and a Draco
// face whose corners stand for a and b in that order say that its third point stands for c. Known
// corners spread from face to face until nothing changes. Returns the (point, vertex) pairs that
// differ from what the map tells, points ascending; points left unknown stay out (the caller's
// check of the faces then fails).
std::vector<uint32_t> resolve_point_vertices(const std::vector<uint32_t>& vertex_map,
                                             const std::vector<uint32_t>& input_faces,
                                             const std::vector<uint32_t>& draco_faces, uint32_t point_count) {
  const uint32_t unknown = UINT32_MAX;
  // What the map tells: a point named by exactly one vertex stands for it.
  std::vector<uint32_t> named(point_count, 0), vertex_of_point(point_count, unknown);
  for (uint32_t i = 0; i < vertex_map.size(); ++i)
    if (vertex_map[i] != 0 && vertex_map[i] <= point_count) {
      ++named[vertex_map[i] - 1];
      vertex_of_point[vertex_map[i] - 1] = i;
    }
  const std::vector<uint32_t> told = vertices_of_points(vertex_map, point_count);  // the decoder's reading
  for (uint32_t p = 0; p < point_count; ++p)
    if (named[p] != 1) vertex_of_point[p] = unknown;
  // Directed edge (a, b) of an input triangle -> its third corner.
  std::vector<std::pair<uint64_t, uint32_t>> third;
  third.reserve(input_faces.size());
  for (size_t f = 0; f + 2 < input_faces.size(); f += 3)
    for (int c = 0; c < 3; ++c)
      third.push_back({uint64_t(input_faces[f + c]) << 32 | input_faces[f + (c + 1) % 3], input_faces[f + (c + 2) % 3]});
  std::sort(third.begin(), third.end());
  auto third_of = [&](uint32_t a, uint32_t b) {
    const uint64_t key = uint64_t(a) << 32 | b;
    auto it = std::lower_bound(third.begin(), third.end(), std::make_pair(key, uint32_t(0)));
    return it != third.end() && it->first == key ? it->second : unknown;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t f = 0; f + 2 < draco_faces.size(); f += 3)
      for (int c = 0; c < 3; ++c) {
        const uint32_t p = draco_faces[f + (c + 2) % 3];
        const uint32_t a = vertex_of_point[draco_faces[f + c]], b = vertex_of_point[draco_faces[f + (c + 1) % 3]];
        if (vertex_of_point[p] != unknown || a == unknown || b == unknown) continue;
        const uint32_t v = third_of(a, b);
        if (v == unknown) continue;
        vertex_of_point[p] = v;
        changed = true;
      }
  }
  std::vector<uint32_t> pairs;
  for (uint32_t p = 0; p < point_count; ++p)
    if (vertex_of_point[p] != unknown && vertex_of_point[p] != told[p]) pairs.insert(pairs.end(), {p, vertex_of_point[p]});
  return pairs;
}

}  // namespace

bool encode_key_frame(const std::vector<double>& positions, const std::vector<uint32_t>& faces, int qp,
                      CodedKeyFrame& out, std::string& error) {
  const size_t n = positions.size() / 3, face_count = faces.size() / 3;
  std::vector<uint8_t> referenced;
  std::unique_ptr<draco::Mesh> mesh = draco_mesh_of(positions, faces, referenced);
  if (!encode_draco(*mesh, qp, out.draco_mesh, error)) return false;

  std::vector<float> points;
  std::vector<uint32_t> draco_faces;
  if (!out.draco_mesh.empty() && !decode_draco_points(out.draco_mesh.data(), out.draco_mesh.size(),
                                                      uint32_t(face_count), points, error, &draco_faces))
    return false;
  // A decoded point lies within half a quantisation step per axis of its input vertex.
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = std::numeric_limits<double>::infinity(), hi[k] = -lo[k];
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], positions[3 * i + k]), hi[k] = std::max(hi[k], positions[3 * i + k]);
  double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-30});
  double step = extent / double((1u << qp) - 1);
  out.vertex_map = match_points(positions, points, 2 * step);
  for (size_t i = 0; i < n; ++i)
    if (!referenced[i]) out.vertex_map[i] = 0;  // not in Draco's mesh: stored on its own
  const uint32_t point_count = uint32_t(points.size() / 3);
  out.point_vertices = resolve_point_vertices(out.vertex_map, faces, draco_faces, point_count);
  std::string unused;
  if (!faces_in_vertices(draco_faces, point_count, uint32_t(face_count), out.vertex_map, out.point_vertices,
                         out.faces, unused))
    out.faces.clear();
  out.loose_positions.clear();
  for (size_t i = 0; i < n; ++i)
    if (out.vertex_map[i] == 0)
      for (int k = 0; k < 3; ++k) out.loose_positions.push_back(float(positions[3 * i + k]));
  return positions_of_vertices(points, out.vertex_map, out.loose_positions, out.decoded, error);
}

bool decode_key_frame(const uint8_t* draco_mesh, size_t size, uint32_t max_faces, const std::vector<uint32_t>& vertex_map,
                      const std::vector<float>& loose_positions, std::vector<double>& positions, std::string& error,
                      const std::vector<uint32_t>* point_vertices, std::vector<uint32_t>* faces) {
  std::vector<float> points;
  std::vector<uint32_t> draco_faces;
  if (faces && size == 0) return error = "key frame: no Draco mesh to take the faces from", false;
  if (size > 0 && !decode_draco_points(draco_mesh, size, max_faces, points, error, faces ? &draco_faces : nullptr))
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

bool key_frame_chunk_faces(const format::KeyFrameChunk& key, const std::vector<uint32_t>& point_vertices,
                           uint32_t face_count, std::vector<uint32_t>& faces, std::string& error) {
  return key_frame_faces(key.draco_mesh.data(), key.draco_mesh.size(), face_count, key.vertex_map, point_vertices, faces,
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
