#include "codec/encoder/segment_encoding.h"

#include <algorithm>
#include <numeric>

#include "codec/common/key_frame_decoding.h"
#include "codec/encoder/key_frame_encoding.h"
#include "format/sequence_join.h"

namespace ltmc {
namespace {

// The segment's vertices in its first frame's Draco point order (EncoderOptions::
// key_frame_vertex_order): `order[k]` is the input vertex that becomes vertex k. Loose vertices
// (the map's zeros) go last, and vertices on one point keep their input order.
bool key_frame_order(const EncoderOptions& options, const SegmentInput& segment, const FrameSource& source,
                     std::vector<uint32_t>& order, std::string& error) {
  std::vector<double> first;
  if (!source(segment.first_frame, first, error)) return false;
  CodedKeyFrame coded;
  if (!encode_key_frame(first, segment.faces, key_frame_qp_of(options), coded, error)) return false;
  order.resize(segment.vertex_count);
  std::iota(order.begin(), order.end(), 0u);
  auto point = [&](uint32_t v) { return coded.vertex_map[v] == 0 ? UINT32_MAX : coded.vertex_map[v]; };
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return point(a) < point(b); });
  return true;
}

}  // namespace

bool encode_segments(const EncoderOptions& options, const std::vector<SegmentInput>& segments, const FrameSource& source,
                     std::vector<uint8_t>& out, PartSizes& sizes, std::string& error, const ProgressCallback& progress,
                     std::vector<FrameRecord>* frame_records, std::vector<GopRecord>* gop_records) {
  if (segments.empty()) return error = "nothing to encode", false;
  if (frame_records) frame_records->clear();
  if (gop_records) gop_records->clear();
  sizes = {};
  std::vector<std::vector<uint8_t>> files(segments.size());
  uint32_t next_frame = 0;
  for (size_t s = 0; s < segments.size(); ++s) {
    const SegmentInput& segment = segments[s];
    if (segment.first_frame != next_frame || segment.frame_count == 0)
      return error = "segment " + std::to_string(s) + " does not follow the one before", false;
    next_frame += segment.frame_count;
    EncoderOptions segment_options = options;
    segment_options.texture_coordinates = segment.texture_coordinates;
    if (segment.anchor_step > 0) segment_options.anchor_step = segment.anchor_step;
    // The segment's vertex order: the input's, or its key frame's.
    std::vector<uint32_t> order, faces = segment.faces;
    if (options.key_frame_vertex_order) {
      if (!key_frame_order(options, segment, source, order, error)) return false;
      std::vector<uint32_t> new_index(order.size());
      for (uint32_t k = 0; k < order.size(); ++k) new_index[order[k]] = k;
      for (uint32_t& corner : faces) corner = new_index[corner];
    }
    const FrameSource segment_source = [&](uint32_t t, std::vector<double>& xyz, std::string& e) {
      if (order.empty()) return source(segment.first_frame + t, xyz, e);
      std::vector<double> input;
      if (!source(segment.first_frame + t, input, e)) return false;
      if (input.size() != 3 * order.size()) return e = "frame " + std::to_string(segment.first_frame + t) + ": the wrong vertex count", false;
      xyz.resize(input.size());
      for (size_t k = 0; k < order.size(); ++k)
        for (int c = 0; c < 3; ++c) xyz[3 * k + c] = input[3 * size_t(order[k]) + c];
      return true;
    };
    const ProgressCallback segment_progress = [&](uint32_t done) {
      if (progress) progress(segment.first_frame + done);
    };
    PartSizes segment_sizes;
    std::vector<FrameRecord> segment_frames;
    std::vector<GopRecord> segment_gops;
    if (!encode_sequence(segment_options, faces, segment.vertex_count, segment.frame_count, segment_source,
                         files[s], segment_sizes, error, segment_progress, frame_records ? &segment_frames : nullptr,
                         gop_records ? &segment_gops : nullptr))
      return false;
    sizes.key_frames += segment_sizes.key_frames;
    sizes.connectivity += segment_sizes.connectivity;
    sizes.labels += segment_sizes.labels;
    sizes.matrices += segment_sizes.matrices;
    sizes.anchors += segment_sizes.anchors;
    sizes.modes += segment_sizes.modes;
    sizes.container += segment_sizes.container;
    sizes.texture_coordinates += segment_sizes.texture_coordinates;
    for (FrameRecord& record : segment_frames) {
      record.frame += segment.first_frame;
      frame_records->push_back(std::move(record));
    }
    for (GopRecord& record : segment_gops) {
      record.first_frame += segment.first_frame;
      gop_records->push_back(std::move(record));
    }
  }
  if (segments.size() == 1) {
    out = std::move(files[0]);
    return true;
  }
  std::vector<format::JoinPiece> pieces;
  for (size_t s = 0; s < files.size(); ++s)
    pieces.push_back({"segment " + std::to_string(s), files[s].data(), files[s].size()});
  std::vector<uint8_t> joined;
  format::JoinSummary summary;
  if (!format::join_sequences(pieces, joined, summary, error, {key_frame_chunk_faces, key_frame_vertex_map}))
    return error = "joining the segments: " + error, false;
  uint64_t apart = 0;
  for (const std::vector<uint8_t>& file : files) apart += file.size();
  sizes.container = sizes.container + joined.size() - apart;  // the join's savings are the container's
  out = std::move(joined);
  return true;
}

}  // namespace ltmc
