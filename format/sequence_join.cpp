#include "format/sequence_join.h"

#include <algorithm>
#include <charconv>

#include "bitstream/byte_source.h"
#include "bitstream/byte_writer.h"
#include "format/chunk_reader.h"
#include "format/connectivity_chunk.h"
#include "format/container.h"
#include "format/intermediate_frame_chunk.h"
#include "format/intermediate_gop_chunk.h"
#include "format/key_frame_chunk.h"
#include "format/residual_modes_chunk.h"
#include "format/seek_index_chunk.h"
#include "format/segment_chunk.h"
#include "format/texture_coordinates_chunk.h"

namespace ltmc::format {
namespace {

// The shortest text that reads back as `value` in its own type (a float's 29.97 stays "29.97").
template <typename T>
std::string number(T value) {
  char text[32];
  return std::string(text, std::to_chars(text, text + sizeof text, value).ptr);
}

// The first field in which two sequence headers differ that a joined file cannot hold both of
// ("" if none): the frame rate and the matrix step are the file's. The mesh's counts and anchor
// step are a segment's (a piece that differs starts one), and the others bind nothing (the joined
// file keeps the first piece's GOP length and key-frame qp, and the largest cluster count).
std::string header_difference(const SequenceHeader& a, const SequenceHeader& b) {
  // "frame rate 25, not 30": b's value, then a's.
  auto differ = [](const char* field, auto x, auto y) {
    return std::string(field) + " " + number(y) + ", not " + number(x);
  };
  if (a.frames_per_second != b.frames_per_second) return differ("frame rate", a.frames_per_second, b.frames_per_second);
  if (a.matrix_step_log2 != b.matrix_step_log2)
    return differ("matrix step log2", a.matrix_step_log2, b.matrix_step_log2);
  return {};
}

// KEYF, INTF, INTG and RMOD payloads all start with a frame index as a u32.
void set_frame_index(std::vector<uint8_t>& payload, uint32_t index) {
  for (int i = 0; i < 4; ++i) payload[i] = uint8_t(index >> (8 * i));
}

// A segment's mesh as a piece gives it (after its SEQH, or a SEGM of its own): the chunks that
// start it, kept as they are, and what they mean, to tell whether two pieces' meshes are the same.
struct SegmentMesh {
  SequenceHeader header;  // V, F and the anchor step are the segment's
  uint32_t connectivity_type = 0;  // CONN or CONK
  std::vector<uint8_t> connectivity_payload;
  std::vector<uint8_t> texture_payload;  // TEXC (format 1.5), empty without
  std::vector<uint32_t> faces;
  std::vector<float> corner_uvs;  // u v per corner of the faces; empty without

  bool same_mesh(const SegmentMesh& other) const {
    return header.vertex_count == other.header.vertex_count && header.face_count == other.header.face_count &&
           header.anchor_step == other.header.anchor_step && faces == other.faces && corner_uvs == other.corner_uvs;
  }
};

// What the join carries from one piece to the next, and the joined file's frame chunks.
struct JoinState {
  JoinState(const DecodeLimits& l, const KeyFrameDecoding& k) : limits(l), key_frames(k) {}
  const DecodeLimits& limits;
  const KeyFrameDecoding& key_frames;
  SequenceHeader first_header;
  uint32_t max_clusters = 0;
  std::string first_name;
  bool have_segment = false;
  SegmentMesh first_segment;  // the joined file's, whose chunks follow its SEQH
  SegmentMesh segment;        // the joined file's segment in force
  std::vector<uint32_t> vertex_map;   // the one in force at the end of the chunks so far (empty: unknown)
  ByteWriter frames;                  // the chunks after the first connectivity, renumbered
  std::vector<SeekEntry> seek_index;  // offsets within `frames`, moved on once the prefix is known
  std::vector<SeekSegment> segments;  // likewise
  uint32_t frames_before = 0;         // frames of the pieces already joined
  JoinSummary summary;
};

// The coordinates of each corner of `faces` that a TEXC payload gives, u v per corner.
bool corner_uvs_of(const std::vector<uint8_t>& payload, const std::vector<uint32_t>& faces, uint32_t vertex_count,
                   std::vector<float>& corner_uvs, std::string& error) {
  TextureCoordinatesChunk chunk;
  if (!parse_texture_coordinates(payload, faces, vertex_count, chunk, error)) return false;
  corner_uvs.resize(2 * chunk.corners.size());
  for (size_t c = 0; c < chunk.corners.size(); ++c) {
    corner_uvs[2 * c] = chunk.u(chunk.corners[c]);
    corner_uvs[2 * c + 1] = chunk.v(chunk.corners[c]);
  }
  return true;
}

bool append_piece(const JoinPiece& piece, bool is_first, JoinState& s, std::string& error) {
  auto fail = [&](const std::string& message) {
    error = piece.name + ": " + message;
    return false;
  };
  MemorySource source(piece.data, piece.size);
  ChunkReader reader(source, s.limits.max_chunk_size);
  if (!reader.read_file_header()) return fail(reader.error());
  Chunk chunk;
  uint32_t frame = 0;  // frame index within the piece
  auto next = [&] {
    if (reader.next(chunk)) return true;
    if (!reader.error().empty()) return fail(reader.error());
    return fail("the file ends after " + std::to_string(frame) + " frames, without its final chunk");
  };

  std::string message;
  SequenceHeader header;
  if (!next()) return false;
  if (chunk.type != kSequenceHeaderChunk) return fail("the first chunk is not the sequence header");
  if (!parse(chunk.payload, s.limits, header, message)) return fail(message);
  if (is_first) {
    s.first_header = header;
    s.first_name = piece.name;
  } else {
    std::string difference = header_difference(s.first_header, header);
    if (!difference.empty()) return fail("not the same sequence as " + s.first_name + " (" + difference + ")");
  }
  s.max_clusters = std::max(s.max_clusters, header.max_clusters);

  // A segment's mesh: the piece's first, after its SEQH, or one after a SEGM of the piece's own
  // (format 1.8). Its faces are known at once from CONN, or from CONK's first KEYF; the piece's
  // first KEYF of the segment then decides whether the joined file goes on in the segment in force
  // or starts one.
  SegmentMesh mesh;
  std::vector<uint32_t> point_vertices;  // CONK's, for the segment's first KEYF
  bool mesh_pending = false;             // read, not yet compared with the joined segment in force
  auto read_segment_start = [&](const SequenceHeader& segment_header) {
    mesh = SegmentMesh{};
    mesh.header = segment_header;
    if (!next()) return false;
    if (chunk.type == kTextureCoordinatesChunk) {
      mesh.texture_payload = std::move(chunk.payload);
      if (!next()) return false;
    }
    if (chunk.type != kConnectivityChunk && chunk.type != kKeyFrameConnectivityChunk)
      return fail("the chunk at byte " + std::to_string(chunk.offset) + " is not the connectivity");
    mesh.connectivity_type = chunk.type;
    if (chunk.type == kKeyFrameConnectivityChunk) {
      if (!parse_key_frame_connectivity(chunk.payload, segment_header.vertex_count, segment_header.face_count,
                                        point_vertices, message))
        return fail(message);
      if (!s.key_frames.faces) return fail("its faces come from its key frame, which this join cannot decode");
    } else if (!parse_connectivity(chunk.payload, segment_header.vertex_count, segment_header.face_count, mesh.faces,
                                   message)) {
      return fail(message);
    }
    mesh.connectivity_payload = std::move(chunk.payload);
    mesh_pending = true;
    return true;
  };
  // At the segment's first KEYF: its faces and texture coordinates are known, and the joined file
  // goes on in its segment in force if the mesh is the same, or starts a segment with it.
  auto place_segment = [&](const KeyFrameChunk& key, const std::string& where) {
    mesh_pending = false;
    if (mesh.connectivity_type == kKeyFrameConnectivityChunk &&
        !s.key_frames.faces(key, point_vertices, mesh.header.face_count, mesh.faces, message))
      return fail(where + message);
    if (!mesh.texture_payload.empty() &&
        !corner_uvs_of(mesh.texture_payload, mesh.faces, mesh.header.vertex_count, mesh.corner_uvs, message))
      return fail(message);
    if (!s.have_segment) {
      s.have_segment = true;
      s.first_segment = mesh;
    } else if (!mesh.same_mesh(s.segment)) {
      SegmentChunk start;
      start.frame_index = s.frames_before + frame;
      start.vertex_count = mesh.header.vertex_count;
      start.face_count = mesh.header.face_count;
      start.anchor_step = mesh.header.anchor_step;
      s.segments.push_back({uint32_t(s.seek_index.size()), s.frames.size()});
      write_chunk(s.frames, kSegmentChunk, serialize(start));
      if (!mesh.texture_payload.empty()) write_chunk(s.frames, kTextureCoordinatesChunk, mesh.texture_payload);
      write_chunk(s.frames, mesh.connectivity_type, mesh.connectivity_payload);
      s.vertex_map.clear();  // a segment's first key frame sends its map
    } else {
      return true;
    }
    s.segment = std::move(mesh);
    return true;
  };
  if (!read_segment_start(header)) return false;

  SequenceHeader bounds = chunk_bounds(header, s.limits);  // an open-ended piece's count comes with FEND
  uint32_t anchor_count = 0;
  bool split_mode_coefficients = false;  // the latest key frame's flag bit 3, for its RMOD's layout
  bool have_key_frame = false;           // in the piece's segment
  while (true) {
    if (!next()) return false;
    const std::string where = "frame " + std::to_string(frame) + " (" + chunk_name(chunk.type) + " chunk at byte " +
                              std::to_string(chunk.offset) + "): ";
    if (mesh_pending && chunk.type != kKeyFrameChunk && is_critical(chunk.type))
      return fail(where + "the connectivity is not followed by a key frame");
    if (chunk.type == kKeyFrameChunk) {
      KeyFrameChunk key;
      if (!parse(chunk.payload, bounds, s.limits, key, message)) return fail(where + message);
      if (key.frame_index != frame) return fail(where + "frame index out of order");
      if (!have_key_frame && !key.has_vertex_map) return fail(where + "the first key frame has no vertex map");
      const uint32_t joined_index = s.frames_before + frame;
      if (mesh_pending && !place_segment(key, where)) return false;
      // A map by neighbours (1.6) is formed by the codec (it takes the Draco faces); without that,
      // it is kept and the map in force is unknown (empty), so the next map is kept too.
      if (key.has_vertex_map && key.vertex_map_by_neighbours && s.key_frames.vertex_map &&
          !s.key_frames.vertex_map(key, bounds.face_count, key.vertex_map, message))
        return fail(where + message);
      const bool map_known = !key.vertex_map_by_neighbours || !key.vertex_map.empty();
      if (key.has_vertex_map && map_known && !s.vertex_map.empty() && key.vertex_map == s.vertex_map) {
        key.has_vertex_map = false;  // the decoder keeps the map in force; sending it again is waste
        key.vertex_map_by_neighbours = false;
        key.vertex_map.clear();
        key.frame_index = joined_index;
        chunk.payload = serialize(key);
        ++s.summary.vertex_maps_left_out;
      } else {
        if (key.has_vertex_map) s.vertex_map = std::move(key.vertex_map);  // empty: not known
        set_frame_index(chunk.payload, joined_index);
      }
      anchor_count = uint32_t(key.anchors.size());
      split_mode_coefficients = key.split_mode_coefficients;
      have_key_frame = true;
      s.seek_index.push_back({joined_index, s.frames.size()});
      ++s.summary.key_frames;
    } else if (chunk.type == kSegmentChunk) {  // 1.8: the piece's own mesh changes here
      if (!header.segmented) return fail(where + "a segment in a file whose sequence header does not allow them");
      if (!have_key_frame) return fail(where + "a segment before the first key frame");
      SegmentChunk segment;
      if (!parse(chunk.payload, bounds, s.limits, segment, message)) return fail(where + message);
      if (segment.frame_index != frame) return fail(where + "frame index out of order");
      const SequenceHeader segment_bounds = segment_header(bounds, segment);
      if (!read_segment_start(segment_header(header, segment))) return false;
      bounds = segment_bounds;
      have_key_frame = false;
      continue;
    } else if (chunk.type == kIntermediateFrameChunk) {
      if (!have_key_frame) return fail(where + "intermediate frame before any key frame");
      IntermediateFrameChunk intermediate;
      if (!parse(chunk.payload, bounds, anchor_count, intermediate, message)) return fail(where + message);
      if (intermediate.frame_index != frame) return fail(where + "frame index out of order");
      set_frame_index(chunk.payload, s.frames_before + frame);
    } else if (chunk.type == kIntermediateGopChunk) {  // 1.6: all the GOP's intermediate frames
      if (!have_key_frame) return fail(where + "intermediate frames before any key frame");
      IntermediateGopFrames intermediates;
      if (!intermediates.parse(chunk.payload, bounds, s.limits, anchor_count, message)) return fail(where + message);
      if (intermediates.first_frame_index() != frame) return fail(where + "frame index out of order");
      set_frame_index(chunk.payload, s.frames_before + frame);
      write_chunk(s.frames, chunk.type, chunk.payload);
      frame += intermediates.frame_count();
      continue;
    } else if (chunk.type == kResidualModesChunk) {
      ResidualModesChunk modes;
      modes.split_coefficients = split_mode_coefficients;
      if (!parse(chunk.payload, bounds, s.limits, modes, message)) return fail(where + message);
      if (!have_key_frame || modes.frame_index + 1 != frame)
        return fail(where + "residual modes that do not follow their key frame");
      set_frame_index(chunk.payload, s.frames_before + modes.frame_index);
      write_chunk(s.frames, chunk.type, chunk.payload);
      continue;  // the key frame's modes: no frame of its own
    } else if (chunk.type == kFinalChunk) {
      uint32_t count = 0;
      if (!parse_final(chunk.payload, count) || count != frame || frame == 0 ||
          (header.frame_count != 0 && count != header.frame_count))
        return fail(where + "the final chunk's frame count does not match the frames in the file");
      if (!reader.at_end()) return fail("bytes after the final chunk");
      break;
    } else if (chunk.type == kSequenceHeaderChunk || chunk.type == kConnectivityChunk ||
               chunk.type == kKeyFrameConnectivityChunk || chunk.type == kTextureCoordinatesChunk) {
      return fail(where + "the chunk appears a second time, or out of place");
    } else if (is_critical(chunk.type)) {
      return fail("unknown critical chunk " + chunk_name(chunk.type) + " at byte " + std::to_string(chunk.offset));
    } else {
      continue;  // ancillary (an old seek index, or unknown): dropped
    }
    write_chunk(s.frames, chunk.type, chunk.payload);
    ++frame;
  }
  if (uint64_t(s.frames_before) + frame > s.limits.max_frames)
    return fail("the joined file would have more frames than the limit of " + std::to_string(s.limits.max_frames));
  s.frames_before += frame;
  return true;
}

}  // namespace

bool join_sequences(const std::vector<JoinPiece>& pieces, std::vector<uint8_t>& out, JoinSummary& summary,
                    std::string& error, const KeyFrameDecoding& key_frames, const DecodeLimits& limits) {
  if (pieces.empty()) return error = "no files to join", false;
  JoinState state(limits, key_frames);
  for (size_t i = 0; i < pieces.size(); ++i)
    if (!append_piece(pieces[i], i == 0, state, error)) return false;

  SequenceHeader header = state.first_segment.header;
  header.frame_count = state.frames_before;
  header.max_clusters = state.max_clusters;
  header.gop_length = state.first_header.gop_length;
  header.key_frame_qp = state.first_header.key_frame_qp;
  header.segmented = !state.segments.empty();
  ByteWriter file;
  write_file_header(file, kWrittenMinorVersion);
  write_chunk(file, kSequenceHeaderChunk, serialize(header));
  const SegmentMesh& first = state.first_segment;
  if (!first.texture_payload.empty()) write_chunk(file, kTextureCoordinatesChunk, first.texture_payload);
  write_chunk(file, first.connectivity_type, first.connectivity_payload);
  const uint64_t frames_start = file.size();
  file.bytes(state.frames.data());
  for (SeekEntry& entry : state.seek_index) entry.offset += frames_start;
  for (SeekSegment& segment : state.segments) segment.offset += frames_start;
  write_chunk(file, kSeekIndexChunk,
              serialize_seek_index(state.seek_index, header.segmented ? &state.segments : nullptr));
  write_chunk(file, kFinalChunk, serialize_final(header.frame_count));
  out = file.take();
  summary = state.summary;
  summary.frame_count = header.frame_count;
  summary.segments = uint32_t(state.segments.size()) + 1;
  return true;
}

}  // namespace ltmc::format
