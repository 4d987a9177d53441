// Fuzz target: encode then decode a small random animated mesh.
// Input: bytes that choose the mesh (4..40 vertices, 1..24 faces with indices taken modulo the
// vertex count, so degenerate and repeated faces occur), 1..6 frames in [-10, 10], and the encoder
// options (GOP 1..4, 1..8 clusters, per-GOP or per-frame labels, qp 6..24, steps, extra anchors). When
// the input runs out, a generator seeded by the input's hash continues it.
// Properties: encode_sequence either succeeds or fails with a message; on success the part sizes
// add up to the file size, a second encode gives the same bytes, and the decoder gives back
// exactly frame_count frames of the right size, all finite, then kEnd; key frames lie within the
// Draco quantisation radius of the input, and anchors within half an anchor step per axis.
// Set LTMC_FUZZ_VERBOSE=1 to print the mesh, the options and encoder errors.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "bitstream/byte_source.h"
#include "codec/common/key_frame_decoding.h"
#include "codec/decoder/sequence_decoder.h"
#include "codec/encoder/sequence_encoder.h"
#include "format/chunk_reader.h"
#include "format/container.h"
#include "format/key_frame_chunk.h"
#include "format/sequence_header.h"
#include "input_bytes.h"

namespace {

using namespace ltmc;

void check(bool condition) {
  if (!condition) __builtin_trap();
}

using Bytes = fuzz::InputBytes;

double clamp10(double v) { return std::min(10.0, std::max(-10.0, v)); }

std::vector<std::vector<double>> make_frames(Bytes& in, uint32_t vertex_count, uint32_t frame_count) {
  std::vector<std::vector<double>> frames(frame_count, std::vector<double>(size_t(vertex_count) * 3));
  std::vector<double>& base = frames[0];
  for (double& v : base) v = in.coordinate();
  const uint32_t mode = in.below(4);
  for (uint32_t f = 1; f < frame_count; ++f) {
    std::vector<double>& frame = frames[f];
    if (mode == 0) {
      // Unrelated frames: the worst case for prediction.
      for (double& v : frame) v = in.coordinate();
    } else if (mode == 1) {
      // Small per-vertex noise around the first frame.
      for (size_t i = 0; i < frame.size(); ++i) frame[i] = clamp10(base[i] + in.offset(0.5));
    } else if (mode == 2) {
      // A rotation about z, a scale and a translation per frame: one affine map for every face.
      double angle = in.offset(3.14159), scale = 0.5 + in.u8() / 255.0, tx = in.offset(2), ty = in.offset(2);
      double c = std::cos(angle) * scale, s = std::sin(angle) * scale;
      for (uint32_t v = 0; v < vertex_count; ++v) {
        const double* p = &base[3 * v];
        frame[3 * v] = clamp10(c * p[0] - s * p[1] + tx);
        frame[3 * v + 1] = clamp10(s * p[0] + c * p[1] + ty);
        frame[3 * v + 2] = clamp10(p[2] * scale);
      }
    } else {
      // A bend: x displaced by a quadratic in z, growing over time.
      double amount = in.offset(0.2) * f;
      for (uint32_t v = 0; v < vertex_count; ++v) {
        const double* p = &base[3 * v];
        frame[3 * v] = clamp10(p[0] + amount * p[2] * p[2] / 10.0);
        frame[3 * v + 1] = p[1];
        frame[3 * v + 2] = p[2];
      }
    }
  }
  return frames;
}

double distance(const float* a, const double* b) {
  double s = 0;
  for (int k = 0; k < 3; ++k) s += (double(a[k]) - b[k]) * (double(a[k]) - b[k]);
  return std::sqrt(s);
}

// The anchors of each GOP, from the key frame chunks; keyed by the key frame's index.
std::map<uint32_t, std::vector<uint32_t>> anchors_by_key_frame(const std::vector<uint8_t>& file) {
  std::map<uint32_t, std::vector<uint32_t>> anchors;
  MemorySource source(file.data(), file.size());
  format::ChunkReader reader(source, 1u << 30);
  check(reader.read_file_header());
  format::Chunk chunk;
  format::SequenceHeader header;
  std::string error;
  const format::DecodeLimits limits;
  while (reader.next(chunk)) {
    if (chunk.type == format::kSequenceHeaderChunk) check(format::parse(chunk.payload, limits, header, error));
    if (chunk.type == format::kKeyFrameChunk) {
      format::KeyFrameChunk key;
      check(format::parse(chunk.payload, header, limits, key, error));
      anchors[key.frame_index] = key.anchors;
    }
  }
  check(reader.error().empty());
  return anchors;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Bytes in(data, size);
  const uint32_t vertex_count = 4 + in.below(37);
  const uint32_t face_count = 1 + in.below(24);
  const uint32_t frame_count = 1 + in.below(6);
  EncoderOptions options;
  options.gop_length = 1 + in.below(4);
  options.clusters = 1 + in.below(8);
  options.labels_per_gop = in.below(2) == 0;
  // Draco's entropy coder costs time in proportion to 2^qp, so high values are kept rare.
  const uint32_t qp_choice = in.u8();
  options.key_frame_qp = qp_choice < 240 ? 6 + int(qp_choice % 9) : 15 + int(qp_choice % 10);  // 6..14, rarely 15..24
  options.extra_anchors = in.below(9);                // 0..8
  options.matrix_step_log2 = 4 + int(in.below(9));    // 4..12
  options.anchor_step_log2 = 8 + int(in.below(13));   // 8..20
  options.kmeans_iterations = 1 + int(in.below(8));   // 1..8
  std::vector<uint32_t> faces(size_t(face_count) * 3);
  for (uint32_t& v : faces) v = in.u8() % vertex_count;
  const std::vector<std::vector<double>> frames = make_frames(in, vertex_count, frame_count);

  const FrameSource source = [&](uint32_t index, std::vector<double>& positions, std::string& error) {
    if (index >= frame_count) {
      error = "frame index past the end";
      return false;
    }
    positions = frames[index];
    return true;
  };
  static const bool verbose = std::getenv("LTMC_FUZZ_VERBOSE") != nullptr;
  if (verbose) {
    std::fprintf(stderr, "%u vertices, %u frames, gop %u, clusters %u, %s labels, qp %d, extra anchors %u, matrix step 2^-%d, "
                 "anchor step 2^-%d, %d k-means iterations\nfaces:", vertex_count, frame_count, options.gop_length,
                 options.clusters, options.labels_per_gop ? "per-GOP" : "per-frame", options.key_frame_qp,
                 options.extra_anchors, options.matrix_step_log2, options.anchor_step_log2, options.kmeans_iterations);
    for (size_t i = 0; i < faces.size(); i += 3) std::fprintf(stderr, " %u,%u,%u", faces[i], faces[i + 1], faces[i + 2]);
    std::fprintf(stderr, "\n");
    for (uint32_t t = 0; t < frame_count; ++t) {
      std::fprintf(stderr, "frame %u:", t);
      for (double v : frames[t]) std::fprintf(stderr, " %.17g", v);
      std::fprintf(stderr, "\n");
    }
  }
  std::vector<uint8_t> file;
  PartSizes sizes;
  std::string error;
  const bool encoded = encode_sequence(options, faces, vertex_count, frame_count, source, file, sizes, error);
  if (!encoded) {
    if (verbose) std::fprintf(stderr, "encoder: %s\n", error.c_str());
    check(!error.empty());
    return 0;
  }
  check(sizes.total() == file.size());
  {
    std::vector<uint8_t> again;
    PartSizes sizes_again;
    std::string error_again;
    check(encode_sequence(options, faces, vertex_count, frame_count, source, again, sizes_again, error_again));
    check(again == file);  // the encoder is deterministic
  }

  const std::map<uint32_t, std::vector<uint32_t>> anchors = anchors_by_key_frame(file);
  MemorySource stream(file.data(), file.size());
  SequenceDecoder decoder(stream);
  check(decoder.open());
  const format::SequenceHeader& header = decoder.header();
  check(header.vertex_count == vertex_count && header.face_count == face_count && header.frame_count == frame_count);
  check(same_triangles(decoder.faces(), faces));  // in the first key frame's order unless keep_face_order

  std::vector<float> xyz;
  for (uint32_t t = 0; t < frame_count; ++t) {
    if (decoder.next_frame(xyz) != SequenceDecoder::Status::kFrame) {
      if (verbose) std::fprintf(stderr, "decoder: %s\n", decoder.error().c_str());
      __builtin_trap();
    }
    check(xyz.size() == size_t(vertex_count) * 3);
    for (float v : xyz) check(std::isfinite(v));
    const std::vector<double>& input = frames[t];
    // The GOP's key frame: the last one at or before t (a short last GOP joins the one before).
    check(!anchors.empty() && anchors.begin()->first == 0);
    const uint32_t key = std::prev(anchors.upper_bound(t))->first;
    check(key + options.gop_length > t || std::next(anchors.find(key)) == anchors.end());
    if (t == key) {
      // Draco quantises to steps of extent / (2^qp - 1); the encoder matches points within 2 steps.
      double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
      for (uint32_t v = 0; v < vertex_count; ++v)
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], input[3 * v + k]), hi[k] = std::max(hi[k], input[3 * v + k]);
      const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-30});
      const double step = extent / double((1u << options.key_frame_qp) - 1);
      for (uint32_t v = 0; v < vertex_count; ++v) check(distance(&xyz[3 * v], &input[3 * v]) <= 2 * step + 1e-5);
    } else {
      // Anchor positions are coded exactly as integers times the anchor step.
      const double bound = 0.5 * std::sqrt(3.0) * header.anchor_step + 1e-5;
      for (uint32_t a : anchors.at(key)) check(distance(&xyz[3 * a], &input[3 * a]) <= bound);
    }
  }
  check(decoder.frames_decoded() == frame_count);
  const SequenceDecoder::Status end = decoder.next_frame(xyz);
  if (end != SequenceDecoder::Status::kEnd && verbose) std::fprintf(stderr, "decoder: %s\n", decoder.error().c_str());
  check(end == SequenceDecoder::Status::kEnd);
  return 0;
}
