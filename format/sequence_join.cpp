#include "format/sequence_join.h"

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
#include "format/texture_coordinates_chunk.h"

namespace ltmc::format {
namespace {

// The shortest text that reads back as `value` in its own type (a float's 29.97 stays "29.97").
template <typename T>
std::string number(T value) {
  char text[32];
  return std::string(text, std::to_chars(text, text + sizeof text, value).ptr);
}

// The first field, other than frame_count, in which two sequence headers differ ("" if none).
std::string header_difference(const SequenceHeader& a, const SequenceHeader& b) {
  // "clusters 9, not 8": b's value, then a's.
  auto differ = [](const char* field, auto x, auto y) {
    return std::string(field) + " " + number(y) + ", not " + number(x);
  };
  if (a.vertex_count != b.vertex_count) return differ("vertex count", a.vertex_count, b.vertex_count);
  if (a.face_count != b.face_count) return differ("face count", a.face_count, b.face_count);
  if (a.frames_per_second != b.frames_per_second) return differ("frame rate", a.frames_per_second, b.frames_per_second);
  if (a.gop_length != b.gop_length) return differ("GOP length", a.gop_length, b.gop_length);
  if (a.max_clusters != b.max_clusters) return differ("clusters", a.max_clusters, b.max_clusters);
  if (a.key_frame_qp != b.key_frame_qp) return differ("key-frame qp", a.key_frame_qp, b.key_frame_qp);
  if (a.matrix_step_log2 != b.matrix_step_log2)
    return differ("matrix step log2", a.matrix_step_log2, b.matrix_step_log2);
  if (a.anchor_step != b.anchor_step)
    return differ("anchor step", a.anchor_step, b.anchor_step) + "; encode the pieces with ltmc-enc --frames";
  return {};
}

// KEYF, INTF, INTG and RMOD payloads all start with a frame index as a u32.
void set_frame_index(std::vector<uint8_t>& payload, uint32_t index) {
  for (int i = 0; i < 4; ++i) payload[i] = uint8_t(index >> (8 * i));
}

// What the join carries from one piece to the next, and the joined file's frame chunks.
struct JoinState {
  const DecodeLimits& limits;
  const KeyFrameDecoding& key_frames;
  SequenceHeader first_header;
  std::string first_name;
  std::vector<uint32_t> faces;
  uint32_t connectivity_type = 0;  // the first piece's CONN or CONK
  std::vector<uint8_t> connectivity_payload;
  std::vector<uint32_t> vertex_map;   // the one in force at the end of the chunks so far (empty: unknown)
  ByteWriter frames;                  // the KEYF, RMOD, INTF and INTG chunks, renumbered
  std::vector<SeekEntry> seek_index;  // offsets within `frames`, moved on once the prefix is known
  uint32_t frames_before = 0;         // frames of the pieces already joined
  JoinSummary summary;
  // The first piece's TEXC (format 1.5), kept as it is, and its coordinates per corner, which
  // every other piece must give too (empty: no texture coordinates).
  std::vector<uint8_t> texture_payload;
  std::vector<float> corner_uvs;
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
  if (!next()) return false;
  std::vector<uint8_t> texture_payload;  // TEXC, read once the faces are known
  const bool has_texture_coordinates = chunk.type == kTextureCoordinatesChunk;
  if (has_texture_coordinates) {
    texture_payload = std::move(chunk.payload);
    if (!next()) return false;
  }
  if (chunk.type != kConnectivityChunk && chunk.type != kKeyFrameConnectivityChunk)
    return fail("the second chunk is not the connectivity");
  // With CONK the faces are known at the piece's first key frame; they are compared there.
  const bool faces_from_key_frame = chunk.type == kKeyFrameConnectivityChunk;
  std::vector<uint32_t> faces, point_vertices;
  if (faces_from_key_frame) {
    if (!parse_key_frame_connectivity(chunk.payload, header.vertex_count, header.face_count, point_vertices, message))
      return fail(message);
    if (!s.key_frames.faces) return fail("its faces come from its key frame, which this join cannot decode");
  } else if (!parse_connectivity(chunk.payload, header.vertex_count, header.face_count, faces, message)) {
    return fail(message);
  }
  auto check_faces = [&](std::vector<uint32_t> piece_faces) {
    if (is_first) {
      s.faces = std::move(piece_faces);
      return true;
    }
    return piece_faces == s.faces || fail("not the same mesh as " + s.first_name + ": the faces differ");
  };
  if (is_first) {
    s.first_header = header;
    s.first_name = piece.name;
    s.connectivity_type = chunk.type;
    s.connectivity_payload = std::move(chunk.payload);
  } else {
    std::string difference = header_difference(s.first_header, header);
    if (!difference.empty()) return fail("not the same sequence as " + s.first_name + " (" + difference + ")");
  }
  if (!faces_from_key_frame && !check_faces(std::move(faces))) return false;
  if (uint64_t(s.frames_before) + header.frame_count > s.limits.max_frames)
    return fail("the joined file would have more frames than the limit of " + std::to_string(s.limits.max_frames));

  const SequenceHeader bounds = chunk_bounds(header, s.limits);  // an open-ended piece's count comes with FEND
  uint32_t anchor_count = 0;
  bool split_mode_coefficients = false;  // the latest key frame's flag bit 3, for its RMOD's layout
  bool have_key_frame = false;
  while (true) {
    if (!next()) return false;
    const std::string where = "frame " + std::to_string(frame) + " (" + chunk_name(chunk.type) + " chunk at byte " +
                              std::to_string(chunk.offset) + "): ";
    if (chunk.type == kKeyFrameChunk) {
      KeyFrameChunk key;
      if (!parse(chunk.payload, bounds, s.limits, key, message)) return fail(where + message);
      if (key.frame_index != frame) return fail(where + "frame index out of order");
      if (!have_key_frame && !key.has_vertex_map) return fail(where + "the first key frame has no vertex map");
      if (!have_key_frame && faces_from_key_frame) {
        std::vector<uint32_t> key_faces;
        if (!s.key_frames.faces(key, point_vertices, header.face_count, key_faces, message)) return fail(where + message);
        if (!check_faces(std::move(key_faces))) return false;
      }
      const uint32_t joined_index = s.frames_before + frame;
      // A map by neighbours (1.6) is formed by the codec (it takes the Draco faces); without that,
      // it is kept and the map in force is unknown (empty), so the next map is kept too.
      if (key.has_vertex_map && key.vertex_map_by_neighbours && s.key_frames.vertex_map &&
          !s.key_frames.vertex_map(key, header.face_count, key.vertex_map, message))
        return fail(where + message);
      const bool map_known = !key.vertex_map_by_neighbours || !key.vertex_map.empty();
      if (key.has_vertex_map && map_known && key.vertex_map == s.vertex_map) {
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
  // The texture coordinates, now that the faces are known (CONK's come with the first KEYF).
  std::vector<float> corner_uvs;
  if (has_texture_coordinates && !corner_uvs_of(texture_payload, s.faces, header.vertex_count, corner_uvs, message))
    return fail(message);
  if (is_first) {
    s.texture_payload = std::move(texture_payload);
    s.corner_uvs = std::move(corner_uvs);
  } else if (corner_uvs != s.corner_uvs) {
    return fail("not the same mesh as " + s.first_name + ": " +
                (s.corner_uvs.empty()  ? std::string("it has texture coordinates, which the first has not")
                 : corner_uvs.empty() ? std::string("it has no texture coordinates, which the first has")
                                      : std::string("the texture coordinates differ")));
  }
  s.frames_before += frame;
  return true;
}

}  // namespace

bool join_sequences(const std::vector<JoinPiece>& pieces, std::vector<uint8_t>& out, JoinSummary& summary,
                    std::string& error, const KeyFrameDecoding& key_frames, const DecodeLimits& limits) {
  if (pieces.empty()) return error = "no files to join", false;
  JoinState state{limits, key_frames, {}, {}, {}, 0, {}, {}, {}, {}, 0, {}, {}, {}};
  for (size_t i = 0; i < pieces.size(); ++i)
    if (!append_piece(pieces[i], i == 0, state, error)) return false;

  SequenceHeader header = state.first_header;
  header.frame_count = state.frames_before;
  ByteWriter file;
  write_file_header(file, kWrittenMinorVersion);
  write_chunk(file, kSequenceHeaderChunk, serialize(header));
  if (!state.texture_payload.empty()) write_chunk(file, kTextureCoordinatesChunk, state.texture_payload);
  write_chunk(file, state.connectivity_type, state.connectivity_payload);
  const uint64_t frames_start = file.size();
  file.bytes(state.frames.data());
  for (SeekEntry& entry : state.seek_index) entry.offset += frames_start;
  write_chunk(file, kSeekIndexChunk, serialize_seek_index(state.seek_index));
  write_chunk(file, kFinalChunk, serialize_final(header.frame_count));
  out = file.take();
  summary = state.summary;
  summary.frame_count = header.frame_count;
  return true;
}

}  // namespace ltmc::format
