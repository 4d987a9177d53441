// The encoder's side of key frames: the Draco mesh, the vertex map by position matching, and the
// points whose vertex only the faces tell.
#include "codec/encoder/key_frame_encoding.h"

#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "codec/common/draco_points.h"
#include "codec/common/key_frame_decoding.h"
#include "codec/common/vertex_map_neighbours.h"
#include "codec/encoder/bounding_box.h"
#include "codec/encoder/point_matching.h"

namespace ltmc {
namespace {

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
  encoder.SetSpeedOptions(0, 0);  // draco_encoder's -cl 10
  draco::EncoderBuffer buffer;
  draco::Status status = encoder.EncodeMeshToBuffer(mesh, &buffer);
  if (!status.ok()) return error = std::string("Draco encoder: ") + status.error_msg(), false;
  out.assign(buffer.data(), buffer.data() + buffer.size());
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

bool vertex_map_smaller_by_neighbours(const std::vector<uint32_t>& vertex_map,
                                      const format::VertexMapNeighbourCode& code) {
  format::KeyFrameChunk chunk;
  chunk.vertex_map = vertex_map;
  chunk.vertex_map_code = code;
  return format::vertex_map_bytes(chunk, true) < format::vertex_map_bytes(chunk, false);
}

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
  double extent = BoundingBox::of(positions).largest_side(1e-30);
  double step = extent / double((1u << qp) - 1);
  out.vertex_map = match_points(positions, points, 2 * step);
  for (size_t i = 0; i < n; ++i)
    if (!referenced[i]) out.vertex_map[i] = 0;  // not in Draco's mesh: stored on its own
  const uint32_t point_count = uint32_t(points.size() / 3);
  out.vertex_map_code = code_vertex_map_by_neighbours(out.vertex_map, draco_faces, point_count);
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

}  // namespace ltmc
