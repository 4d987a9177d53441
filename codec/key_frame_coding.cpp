#include "codec/key_frame_coding.h"

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <algorithm>
#include <cstring>
#include <cmath>
#include <limits>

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

// Decoded Draco points as float x y z, in Draco's order.
bool decode_draco_points(const uint8_t* data, size_t size, uint32_t max_faces, std::vector<float>& points,
                         std::string& error) {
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
  return true;
}

}  // namespace

bool encode_key_frame(const std::vector<double>& positions, const std::vector<uint32_t>& faces, int qp,
                      CodedKeyFrame& out, std::string& error) {
  const size_t n = positions.size() / 3, face_count = faces.size() / 3;
  draco::Mesh mesh;
  mesh.set_num_points(uint32_t(n));
  draco::GeometryAttribute attribute;
  attribute.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, sizeof(float) * 3, 0);
  int id = mesh.AddAttribute(attribute, true, uint32_t(n));
  draco::PointAttribute* position = mesh.attribute(id);
  for (size_t i = 0; i < n; ++i) {
    float p[3] = {float(positions[3 * i]), float(positions[3 * i + 1]), float(positions[3 * i + 2])};
    position->SetAttributeValue(draco::AttributeValueIndex(uint32_t(i)), p);
  }
  // Faces that repeat a corner carry no surface; Draco's connectivity coder would drop them anyway.
  std::vector<uint8_t> referenced(n, 0);
  for (size_t j = 0; j < face_count; ++j) {
    uint32_t a = faces[3 * j], b = faces[3 * j + 1], c = faces[3 * j + 2];
    if (a == b || b == c || a == c) continue;
    mesh.AddFace({draco::PointIndex(a), draco::PointIndex(b), draco::PointIndex(c)});
    referenced[a] = referenced[b] = referenced[c] = 1;
  }
  draco::Encoder encoder;
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, qp);
  encoder.SetSpeedOptions(3, 3);  // draco_encoder's -cl 7
  draco::EncoderBuffer buffer;
  if (mesh.num_faces() > 0) {
    draco::Status status = encoder.EncodeMeshToBuffer(mesh, &buffer);
    if (!status.ok()) {
      error = std::string("Draco encoder: ") + status.error_msg();
      return false;
    }
  }
  out.draco_mesh.assign(buffer.data(), buffer.data() + buffer.size());

  std::vector<float> points;
  if (!out.draco_mesh.empty() &&
      !decode_draco_points(out.draco_mesh.data(), out.draco_mesh.size(), uint32_t(face_count), points, error))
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
  out.loose_positions.clear();
  for (size_t i = 0; i < n; ++i)
    if (out.vertex_map[i] == 0)
      for (int k = 0; k < 3; ++k) out.loose_positions.push_back(float(positions[3 * i + k]));
  return decode_key_frame(out.draco_mesh.data(), out.draco_mesh.size(), uint32_t(face_count), out.vertex_map,
                          out.loose_positions, out.decoded, error);
}

bool decode_key_frame(const uint8_t* draco_mesh, size_t size, uint32_t max_faces, const std::vector<uint32_t>& vertex_map,
                      const std::vector<float>& loose_positions, std::vector<double>& positions, std::string& error) {
  std::vector<float> points;
  if (size > 0 && !decode_draco_points(draco_mesh, size, max_faces, points, error)) return false;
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
