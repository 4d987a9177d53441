#include "codec/decoder/sequence_decoder.h"

#include <cmath>
#include <limits>

#include "codec/common/key_frame_decoding.h"
#include "codec/decoder/chunk_input.h"
#include "codec/decoder/gop_decoder.h"
#include "codec/decoder/key_frame_index.h"
#include "codec/decoder/key_frame_prefetch.h"
#include "format/connectivity_chunk.h"
#include "format/container.h"
#include "format/intermediate_frame_chunk.h"
#include "format/intermediate_gop_chunk.h"
#include "format/key_frame_chunk.h"
#include "format/residual_modes_chunk.h"
#include "format/segment_chunk.h"
#include "format/texture_coordinates_chunk.h"

namespace ltmc {

struct SequenceDecoder::State {
  State(ByteSource* source, const format::DecodeLimits& l) : limits(l), input(source, l.max_chunk_size) {}

  // Where the decoder is in the file, following §2 and R9: each chunk moves it on. The end and a
  // failure are final (a seek goes back to kKeyFrameDue). In pull mode the file header is read
  // first (ChunkInput), in push mode by the assembler.
  enum class Stage : uint8_t {
    kSequenceHeader,     // SEQH must come
    kConnectivity,       // CONN or CONK must come, or before them TEXC (1.5); also after a SEGM (1.8)
    kFacesFromKeyFrame,  // after CONK: the first KEYF must come at once, and gives the faces
    kKeyFrameDue,        // the faces are known, and a KEYF must come before any INTF
    kModesMayFollow,     // right after a KEYF without residual modes: its RMOD may come (1.3)
    kInGop,              // INTFs of the GOP or its INTG (1.6), the next KEYF, or FEND
    kEnded,              // FEND was read
    kFailed,             // error says why
  };
  Stage stage = Stage::kSequenceHeader;

  format::DecodeLimits limits;
  ChunkInput input;
  // SEQH as read, except that an open-ended file's frame_count (0, since 1.4) is filled in once it
  // is known: when the file is opened, from the FEND that ends a seekable input, or else when FEND
  // arrives.
  format::SequenceHeader header;
  format::SequenceHeader file_header;  // SEQH as read: segment 0's counts, when another's are in force
  // What each chunk is checked against: an unknown frame count taken as the limit's.
  format::SequenceHeader bounds() const { return format::chunk_bounds(header, limits); }
  bool learn_frame_count_from_end(uint64_t resume_at);
  std::vector<uint32_t> faces;
  // TEXC's texture coordinates (format 1.5). The chunk comes before the connectivity, and its
  // corner codes need the faces, so its payload waits in texture_payload until they are known.
  bool has_texture_coordinates = false;
  format::TextureCoordinatesChunk texture_coordinates;
  std::vector<uint8_t> texture_payload;
  bool texture_seen = false;
  uint64_t texture_offset = 0;
  bool read_texture_coordinates_for_faces(const std::vector<uint32_t>& file_faces);
  std::string error;
  uint32_t next_index = 0;
  // The file has CONK: its faces come with the first KEYF, so open() decodes it, and keeps frame 0
  // in pending_frame (empty when there is none) for next_frame().
  bool faces_from_key_frame = false;
  std::vector<uint32_t> point_vertices;  // CONK's, for the first KEYF
  std::vector<float> pending_frame;
  uint64_t frames_start = 0;         // offset of the first chunk after the first CONN or CONK
  // Segments (format 1.8): the one whose mesh is in force, counted from 0. header's vertex and
  // face counts and anchor step are its own (SEGM's).
  uint32_t segment = 0;
  bool segment_key_frame_due = false;  // a SEGM was read, and its first KEYF has not come yet
  // Forgets the mesh in force and everything formed from it, before another segment's.
  void forget_segment();
  Status read_segment_chunk(const format::Chunk& chunk);
  bool load_segment(uint32_t segment_number, uint32_t first_frame);
  KeyFrameIndex key_frame_index;     // for seek(), built on the first one
  // The index built for a look ahead (first_topology_change, list_segments), the reader put back;
  // by a walk over the chunks alone if `walk` is set.
  bool key_frame_index_in_place(bool walk = false);
  bool segments_from_index(std::vector<Segment>& segments);
  std::vector<uint32_t> vertex_map;  // the latest key frame's that carried one
  bool split_mode_coefficients = false;  // the latest key frame's flag bit 3, for its RMOD's layout
  ModeLayout mode_layout;                 // and bits 5 and 6 (1.7), for the order of its modes
  GopDecoder gop;
  // How the GOP being decoded sends its intermediate frames: one INTF each, or (1.6) all in one
  // INTG, whose frames wait in gop_frames until next_frame() takes them. A GOP may not mix them.
  enum class IntermediateChunks : uint8_t { kNoneYet, kOnePerFrame, kOneForGop };
  IntermediateChunks intermediate_chunks = IntermediateChunks::kNoneYet;
  format::IntermediateGopFrames gop_frames;
  format::Chunk gop_frames_chunk;  // the INTG's type and offset, for messages (not its payload)
  std::vector<double> positions;  // the frame being decoded, kept to reuse its memory
  // With two threads or more (pull mode), the next GOP's start is prepared while this one plays.
  // Declared after everything its threads read (the faces), so that it waits for them first.
  // It starts once the GOP's own system is factored (its first intermediate frame), so that the
  // two factorisations do not share the machine when the player waits for the first.
  uint32_t threads = 1;
  bool prefetch_unavailable = false;  // the input's key frames could not be found: do without
  bool prefetch_due = false;          // the GOP's first intermediate frame is still to come
  uint32_t gop_key_frame = 0;         // the frame index of the GOP's key frame
  KeyFramePrefetch prefetch;
  // The residual modes prepared with the GOP's key frame, for its RMOD (null when none).
  std::unique_ptr<PreparedKeyFrame> prepared_modes;
  void prefetch_key_frame_after(uint32_t key_frame);
  void after_intermediate_frame() {
    if (prefetch_due) prefetch_due = false, prefetch_key_frame_after(gop_key_frame);
  }

  format::DecodeErrorKind error_kind = format::DecodeErrorKind::kNone;

  bool fail(const std::string& message, format::DecodeErrorKind kind = format::DecodeErrorKind::kMalformed) {
    if (error.empty()) error = message, error_kind = kind;
    stage = Stage::kFailed;
    return false;
  }
  std::string where(const format::Chunk& chunk) const {
    return "frame " + std::to_string(next_index) + " (" + format::chunk_name(chunk.type) + " chunk at byte " +
           std::to_string(chunk.offset) + "): ";
  }

  ChunkInput::Next next_chunk(format::Chunk& chunk);
  // kFrame: xyz holds a frame; kNeedData: the chunk held no frame, go on; kEnd, kError.
  Status handle_chunk(const format::Chunk& chunk, std::vector<float>& xyz);
  Status read_sequence_header(const format::Chunk& chunk);
  Status read_connectivity(const format::Chunk& chunk);
  Status read_texture_coordinates(const format::Chunk& chunk);
  Status read_final_chunk(const format::Chunk& chunk);
  bool decode_key_frame_chunk(const format::Chunk& chunk, std::vector<float>& xyz);
  bool decode_intermediate_chunk(const format::Chunk& chunk, std::vector<float>& xyz);
  bool read_intermediate_gop_chunk(const format::Chunk& chunk);
  bool decode_next_gop_frame(std::vector<float>& xyz);
  bool decode_residual_modes_chunk(const format::Chunk& chunk);
  bool build_key_frame_index();
};

SequenceDecoder::SequenceDecoder(ByteSource& source, const format::DecodeLimits& limits)
    : state_(std::make_unique<State>(&source, limits)) {}
SequenceDecoder::SequenceDecoder(const format::DecodeLimits& limits)
    : state_(std::make_unique<State>(nullptr, limits)) {}
SequenceDecoder::~SequenceDecoder() = default;

const format::SequenceHeader& SequenceDecoder::header() const { return state_->header; }
void SequenceDecoder::set_threads(uint32_t threads) { state_->threads = threads; }
const std::vector<uint32_t>& SequenceDecoder::faces() const { return state_->faces; }
bool SequenceDecoder::faces_in_key_frame_order() const { return state_->faces_from_key_frame; }
const format::TextureCoordinatesChunk* SequenceDecoder::texture_coordinates() const {
  return state_->has_texture_coordinates ? &state_->texture_coordinates : nullptr;
}
uint32_t SequenceDecoder::frames_decoded() const {
  return state_->next_index - (state_->pending_frame.empty() ? 0 : 1);
}
bool SequenceDecoder::segmented() const { return state_->header.segmented; }
uint32_t SequenceDecoder::segment() const { return state_->segment; }
uint16_t SequenceDecoder::minor_version() const { return state_->input.minor_version(); }
const std::string& SequenceDecoder::error() const { return state_->error; }
format::DecodeErrorKind SequenceDecoder::error_kind() const { return state_->error_kind; }

ChunkInput::Next SequenceDecoder::State::next_chunk(format::Chunk& chunk) {
  const ChunkInput::Next next = input.next(chunk);
  if (next == ChunkInput::Next::kError) fail(input.error(), input.error_kind());
  return next;
}

SequenceDecoder::Status SequenceDecoder::State::read_sequence_header(const format::Chunk& chunk) {
  if (chunk.type != format::kSequenceHeaderChunk) return fail("the first chunk is not the sequence header"), Status::kError;
  std::string message;
  format::DecodeErrorKind kind = format::DecodeErrorKind::kMalformed;
  if (!format::parse(chunk.payload, limits, header, message, &kind)) return fail(message, kind), Status::kError;
  file_header = header;
  if (header.frame_count == 0 && input.reader() &&
      !learn_frame_count_from_end(chunk.offset + format::kChunkOverhead + chunk.payload.size()))
    return Status::kError;
  stage = Stage::kConnectivity;
  return Status::kNeedData;
}

// An open-ended file read from a seekable input: its FEND, if the input ends in a sound one, gives
// the frame count before any frame is decoded (for seeking and for players' timelines); the FEND
// is checked again when the decoder reaches it. An input that cannot seek, or does not end in
// FEND yet, leaves the count unknown (0).
bool SequenceDecoder::State::learn_frame_count_from_end(uint64_t resume_at) {
  uint64_t size = 0;
  uint32_t count = 0;
  if (!input.source()->size(size)) return true;
  if (format::read_final_chunk_at_end(*input.source(), size, count) && count <= limits.max_frames)
    header.frame_count = count;
  return input.reader()->seek(resume_at) || fail("the input cannot seek back", format::DecodeErrorKind::kIo);
}

// TEXC (1.5) comes at most once, between SEQH and the connectivity (R20); it is read once the
// faces are known.
SequenceDecoder::Status SequenceDecoder::State::read_texture_coordinates(const format::Chunk& chunk) {
  if (texture_seen) return fail(where(chunk) + "the chunk appears a second time"), Status::kError;
  texture_seen = true;
  texture_offset = chunk.offset;
  texture_payload = chunk.payload;
  return Status::kNeedData;
}

bool SequenceDecoder::State::read_texture_coordinates_for_faces(const std::vector<uint32_t>& file_faces) {
  if (!texture_seen || has_texture_coordinates) return true;
  std::string message;
  if (!format::parse_texture_coordinates(texture_payload, file_faces, header.vertex_count, texture_coordinates, message))
    return fail("TEXC chunk at byte " + std::to_string(texture_offset) + ": " + message);
  has_texture_coordinates = true;
  texture_payload = {};
  return true;
}

SequenceDecoder::Status SequenceDecoder::State::read_connectivity(const format::Chunk& chunk) {
  std::string message;
  if (chunk.type == format::kTextureCoordinatesChunk) return read_texture_coordinates(chunk);
  if (chunk.type == format::kKeyFrameConnectivityChunk) {
    if (!format::parse_key_frame_connectivity(chunk.payload, header.vertex_count, header.face_count, point_vertices,
                                              message))
      return fail(message), Status::kError;
    faces_from_key_frame = true;
    stage = Stage::kFacesFromKeyFrame;
  } else if (chunk.type == format::kConnectivityChunk) {
    std::vector<uint32_t> parsed;  // faces stays empty until it is whole: header_ready() reads it
    if (!format::parse_connectivity(chunk.payload, header.vertex_count, header.face_count, parsed, message))
      return fail(message), Status::kError;
    if (!read_texture_coordinates_for_faces(parsed)) return Status::kError;
    faces = std::move(parsed);
    stage = Stage::kKeyFrameDue;
  } else {
    return fail(segment == 0 ? "the second chunk is not the connectivity"
                             : where(chunk) + "a segment's chunk is followed by no connectivity"),
           Status::kError;
  }
  if (segment == 0) frames_start = chunk.offset + format::kChunkOverhead + chunk.payload.size();
  return Status::kNeedData;
}

SequenceDecoder::Status SequenceDecoder::State::handle_chunk(const format::Chunk& chunk, std::vector<float>& xyz) {
  switch (stage) {
    case Stage::kSequenceHeader:
      return read_sequence_header(chunk);
    case Stage::kConnectivity:
      return read_connectivity(chunk);
    case Stage::kFacesFromKeyFrame:
      if (chunk.type != format::kKeyFrameChunk)
        return fail(where(chunk) + "the faces come from the first key frame, but the third chunk is not one"),
               Status::kError;
      break;
    case Stage::kModesMayFollow:
      if (chunk.type != format::kResidualModesChunk && format::is_critical(chunk.type))
        stage = Stage::kInGop;  // its RMOD comes next or not at all
      break;
    default:
      break;
  }
  if (chunk.type == format::kResidualModesChunk) return decode_residual_modes_chunk(chunk) ? Status::kNeedData : Status::kError;
  if (chunk.type == format::kKeyFrameChunk || chunk.type == format::kIntermediateFrameChunk ||
      chunk.type == format::kIntermediateGopChunk) {
    bool ok = chunk.type == format::kKeyFrameChunk            ? decode_key_frame_chunk(chunk, xyz)
              : chunk.type == format::kIntermediateFrameChunk ? decode_intermediate_chunk(chunk, xyz)
                                                              : read_intermediate_gop_chunk(chunk) &&
                                                                    decode_next_gop_frame(xyz);
    if (!ok) return Status::kError;
    ++next_index;
    return Status::kFrame;
  }
  if (chunk.type == format::kFinalChunk) return read_final_chunk(chunk);
  if (chunk.type == format::kSegmentChunk) return read_segment_chunk(chunk);
  if (chunk.type == format::kSequenceHeaderChunk || chunk.type == format::kConnectivityChunk ||
      chunk.type == format::kKeyFrameConnectivityChunk)
    return fail(where(chunk) + "the chunk appears a second time"), Status::kError;
  if (chunk.type == format::kTextureCoordinatesChunk)
    return fail(where(chunk) + "texture coordinates after the connectivity (they come before it)"), Status::kError;
  if (format::is_critical(chunk.type))
    return fail("unknown critical chunk " + format::chunk_name(chunk.type) + " at byte " +
                std::to_string(chunk.offset)),
           Status::kError;
  return Status::kNeedData;  // an unknown ancillary chunk: skipped
}

void SequenceDecoder::State::forget_segment() {
  prefetch.drop_all();  // its threads read the faces and the GOP decoder's orders
  prepared_modes.reset();
  gop = GopDecoder();
  gop_frames.clear();
  intermediate_chunks = IntermediateChunks::kNoneYet;
  faces.clear();
  point_vertices.clear();
  faces_from_key_frame = false;
  vertex_map.clear();
  has_texture_coordinates = texture_seen = false;
  texture_coordinates = {};
  texture_payload.clear();
}

// SEGM (1.8, R22): the mesh changes. Everything formed from the one before is forgotten, and the
// segment's TEXC, connectivity and first KEYF come next, as after SEQH.
SequenceDecoder::Status SequenceDecoder::State::read_segment_chunk(const format::Chunk& chunk) {
  if (!header.segmented)
    return fail(where(chunk) + "a segment in a file whose sequence header says its topology does not change"),
           Status::kError;
  if (stage != Stage::kInGop && stage != Stage::kModesMayFollow)
    return fail(where(chunk) + "a segment before the first key frame"), Status::kError;
  if (gop.modes_pending())
    return fail(where(chunk) + "the GOP ends before the frames its residual modes cover"), Status::kError;
  format::SegmentChunk start;
  std::string message;
  format::DecodeErrorKind kind = format::DecodeErrorKind::kMalformed;
  if (!format::parse(chunk.payload, bounds(), limits, start, message, &kind))
    return fail(where(chunk) + message, kind), Status::kError;
  if (start.frame_index != next_index) return fail(where(chunk) + "frame index out of order"), Status::kError;
  forget_segment();
  header = format::segment_header(header, start);
  ++segment;
  segment_key_frame_due = true;
  stage = Stage::kConnectivity;
  return Status::kNeedData;
}

SequenceDecoder::Status SequenceDecoder::State::read_final_chunk(const format::Chunk& chunk) {
  if (segment_key_frame_due) return fail(where(chunk) + "a segment without a key frame"), Status::kError;
  if (gop.modes_pending())
    return fail(where(chunk) + "the GOP ends before the frames its residual modes cover"), Status::kError;
  uint32_t count = 0;
  if (!format::parse_final(chunk.payload, count) || count != next_index || next_index == 0 ||
      (header.frame_count != 0 && count != header.frame_count))
    return fail(where(chunk) + "the final chunk's frame count does not match the frames in the file"), Status::kError;
  header.frame_count = count;
  if (!input.at_end()) return fail("bytes after the final chunk"), Status::kError;
  stage = Stage::kEnded;
  return Status::kEnd;
}

// The key frames from a walk over the chunks: a file without a seek index, or whose index does not
// describe it.
bool SequenceDecoder::State::build_key_frame_index() {
  std::string message;
  format::DecodeErrorKind kind = format::DecodeErrorKind::kMalformed;
  return key_frame_index.walk(*input.reader(), frames_start, message, kind) || fail(message, kind);
}

// From the seek index, or else one walk over the chunks; then the reader goes back where it was, as
// the seek index's reading leaves the source elsewhere. False with the index empty if neither
// describes the file: the damage is met where the decoder reaches it.
bool SequenceDecoder::State::key_frame_index_in_place(bool walk) {
  format::ChunkReader* reader = input.reader();
  uint64_t size = 0;
  if (!reader || !input.source()->size(size)) return false;
  const uint64_t resume_at = reader->offset();
  KeyFrameIndex& index = key_frame_index;
  if (walk) index = KeyFrameIndex{};
  bool found = !index.empty() ||
               (!walk && index.read_seek_index(*input.source(), header.frame_count, frames_start, header.segmented));
  if (!found) {
    std::string message;
    format::DecodeErrorKind kind = format::DecodeErrorKind::kNone;
    found = index.walk(*reader, frames_start, message, kind);
    if (!found) index = KeyFrameIndex{};
  }
  if (!reader->seek(resume_at)) return fail("the input cannot seek back", format::DecodeErrorKind::kIo);
  return found;
}

bool SequenceDecoder::first_topology_change(uint32_t& frame) {
  State& s = *state_;
  if (!s.input.reader() || (!header_ready() && !open()) || !s.header.segmented || !s.key_frame_index_in_place())
    return false;
  KeyFrameIndex& index = s.key_frame_index;
  if (index.segment_count() < 2) return false;
  frame = index[index.segment_first_entry(1)].frame;
  return true;
}

bool SequenceDecoder::list_segments(std::vector<Segment>& segments) {
  State& s = *state_;
  segments.clear();
  if (!header_ready() && !open()) return false;
  if (!s.header.segmented) {
    segments.push_back({0, s.file_header.vertex_count, s.file_header.face_count});
    return true;
  }
  // A seek index whose segments are not where it says: a walk over the chunks instead.
  const bool listed =
      s.key_frame_index_in_place() &&
      (s.segments_from_index(segments) ||
       (s.key_frame_index.from_seek_index() && s.key_frame_index_in_place(true) && s.segments_from_index(segments)));
  return listed || (segments.clear(), false);
}

// The segments the key frame index gives, each one's SEGM read whole (its header first, then its
// CRC and fields checked); false if one is not where the index says. The reader goes back where
// it was.
bool SequenceDecoder::State::segments_from_index(std::vector<Segment>& segments) {
  segments.assign(1, {0, file_header.vertex_count, file_header.face_count});
  KeyFrameIndex& index = key_frame_index;
  format::ChunkReader& reader = *input.reader();
  const uint64_t resume_at = reader.offset();
  format::Chunk chunk;
  format::SegmentChunk start;
  std::string message;
  bool found = true;
  for (uint32_t k = 1; k < index.segment_count() && found; ++k) {
    const uint32_t first_frame = index[index.segment_first_entry(k)].frame;
    found = index.segment_start_is_segment(k, *input.source()) && reader.seek(index.segment_offset(k)) &&
            reader.next(chunk) && format::parse(chunk.payload, bounds(), limits, start, message);
    if (found) segments.push_back({first_frame, start.vertex_count, start.face_count});
  }
  if (!reader.seek(resume_at)) return fail("the input cannot seek back", format::DecodeErrorKind::kIo);
  return found;
}

bool SequenceDecoder::seek(uint32_t frame) {
  State& s = *state_;
  format::ChunkReader* reader = s.input.reader();
  if (!reader) return s.fail("seeking needs a file or memory input", format::DecodeErrorKind::kIo);
  if (s.stage == State::Stage::kFailed || (!header_ready() && !open())) return false;
  if (s.header.frame_count == 0)
    return s.fail("seek: the file is open-ended and does not end in its final chunk yet, so its frame count is unknown",
                  format::DecodeErrorKind::kTruncated);
  if (frame >= s.header.frame_count) return s.fail("seek past the last frame", format::DecodeErrorKind::kLimit);
  KeyFrameIndex& index = s.key_frame_index;
  if (index.empty() &&
      !index.read_seek_index(*s.input.source(), s.header.frame_count, s.frames_start, s.header.segmented) &&
      !s.build_key_frame_index())
    return false;
  size_t k = 0;
  while (k + 1 < index.size() && index[k + 1].frame <= frame) ++k;
  // Key frame k's segment's mesh (1.8), if another's is in force.
  const uint32_t segment = index[k].segment;
  const uint32_t segment_start = index.segment_first_entry(segment);
  if (segment != s.segment || !header_ready()) {
    if (!s.load_segment(segment, index[segment_start].frame)) {
      if (s.stage == State::Stage::kFailed) return false;
      if (!index.from_seek_index())
        return s.fail("no segment starts at byte " + std::to_string(index.segment_offset(segment)));
      // The seek index does not describe this file: walk its chunks instead, and start again.
      if (!s.build_key_frame_index()) return false;
      return seek(frame);
    }
  }
  // The vertex map in force at key frame k comes from the latest key frame up to k that has one.
  format::Chunk chunk;
  size_t with_map = k;
  for (;;) {
    KeyFrameIndex::Entry& entry = index[with_map];
    if (entry.vertex_map != KeyFrameIndex::Entry::Map::kNo) {
      const bool read = index.from_seek_index() ? index.read_key_frame(with_map, *s.input.source(), *reader, chunk)
                                                : reader->seek(entry.offset) && reader->next(chunk);
      if (!read && index.from_seek_index()) {
        // The seek index does not describe this file: walk its chunks instead, and start again.
        if (!s.build_key_frame_index()) return false;
        return seek(frame);
      }
      if (!read)
        return s.fail("cannot read the key frame at byte " + std::to_string(entry.offset), format::DecodeErrorKind::kIo);
      if (entry.vertex_map == KeyFrameIndex::Entry::Map::kYes) break;
    }
    if (with_map == segment_start) return s.fail("the file has no usable first key frame");
    --with_map;
  }
  format::KeyFrameChunk key;
  std::string message;
  format::DecodeErrorKind kind = format::DecodeErrorKind::kMalformed;
  if (!format::parse(chunk.payload, s.bounds(), s.limits, key, message, &kind)) return s.fail(message, kind);
  if (!key_frame_vertex_map(key, s.header.face_count, s.vertex_map, message)) return s.fail(message);
  if (!reader->seek(index[k].offset)) return s.fail("the input cannot seek", format::DecodeErrorKind::kIo);
  s.next_index = index[k].frame;
  s.stage = State::Stage::kKeyFrameDue;
  s.segment_key_frame_due = false;
  s.pending_frame.clear();
  s.gop.leave();  // the GOP left behind need not be complete
  s.prepared_modes.reset();
  s.gop_frames.clear();
  std::vector<float> skipped;
  while (s.next_index < frame)
    if (next_frame(skipped) != Status::kFrame) return s.fail(s.error.empty() ? "seek: the GOP ends early" : s.error);
  return true;
}

// Reads segment `segment_number`'s mesh (its SEQH or SEGM, TEXC, connectivity, and with CONK its
// first KEYF), for a seek into it. False if the chunk there is not that segment's start (a seek
// index that does not describe the file), or with the decoder failed on damage.
bool SequenceDecoder::State::load_segment(uint32_t segment_number, uint32_t first_frame) {
  format::Chunk chunk;
  // A segment's start as the seek index gives it is checked first (the caller then walks).
  if (segment_number > 0 && key_frame_index.from_seek_index() &&
      !key_frame_index.segment_start_is_segment(segment_number, *input.source()))
    return false;
  if (!input.reader()->seek(key_frame_index.segment_offset(segment_number)))
    return fail("the input cannot seek", format::DecodeErrorKind::kIo);
  forget_segment();
  pending_frame.clear();
  const uint32_t frame_count = header.frame_count;  // once known, it stays
  if (segment_number == 0) {  // the file's own start: SEQH again
    stage = Stage::kSequenceHeader;
    segment = 0;
    next_index = 0;
  } else {
    if (next_chunk(chunk) != ChunkInput::Next::kChunk || chunk.type != format::kSegmentChunk) return false;
    stage = Stage::kInGop;
    segment = segment_number - 1;
    next_index = first_frame;
    if (read_segment_chunk(chunk) == Status::kError) return false;
  }
  while (faces.empty())
    if (next_chunk(chunk) != ChunkInput::Next::kChunk || handle_chunk(chunk, pending_frame) == Status::kError)
      return stage == Stage::kFailed || fail("cannot read the start of segment " + std::to_string(segment_number),
                                             format::DecodeErrorKind::kMalformed),
             false;
  header.frame_count = frame_count;
  return true;
}

bool SequenceDecoder::open() {
  State& s = *state_;
  format::Chunk chunk;
  while (!header_ready()) {
    if (s.stage == State::Stage::kFailed) return false;
    switch (s.next_chunk(chunk)) {
      case ChunkInput::Next::kChunk: {
        Status status = s.handle_chunk(chunk, s.pending_frame);
        if (status == Status::kError) return false;
        // kFrame: frame 0, decoded for its faces, is now in pending_frame.
        break;
      }
      case ChunkInput::Next::kNeedData:
        return false;  // push mode: not enough bytes yet (error() stays empty)
      case ChunkInput::Next::kEnd:
        return s.fail(s.stage > State::Stage::kSequenceHeader ? "no connectivity chunk" : "no sequence header",
                      format::DecodeErrorKind::kTruncated);
      case ChunkInput::Next::kError:
        return false;
    }
  }
  return true;
}

void SequenceDecoder::push(const uint8_t* data, size_t size) {
  State& s = *state_;
  if (s.stage == State::Stage::kEnded && size > 0) {
    s.fail("bytes after the final chunk");
    return;
  }
  s.input.assembler().push(data, size);
}

void SequenceDecoder::finish_input() { state_->input.assembler().finish(); }

// The faces are known once CONN, or CONK's first KEYF, is read (and kept if a later chunk fails).
bool SequenceDecoder::header_ready() const { return !state_->faces.empty(); }

SequenceDecoder::Status SequenceDecoder::next_frame(std::vector<float>& xyz) {
  State& s = *state_;
  if (s.stage == State::Stage::kFailed) return Status::kError;
  if (s.stage == State::Stage::kEnded) return Status::kEnd;
  if (!s.pending_frame.empty()) {
    xyz.swap(s.pending_frame);
    s.pending_frame.clear();
    return Status::kFrame;
  }
  if (s.gop_frames.frames_left() > 0) {  // an INTG's frames, one per call
    if (!s.decode_next_gop_frame(xyz)) return Status::kError;
    ++s.next_index;
    return Status::kFrame;
  }
  format::Chunk chunk;
  while (true) {
    switch (s.next_chunk(chunk)) {
      case ChunkInput::Next::kChunk: {
        Status status = s.handle_chunk(chunk, xyz);
        if (status != Status::kNeedData) return status;
        break;
      }
      case ChunkInput::Next::kNeedData:
        return Status::kNeedData;
      case ChunkInput::Next::kEnd:
        s.fail("the stream ends at byte " + std::to_string(s.input.offset()) + ", after " +
                   std::to_string(s.next_index) + " frames, without its final chunk",
               format::DecodeErrorKind::kTruncated);
        return Status::kError;
      case ChunkInput::Next::kError:
        return Status::kError;
    }
  }
}

// Frames leave the decoder as float32; a finite double beyond float's range would become Inf.
static bool to_float(const std::vector<double>& positions, std::vector<float>& xyz) {
  xyz.resize(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    if (!(std::fabs(positions[i]) <= double(std::numeric_limits<float>::max()))) return false;
    xyz[i] = float(positions[i]);
  }
  return true;
}

bool SequenceDecoder::State::decode_key_frame_chunk(const format::Chunk& chunk, std::vector<float>& xyz) {
  if (gop.modes_pending()) return fail(where(chunk) + "the GOP ends before the frames its residual modes cover");
  format::KeyFrameChunk key;
  std::string message;
  format::DecodeErrorKind kind = format::DecodeErrorKind::kMalformed;
  if (!format::parse(chunk.payload, bounds(), limits, key, message, &kind)) return fail(where(chunk) + message, kind);
  if (key.frame_index != next_index) return fail(where(chunk) + "frame index out of order");
  if (segment_key_frame_due && !key.has_vertex_map)
    return fail(where(chunk) + "the first key frame of a segment has no vertex map");
  segment_key_frame_due = false;
  split_mode_coefficients = key.split_mode_coefficients;
  mode_layout = {key.mode_coefficients_depth_first, key.mode_values_by_mode};
  std::vector<double> key_positions;
  // CONK: the first key frame also gives the faces, from the same Draco decode (which also forms
  // a map coded by neighbours).
  const bool gives_faces = stage == Stage::kFacesFromKeyFrame;
  std::unique_ptr<PreparedKeyFrame> prepared = prefetch.take(chunk.offset, chunk.payload);
  prepared_modes.reset();
  if (prepared) {
    vertex_map = std::move(prepared->vertex_map);
    key_positions = std::move(prepared->key_positions);
  } else if (gives_faces) {
    if (key.has_vertex_map && !key.vertex_map_by_neighbours)
      vertex_map = std::move(key.vertex_map);
    else if (!key.has_vertex_map)
      return fail(where(chunk) + "the first key frame has no vertex map");
    std::vector<uint32_t> key_faces;
    if (!decode_key_frame(key.draco_mesh.data(), key.draco_mesh.size(), header.face_count,
                          key.vertex_map_by_neighbours ? &key.vertex_map_code : nullptr, vertex_map,
                          key.loose_positions, key_positions, message, &point_vertices, &key_faces))
      return fail(where(chunk) + message);
    if (!read_texture_coordinates_for_faces(key_faces)) return false;
    faces = std::move(key_faces);
  } else if (!prepare_key_frame(key, header, faces, vertex_map, key_positions, nullptr, message)) {
    return fail(where(chunk) + message);
  }
  if (!gop.start(header, faces, key.frame_index, key_positions, key.skipped_faces, std::move(key.anchors), message,
                 prepared ? &prepared->system : nullptr))
    return fail(where(chunk) + message);
  if (prepared && prepared->modes) prepared_modes = std::move(prepared);  // only its modes are left to take
  prepared.reset();
  const bool modes_in_key_frame = key.modes.mode_count > 0;  // 1.2; from 1.3 an RMOD may come next
  if (modes_in_key_frame && !gop.start_residual_modes(std::move(key.modes), mode_layout, message))
    return fail(where(chunk) + message);
  stage = modes_in_key_frame ? Stage::kInGop : Stage::kModesMayFollow;
  intermediate_chunks = IntermediateChunks::kNoneYet;
  if (!to_float(key_positions, xyz)) return fail(where(chunk) + "a key-frame position leaves the float range");
  gop_key_frame = key.frame_index;
  prefetch_due = threads >= 2;
  return true;
}

// Reads the KEYF after `key_frame` and hands it to the prefetch. The reader goes there and comes
// back: the chunk read is a copy, and the decoder goes on where it was. Any trouble here (no seek
// index and a damaged file, say) only means no prefetch: the decoder meets it in its own time.
void SequenceDecoder::State::prefetch_key_frame_after(uint32_t key_frame) {
  format::ChunkReader* reader = input.reader();
  if (threads < 2 || !reader || prefetch_unavailable || header.frame_count == 0) return;
  // A second GOP's system is held only where twice the decoder's memory stays within the limit.
  const uint64_t memory = format::estimated_decoder_memory(header.vertex_count, header.face_count, header.max_clusters);
  if (memory > limits.max_memory_bytes / 2) return;
  uint64_t input_size = 0;
  if (!input.source()->size(input_size)) {  // a pipe: nothing can be read ahead
    prefetch_unavailable = true;
    return;
  }
  if (!key_frame_index_in_place()) {  // neither the seek index nor a walk describes the file
    prefetch_unavailable = true;
    if (stage == Stage::kFailed) return;
  }
  const uint64_t resume_at = reader->offset();
  KeyFrameIndex& index = key_frame_index;
  size_t k = 0;
  while (k < index.size() && index[k].frame <= key_frame) ++k;
  format::Chunk chunk;
  // A key frame of another segment (1.8) is of another mesh: it is decoded in its own time.
  const bool read = k < index.size() && index[k].segment == segment && !prefetch.started_for(index[k].offset) &&
                    (index.from_seek_index() ? index.read_key_frame(k, *input.source(), *reader, chunk)
                                             : reader->seek(index[k].offset) && reader->next(chunk)) &&
                    chunk.type == format::kKeyFrameChunk;
  GopStartChunks chunks;
  if (read) {
    chunks.key_offset = chunk.offset;
    chunks.key_payload = std::move(chunk.payload);
    // The chunks after it, as far as its first intermediate frame: its RMOD, and its INTF or INTG.
    format::Chunk next;
    bool more = reader->next(next);
    if (more && next.type == format::kResidualModesChunk) {
      chunks.modes_offset = next.offset;
      chunks.modes_payload = std::move(next.payload);
      more = reader->next(next);
    }
    if (more && (next.type == format::kIntermediateFrameChunk || next.type == format::kIntermediateGopChunk)) {
      chunks.first_frame_type = next.type;
      chunks.first_frame_payload = std::move(next.payload);
    }
  }
  if (!reader->seek(resume_at)) {
    fail("the input cannot seek back after reading ahead", format::DecodeErrorKind::kIo);
    return;
  }
  if (read) prefetch.start(std::move(chunks), bounds(), limits, faces, vertex_map, gop);
}

bool SequenceDecoder::State::decode_residual_modes_chunk(const format::Chunk& chunk) {
  if (stage != Stage::kModesMayFollow)
    return fail(where(chunk) + "residual modes that do not follow a key frame without them");
  stage = Stage::kInGop;
  // Prepared with the key frame, from these same bytes: the parse succeeded there as it would here.
  std::unique_ptr<PreparedKeyFrame> prepared = std::move(prepared_modes);
  if (prepared && prepared->modes_offset == chunk.offset && prepared->modes_payload == chunk.payload) {
    if (prepared->modes_frame_index + 1 != next_index)
      return fail(where(chunk) + "not the frame index of its key frame");
    gop.adopt_residual_modes(std::move(*prepared->modes));
    return true;
  }
  prepared.reset();
  format::ResidualModesChunk modes;
  modes.split_coefficients = split_mode_coefficients;
  std::string message;
  format::DecodeErrorKind kind = format::DecodeErrorKind::kMalformed;
  if (!format::parse(chunk.payload, bounds(), limits, modes, message, &kind)) return fail(where(chunk) + message, kind);
  if (modes.frame_index + 1 != next_index) return fail(where(chunk) + "not the frame index of its key frame");
  return gop.start_residual_modes(std::move(modes.modes), mode_layout, message) ||
         fail(where(chunk) + message);
}

bool SequenceDecoder::State::decode_intermediate_chunk(const format::Chunk& chunk, std::vector<float>& xyz) {
  if (stage == Stage::kKeyFrameDue) return fail(where(chunk) + "intermediate frame before any key frame");
  if (intermediate_chunks == IntermediateChunks::kOneForGop)
    return fail(where(chunk) + "an intermediate frame after its GOP's INTG, which holds them all");
  if (gop.modes_used_up())
    return fail(where(chunk) + "more intermediate frames than the key frame's residual modes cover");
  intermediate_chunks = IntermediateChunks::kOnePerFrame;
  format::IntermediateFrameChunk frame;
  std::string message;
  if (!format::parse(chunk.payload, bounds(), gop.anchor_count(), frame, message)) return fail(where(chunk) + message);
  if (frame.frame_index != next_index) return fail(where(chunk) + "frame index out of order");
  if (!gop.decode_intermediate(std::move(frame), positions, message)) return fail(where(chunk) + message);
  if (!to_float(positions, xyz)) return fail(where(chunk) + "the reconstruction leaves the float range");
  after_intermediate_frame();
  return true;
}

// INTG (1.6): checked whole and kept; its frames are decoded one per next_frame().
bool SequenceDecoder::State::read_intermediate_gop_chunk(const format::Chunk& chunk) {
  if (stage == Stage::kKeyFrameDue) return fail(where(chunk) + "intermediate frames before any key frame");
  if (intermediate_chunks != IntermediateChunks::kNoneYet)
    return fail(where(chunk) + "a GOP's INTG after other intermediate frames of it (INTFs or an INTG)");
  intermediate_chunks = IntermediateChunks::kOneForGop;
  std::string message;
  format::DecodeErrorKind kind = format::DecodeErrorKind::kMalformed;
  if (!gop_frames.parse(chunk.payload, bounds(), limits, gop.anchor_count(), message, &kind))
    return fail(where(chunk) + message, kind);
  if (gop_frames.first_frame_index() != next_index) return fail(where(chunk) + "frame index out of order");
  if (gop_frames.frame_count() > gop.mode_frames_left())
    return fail(where(chunk) + "more intermediate frames than the key frame's residual modes cover");
  gop_frames_chunk.type = chunk.type;
  gop_frames_chunk.offset = chunk.offset;
  return true;
}

bool SequenceDecoder::State::decode_next_gop_frame(std::vector<float>& xyz) {
  format::IntermediateFrameChunk frame;
  gop_frames.next(frame);
  std::string message;
  if (!gop.decode_intermediate(std::move(frame), positions, message)) return fail(where(gop_frames_chunk) + message);
  if (!to_float(positions, xyz)) return fail(where(gop_frames_chunk) + "the reconstruction leaves the float range");
  after_intermediate_frame();
  return true;
}

}  // namespace ltmc
