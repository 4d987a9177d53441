#include "draco_method.h"

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "codec/encoder/point_matching.h"
#include "decoder_memory.h"
#include "run_timer.h"

namespace ltmc::bench {
namespace {

// As a Draco user would: a mesh with one point per vertex and float positions. Faces that repeat
// a corner are left out (they carry no surface, and Draco's connectivity coder drops them).
std::vector<uint8_t> draco_encode_frame(const std::vector<double>& positions, const std::vector<uint32_t>& faces,
                                        int qp) {
  const uint32_t n = uint32_t(positions.size() / 3);
  draco::Mesh mesh;
  mesh.set_num_points(n);
  draco::GeometryAttribute attribute;
  attribute.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, sizeof(float) * 3, 0);
  draco::PointAttribute* position = mesh.attribute(mesh.AddAttribute(attribute, true, n));
  for (uint32_t i = 0; i < n; ++i) {
    float p[3] = {float(positions[3 * i]), float(positions[3 * i + 1]), float(positions[3 * i + 2])};
    position->SetAttributeValue(draco::AttributeValueIndex(i), p);
  }
  for (size_t j = 0; j + 2 < faces.size(); j += 3) {
    uint32_t a = faces[j], b = faces[j + 1], c = faces[j + 2];
    if (a != b && b != c && a != c) mesh.AddFace({draco::PointIndex(a), draco::PointIndex(b), draco::PointIndex(c)});
  }
  draco::Encoder encoder;
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, qp);
  encoder.SetSpeedOptions(3, 3);  // draco_encoder -cl 7: speed 10 - 7
  draco::EncoderBuffer buffer;
  draco::Status status = encoder.EncodeMeshToBuffer(mesh, &buffer);
  if (!status.ok()) throw std::runtime_error(std::string("Draco encoder: ") + status.error_msg());
  return std::vector<uint8_t>(buffer.data(), buffer.data() + buffer.size());
}

// Decoded positions, x y z per point in Draco's order; false if the bytes do not decode.
bool draco_decode_frame(const uint8_t* data, size_t size, std::vector<float>& points) {
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(data), size);
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) return false;
  std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  const draco::PointAttribute* position = mesh->GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (!position || position->num_components() != 3) return false;
  points.resize(size_t(mesh->num_points()) * 3);
  for (uint32_t p = 0; p < mesh->num_points(); ++p)
    if (!position->ConvertValue<float, 3>(position->mapped_index(draco::PointIndex(p)), &points[3 * p])) return false;
  return true;
}

// Draco's points back in the input's vertex order: each vertex takes the nearest decoded point.
// The grid search covers two quantisation steps; a vertex with nothing that close (Draco dropped
// it, or it is far from every surface point) is searched for among all points.
std::vector<double> undo_draco_order(const std::vector<double>& positions, const std::vector<float>& points, int qp,
                                     uint32_t& unmatched) {
  const size_t n = positions.size() / 3, m = points.size() / 3;
  double extent = 0;
  for (int k = 0; k < 3; ++k) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (size_t i = 0; i < n; ++i) lo = std::min(lo, positions[3 * i + k]), hi = std::max(hi, positions[3 * i + k]);
    extent = std::max(extent, hi - lo);
  }
  const double step = std::max(extent, 1e-30) / double((uint64_t(1) << qp) - 1);
  std::vector<uint32_t> map = match_points(positions, points, 2 * step);
  std::vector<double> ordered(3 * n);
  for (size_t i = 0; i < n; ++i) {
    uint32_t point = map[i];
    if (point == 0 && m > 0) {
      ++unmatched;
      double best = std::numeric_limits<double>::infinity();
      for (size_t p = 0; p < m; ++p) {
        double d = 0;
        for (int k = 0; k < 3; ++k)
          d += (positions[3 * i + k] - points[3 * p + k]) * (positions[3 * i + k] - points[3 * p + k]);
        if (d < best) best = d, point = uint32_t(p + 1);
      }
    }
    for (int k = 0; k < 3; ++k) ordered[3 * i + k] = point ? points[3 * (point - 1) + k] : NAN;
  }
  return ordered;
}

}  // namespace

bool decode_draco_frames_only(const std::vector<uint8_t>& packed) {
  std::vector<float> points;
  size_t at = 0;
  while (at < packed.size()) {
    if (packed.size() - at < 4) return false;
    size_t size =
        size_t(packed[at]) | size_t(packed[at + 1]) << 8 | size_t(packed[at + 2]) << 16 | size_t(packed[at + 3]) << 24;
    at += 4;
    if (packed.size() - at < size || !draco_decode_frame(&packed[at], size, points)) return false;
    at += size;
  }
  return true;
}

MethodResult run_draco(const BenchSequence& sequence, int qp, int encode_runs, int decode_runs,
                       DecoderMemoryProbe* probe, int probe_decoder) {
  MethodResult result;
  result.key = "draco-qp" + std::to_string(qp);
  result.label = "Draco qp " + std::to_string(qp);
  const uint32_t frames = sequence.frame_count();

  std::vector<std::vector<uint8_t>> coded(frames);
  std::vector<double> encode_seconds;
  for (int run = 0; run < encode_runs; ++run) {
    Stopwatch watch;
    for (uint32_t t = 0; t < frames; ++t) coded[t] = draco_encode_frame(sequence.frames[t], sequence.faces, qp);
    encode_seconds.push_back(watch.seconds());
  }
  for (const auto& frame : coded) result.bytes += frame.size();
  result.bpvf = 8.0 * double(result.bytes) / sequence.vertex_frames();
  result.encode_fps = frames / median(encode_seconds);

  ErrorAccumulator errors(sequence.faces);
  std::vector<float> points;
  uint32_t unmatched = 0;
  for (uint32_t t = 0; t < frames; ++t) {
    if (!draco_decode_frame(coded[t].data(), coded[t].size(), points))
      throw std::runtime_error("Draco decoder failed on frame " + std::to_string(t));
    errors.add_frame(sequence.frames[t], undo_draco_order(sequence.frames[t], points, qp, unmatched));
  }
  result.errors = errors.summary();

  std::vector<double> decode_seconds;
  for (int run = 0; run < decode_runs; ++run) {
    Stopwatch watch;
    for (uint32_t t = 0; t < frames; ++t) draco_decode_frame(coded[t].data(), coded[t].size(), points);
    decode_seconds.push_back(watch.seconds());
  }
  result.decode_fps = frames / median(decode_seconds);

  if (probe) {
    std::vector<uint8_t> packed;
    for (const auto& frame : coded) {
      for (int b = 0; b < 4; ++b) packed.push_back(uint8_t(frame.size() >> (8 * b)));
      packed.insert(packed.end(), frame.begin(), frame.end());
    }
    result.decoder_peak_mib = double(probe->peak_kib(probe_decoder, packed)) / 1024.0;
  }
  result.figures = {{"qp", qp}, {"unmatched_vertices", unmatched}, {"encode_seconds", median(encode_seconds)}};
  return result;
}

}  // namespace ltmc::bench
