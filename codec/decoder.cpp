#include "codec/decoder.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "bitstream/byte_reader.h"
#include "codec/frame_prediction.h"
#include "codec/key_frame_coding.h"
#include "codec/local_frame.h"
#include "codec/reconstruction.h"
#include "codec/residual_modes.h"
#include "format/chunk_assembler.h"
#include "format/chunk_reader.h"
#include "format/connectivity_chunk.h"
#include "format/container.h"
#include "format/intermediate_frame_chunk.h"
#include "format/key_frame_chunk.h"
#include "format/seek_index_chunk.h"
#include "format/residual_modes_chunk.h"

namespace ltmc {

struct SequenceDecoder::State {
  State(ByteSource* source, const format::DecodeLimits& l)
      : limits(l), source(source), assembler(l.max_chunk_size) {
    if (source) reader = std::make_unique<format::ChunkReader>(*source, l.max_chunk_size);
    stage = source ? Stage::kFileHeader : Stage::kSequenceHeader;
  }

  // Where the decoder is in the file, following §2 and R9: each chunk moves it on. The end and a
  // failure are final (a seek goes back to kKeyFrameDue).
  enum class Stage : uint8_t {
    kFileHeader,         // pull mode: the file header comes first (in push mode the assembler reads it)
    kSequenceHeader,     // SEQH must come
    kConnectivity,       // CONN or CONK must come
    kFacesFromKeyFrame,  // after CONK: the first KEYF must come at once, and gives the faces
    kKeyFrameDue,        // the faces are known, and a KEYF must come before any INTF
    kModesMayFollow,     // right after a KEYF without residual modes: its RMOD may come (1.3)
    kInGop,              // INTFs of the GOP, the next KEYF, or FEND
    kEnded,              // FEND was read
    kFailed,             // error says why
  };
  Stage stage;

  format::DecodeLimits limits;
  ByteSource* source = nullptr;                 // pull mode
  std::unique_ptr<format::ChunkReader> reader;  // pull mode, over source
  format::ChunkAssembler assembler;             // push mode
  // SEQH as read, except that an open-ended file's frame_count (0, since 1.4) is filled in once it
  // is known: when the file is opened, from the FEND that ends a seekable input, or else when FEND
  // arrives.
  format::SequenceHeader header;
  // What each chunk is checked against: an unknown frame count taken as the limit's.
  format::SequenceHeader bounds() const { return format::chunk_bounds(header, limits); }
  bool learn_frame_count_from_end(uint64_t resume_at);
  std::vector<uint32_t> faces;
  std::string error;
  uint32_t next_index = 0;
  // The file has CONK: its faces come with the first KEYF, so open() decodes it, and keeps frame 0
  // in pending_frame (empty when there is none) for next_frame().
  bool faces_from_key_frame = false;
  std::vector<uint32_t> point_vertices;  // CONK's, for the first KEYF
  std::vector<float> pending_frame;
  uint64_t frames_start = 0;  // offset of the first chunk after CONN or CONK
  // Where the key frames are, for seek(): from the seek index (sidx) when the file has a sound
  // one, else from a walk over the chunk headers. Whether a key frame carries a vertex map is
  // known after a walk; from the index, only once its chunk has been read.
  struct KeyFrameEntry {
    uint32_t frame;
    uint64_t offset;
    enum class Map : uint8_t { kUnknown, kYes, kNo } vertex_map;
  };
  std::vector<KeyFrameEntry> key_frame_index;  // built on the first seek
  bool key_frame_index_from_seek_index = false;
  bool build_key_frame_index();
  bool index_from_seek_index();
  // Reads the KEYF of entry `k` into `chunk`; false (no error set) if it is not the KEYF of that
  // frame, which means that the seek index does not describe the file.
  bool read_indexed_key_frame(size_t k, format::Chunk& chunk);

  // The current GOP.
  std::vector<uint32_t> vertex_map;
  std::vector<uint32_t> anchors;
  ReconstructionSystem system;
  std::vector<uint32_t> labels;
  ConstantVelocityTrack matrix_track;  // quantised cluster matrices, 9 per cluster
  ConstantVelocityTrack anchor_track;
  // The GOP's residual modes (format 1.2); mode_count 0 when its KEYF has none.
  uint32_t mode_count = 0;
  uint32_t mode_frames = 0;                // the intermediate frames they cover
  ModeCoefficients mode_coefficients;
  std::vector<double> mode_scratch;
  std::vector<double> scaled_mode_values;  // frame by frame, 3 per mode: value · coefficient step
  uint32_t mode_frame = 0;                 // the next intermediate frame's row in scaled_mode_values
  LowerNeighbours lower_neighbours;        // from the connectivity, built at the first KEYF with modes
  std::vector<double> positions;  // the frame being decoded, kept to reuse its memory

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

  enum class Next { kChunk, kNeedData, kEnd, kError };
  Next next_chunk(format::Chunk& chunk);
  // kFrame: xyz holds a frame; kNeedData: the chunk held no frame, go on; kEnd, kError.
  Status handle_chunk(const format::Chunk& chunk, std::vector<float>& xyz);
  bool no_bytes_after_final_chunk();
  Status read_sequence_header(const format::Chunk& chunk);
  Status read_connectivity(const format::Chunk& chunk);
  bool decode_key_frame_chunk(const format::Chunk& chunk, std::vector<float>& xyz);
  bool decode_intermediate_chunk(const format::Chunk& chunk, std::vector<float>& xyz);
  bool decode_residual_modes_chunk(const format::Chunk& chunk);
  bool start_residual_modes(const format::ResidualModeFields& modes, const format::Chunk& chunk);
};

SequenceDecoder::SequenceDecoder(ByteSource& source, const format::DecodeLimits& limits)
    : state_(std::make_unique<State>(&source, limits)) {}
SequenceDecoder::SequenceDecoder(const format::DecodeLimits& limits)
    : state_(std::make_unique<State>(nullptr, limits)) {}
SequenceDecoder::~SequenceDecoder() = default;

const format::SequenceHeader& SequenceDecoder::header() const { return state_->header; }
const std::vector<uint32_t>& SequenceDecoder::faces() const { return state_->faces; }
bool SequenceDecoder::faces_in_key_frame_order() const { return state_->faces_from_key_frame; }
uint32_t SequenceDecoder::frames_decoded() const {
  return state_->next_index - (state_->pending_frame.empty() ? 0 : 1);
}
uint16_t SequenceDecoder::minor_version() const {
  return state_->reader ? state_->reader->minor_version() : state_->assembler.minor_version();
}
const std::string& SequenceDecoder::error() const { return state_->error; }
format::DecodeErrorKind SequenceDecoder::error_kind() const { return state_->error_kind; }

SequenceDecoder::State::Next SequenceDecoder::State::next_chunk(format::Chunk& chunk) {
  if (reader) {
    if (stage == Stage::kFileHeader) {
      if (!reader->read_file_header()) return fail(reader->error(), reader->error_kind()), Next::kError;
      stage = Stage::kSequenceHeader;
    }
    if (reader->next(chunk)) return Next::kChunk;
    if (!reader->error().empty()) return fail(reader->error(), reader->error_kind()), Next::kError;
    return Next::kEnd;
  }
  switch (assembler.next(chunk)) {
    case format::ChunkAssembler::Result::kChunk:
      return Next::kChunk;
    case format::ChunkAssembler::Result::kNeedMore:
      return Next::kNeedData;
    case format::ChunkAssembler::Result::kEnd:
      return Next::kEnd;
    case format::ChunkAssembler::Result::kError:
      break;
  }
  fail(assembler.error(), assembler.error_kind());
  return Next::kError;
}

bool SequenceDecoder::State::no_bytes_after_final_chunk() {
  if (reader) return reader->at_end();
  return !assembler.has_pending_bytes();
}

SequenceDecoder::Status SequenceDecoder::State::read_sequence_header(const format::Chunk& chunk) {
  if (chunk.type != format::kSequenceHeaderChunk) return fail("the first chunk is not the sequence header"), Status::kError;
  std::string message;
  format::DecodeErrorKind kind = format::DecodeErrorKind::kMalformed;
  if (!format::parse(chunk.payload, limits, header, message, &kind)) return fail(message, kind), Status::kError;
  if (header.frame_count == 0 && reader && !learn_frame_count_from_end(chunk.offset + format::kChunkOverhead + chunk.payload.size()))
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
  if (!source->size(size)) return true;
  if (format::read_final_chunk_at_end(*source, size, count) && count <= limits.max_frames) header.frame_count = count;
  return reader->seek(resume_at) || fail("the input cannot seek back", format::DecodeErrorKind::kIo);
}

SequenceDecoder::Status SequenceDecoder::State::read_connectivity(const format::Chunk& chunk) {
  std::string message;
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
    faces = std::move(parsed);
    stage = Stage::kKeyFrameDue;
  } else {
    return fail("the second chunk is not the connectivity"), Status::kError;
  }
  frames_start = chunk.offset + format::kChunkOverhead + chunk.payload.size();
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
  if (chunk.type == format::kKeyFrameChunk || chunk.type == format::kIntermediateFrameChunk) {
    bool ok = chunk.type == format::kKeyFrameChunk ? decode_key_frame_chunk(chunk, xyz)
                                                   : decode_intermediate_chunk(chunk, xyz);
    if (!ok) return Status::kError;
    ++next_index;
    return Status::kFrame;
  }
  if (chunk.type == format::kFinalChunk) {
    if (mode_frame < mode_frames)
      return fail(where(chunk) + "the GOP ends before the frames its residual modes cover"), Status::kError;
    uint32_t count = 0;
    if (!format::parse_final(chunk.payload, count) || count != next_index || next_index == 0 ||
        (header.frame_count != 0 && count != header.frame_count))
      return fail(where(chunk) + "the final chunk's frame count does not match the frames in the file"), Status::kError;
    header.frame_count = count;
    if (!no_bytes_after_final_chunk()) return fail("bytes after the final chunk"), Status::kError;
    stage = Stage::kEnded;
    return Status::kEnd;
  }
  if (chunk.type == format::kSequenceHeaderChunk || chunk.type == format::kConnectivityChunk ||
      chunk.type == format::kKeyFrameConnectivityChunk)
    return fail(where(chunk) + "the chunk appears a second time"), Status::kError;
  if (format::is_critical(chunk.type))
    return fail("unknown critical chunk " + format::chunk_name(chunk.type) + " at byte " +
                std::to_string(chunk.offset)),
           Status::kError;
  return Status::kNeedData;  // an unknown ancillary chunk: skipped
}

// Takes the key frames from the seek index, if the file ends in a sound one: no walk over the
// chunks is needed then.
bool SequenceDecoder::State::index_from_seek_index() {
  uint64_t size = 0;
  std::vector<format::SeekEntry> entries;
  if (!source->size(size) || !format::find_seek_index(*source, size, header.frame_count, frames_start, entries))
    return false;
  key_frame_index.clear();
  for (const format::SeekEntry& e : entries)
    key_frame_index.push_back({e.frame_index, e.offset, KeyFrameEntry::Map::kUnknown});
  key_frame_index_from_seek_index = true;
  return true;
}

// Walks the chunks after CONN once, noting each key frame's offset. It needs no seek index, so
// it also works on files written without one (or with a damaged one).
bool SequenceDecoder::State::build_key_frame_index() {
  key_frame_index.clear();
  key_frame_index_from_seek_index = false;
  if (!reader->seek(frames_start)) return fail("the input cannot seek", format::DecodeErrorKind::kIo);
  format::Chunk chunk;
  while (reader->next(chunk)) {
    if (chunk.type == format::kFinalChunk) break;
    if (chunk.type != format::kKeyFrameChunk) continue;
    if (chunk.payload.size() < 5)
      return fail("key frame chunk at byte " + std::to_string(chunk.offset) + " is too short");
    ByteReader fields(chunk.payload.data(), chunk.payload.size());
    const uint32_t frame = fields.u32();
    const bool has_map = (fields.u8() & 1) != 0;
    if (!key_frame_index.empty() && frame <= key_frame_index.back().frame)
      return fail("key frames out of order at byte " + std::to_string(chunk.offset));
    key_frame_index.push_back(
        {frame, chunk.offset, has_map ? KeyFrameEntry::Map::kYes : KeyFrameEntry::Map::kNo});
  }
  if (!reader->error().empty()) return fail(reader->error(), reader->error_kind());
  if (key_frame_index.empty() || key_frame_index[0].frame != 0 ||
      key_frame_index[0].vertex_map != KeyFrameEntry::Map::kYes)
    return fail("the file has no usable first key frame");
  return true;
}

bool SequenceDecoder::State::read_indexed_key_frame(size_t k, format::Chunk& chunk) {
  KeyFrameEntry& entry = key_frame_index[k];
  // The chunk's header first: a stale or hostile index must not make the reader allocate for a
  // length that is not a KEYF's.
  uint8_t head[8];
  uint64_t size = 0;
  if (!source->size(size) || entry.offset + sizeof head > size || !source->seek(entry.offset) ||
      source->read(head, sizeof head) != sizeof head)
    return false;
  ByteReader fields(head, sizeof head);
  const uint32_t type = fields.u32(), length = fields.u32();
  if (type != format::kKeyFrameChunk || length < 5 || size - entry.offset < format::kChunkOverhead ||
      length > size - entry.offset - format::kChunkOverhead)
    return false;
  if (!reader->seek(entry.offset) || !reader->next(chunk)) return false;
  ByteReader payload(chunk.payload.data(), chunk.payload.size());
  if (payload.u32() != entry.frame) return false;
  entry.vertex_map = (payload.u8() & 1) ? KeyFrameEntry::Map::kYes : KeyFrameEntry::Map::kNo;
  return true;
}

bool SequenceDecoder::seek(uint32_t frame) {
  State& s = *state_;
  if (!s.reader) return s.fail("seeking needs a file or memory input", format::DecodeErrorKind::kIo);
  if (s.stage == State::Stage::kFailed || (!header_ready() && !open())) return false;
  if (s.header.frame_count == 0)
    return s.fail("seek: the file is open-ended and does not end in its final chunk yet, so its frame count is unknown",
                  format::DecodeErrorKind::kTruncated);
  if (frame >= s.header.frame_count) return s.fail("seek past the last frame", format::DecodeErrorKind::kLimit);
  if (s.key_frame_index.empty() && !s.index_from_seek_index() && !s.build_key_frame_index()) return false;
  size_t k = 0;
  while (k + 1 < s.key_frame_index.size() && s.key_frame_index[k + 1].frame <= frame) ++k;
  // The vertex map in force at key frame k comes from the latest key frame up to k that has one.
  format::Chunk chunk;
  size_t with_map = k;
  for (;;) {
    State::KeyFrameEntry& entry = s.key_frame_index[with_map];
    if (entry.vertex_map != State::KeyFrameEntry::Map::kNo) {
      const bool read = s.key_frame_index_from_seek_index ? s.read_indexed_key_frame(with_map, chunk)
                                                          : s.reader->seek(entry.offset) && s.reader->next(chunk);
      if (!read && s.key_frame_index_from_seek_index) {
        // The seek index does not describe this file: walk its chunks instead, and start again.
        if (!s.build_key_frame_index()) return false;
        return seek(frame);
      }
      if (!read)
        return s.fail("cannot read the key frame at byte " + std::to_string(entry.offset), format::DecodeErrorKind::kIo);
      if (entry.vertex_map == State::KeyFrameEntry::Map::kYes) break;
    }
    if (with_map == 0) return s.fail("the file has no usable first key frame");
    --with_map;
  }
  format::KeyFrameChunk key;
  std::string message;
  format::DecodeErrorKind kind = format::DecodeErrorKind::kMalformed;
  if (!format::parse(chunk.payload, s.bounds(), s.limits, key, message, &kind)) return s.fail(message, kind);
  s.vertex_map = std::move(key.vertex_map);
  if (!s.reader->seek(s.key_frame_index[k].offset))
    return s.fail("the input cannot seek", format::DecodeErrorKind::kIo);
  s.next_index = s.key_frame_index[k].frame;
  s.stage = State::Stage::kKeyFrameDue;
  s.pending_frame.clear();
  s.mode_frames = s.mode_frame = 0;  // the GOP left behind need not be complete
  std::vector<float> skipped;
  while (s.next_index < frame)
    if (next_frame(skipped) != Status::kFrame) return s.fail(s.error.empty() ? "seek: the GOP ends early" : s.error);
  return true;
}

bool SequenceDecoder::open() {
  State& s = *state_;
  format::Chunk chunk;
  while (!header_ready()) {
    if (s.stage == State::Stage::kFailed) return false;
    switch (s.next_chunk(chunk)) {
      case State::Next::kChunk: {
        Status status = s.handle_chunk(chunk, s.pending_frame);
        if (status == Status::kError) return false;
        // kFrame: frame 0, decoded for its faces, is now in pending_frame.
        break;
      }
      case State::Next::kNeedData:
        return false;  // push mode: not enough bytes yet (error() stays empty)
      case State::Next::kEnd:
        return s.fail(s.stage > State::Stage::kSequenceHeader ? "no connectivity chunk" : "no sequence header",
                      format::DecodeErrorKind::kTruncated);
      case State::Next::kError:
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
  s.assembler.push(data, size);
}

void SequenceDecoder::finish_input() { state_->assembler.finish(); }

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
  format::Chunk chunk;
  while (true) {
    switch (s.next_chunk(chunk)) {
      case State::Next::kChunk: {
        Status status = s.handle_chunk(chunk, xyz);
        if (status != Status::kNeedData) return status;
        break;
      }
      case State::Next::kNeedData:
        return Status::kNeedData;
      case State::Next::kEnd:
        s.fail("the stream ends at byte " + std::to_string(s.reader ? s.reader->offset() : s.assembler.offset()) +
                   ", after " + std::to_string(s.next_index) + " frames, without its final chunk",
               format::DecodeErrorKind::kTruncated);
        return Status::kError;
      case State::Next::kError:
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
  if (mode_frame < mode_frames) return fail(where(chunk) + "the GOP ends before the frames its residual modes cover");
  format::KeyFrameChunk key;
  std::string message;
  format::DecodeErrorKind kind = format::DecodeErrorKind::kMalformed;
  if (!format::parse(chunk.payload, bounds(), limits, key, message, &kind)) return fail(where(chunk) + message, kind);
  if (key.frame_index != next_index) return fail(where(chunk) + "frame index out of order");
  if (key.has_vertex_map)
    vertex_map = std::move(key.vertex_map);
  else if (vertex_map.empty())
    return fail(where(chunk) + "the first key frame has no vertex map");
  std::vector<double> positions;
  // CONK: the first key frame also gives the faces, from the same Draco decode.
  const bool gives_faces = stage == Stage::kFacesFromKeyFrame;
  std::vector<uint32_t> key_faces;
  if (!decode_key_frame(key.draco_mesh.data(), key.draco_mesh.size(), header.face_count, vertex_map,
                        key.loose_positions, positions, message, &point_vertices, gives_faces ? &key_faces : nullptr))
    return fail(where(chunk) + message);
  if (gives_faces) faces = std::move(key_faces);
  std::vector<uint8_t> face_used(header.face_count, 1);
  for (uint32_t j : key.skipped_faces) face_used[j] = 0;
  anchors = std::move(key.anchors);
  if (!system.build(positions, faces, face_used, anchors)) return fail(where(chunk) + system.error());
  labels.assign(header.face_count, 0);
  matrix_track = {};
  std::vector<int64_t> anchor_q;
  if (!quantise_anchor_positions(positions, anchors, header.anchor_step, anchor_q))
    return fail(where(chunk) + "an anchor lies out of range for the anchor step");
  anchor_track.start(std::move(anchor_q));
  mode_count = mode_frames = mode_frame = 0;
  if (key.modes.mode_count > 0 && !start_residual_modes(key.modes, chunk)) return false;
  stage = key.modes.mode_count == 0 ? Stage::kModesMayFollow : Stage::kInGop;  // 1.3: RMOD may come next
  if (!to_float(positions, xyz)) return fail(where(chunk) + "a key-frame position leaves the float range");
  return true;
}

// The GOP's residual modes, from its KEYF (1.2) or the RMOD after it (1.3).
bool SequenceDecoder::State::start_residual_modes(const format::ResidualModeFields& modes, const format::Chunk& chunk) {
  mode_count = modes.mode_count;
  mode_frames = modes.mode_frames;
  mode_frame = 0;
  if (lower_neighbours.start.empty()) lower_neighbours = LowerNeighbours::of(faces, header.vertex_count);
  std::vector<int64_t> coefficients;
  if (!reconstruct_coefficients(modes.coefficient_residuals, mode_count, lower_neighbours, coefficients))
    return fail(where(chunk) + "a mode coefficient leaves the quantised range");
  mode_coefficients.assign(coefficients, mode_count);
  std::vector<int64_t> values;
  if (!reconstruct_mode_values(modes.mode_value_residuals, mode_count, values))
    return fail(where(chunk) + "a mode value leaves the quantised range");
  const double scale = std::ldexp(header.anchor_step, modes.coefficient_step_shift - modes.mode_step_log2);
  scaled_mode_values.resize(values.size());
  for (size_t i = 0; i < values.size(); ++i) scaled_mode_values[i] = double(values[i]) * scale;
  return true;
}

bool SequenceDecoder::State::decode_residual_modes_chunk(const format::Chunk& chunk) {
  if (stage != Stage::kModesMayFollow)
    return fail(where(chunk) + "residual modes that do not follow a key frame without them");
  stage = Stage::kInGop;
  format::ResidualModesChunk modes;
  std::string message;
  format::DecodeErrorKind kind = format::DecodeErrorKind::kMalformed;
  if (!format::parse(chunk.payload, bounds(), limits, modes, message, &kind)) return fail(where(chunk) + message, kind);
  if (modes.frame_index + 1 != next_index) return fail(where(chunk) + "not the frame index of its key frame");
  return start_residual_modes(modes.modes, chunk);
}

bool SequenceDecoder::State::decode_intermediate_chunk(const format::Chunk& chunk, std::vector<float>& xyz) {
  if (stage == Stage::kKeyFrameDue) return fail(where(chunk) + "intermediate frame before any key frame");
  if (mode_count > 0 && mode_frame == mode_frames)
    return fail(where(chunk) + "more intermediate frames than the key frame's residual modes cover");
  format::IntermediateFrameChunk frame;
  std::string message;
  if (!format::parse(chunk.payload, bounds(), uint32_t(anchors.size()), frame, message))
    return fail(where(chunk) + message);
  if (frame.frame_index != next_index) return fail(where(chunk) + "frame index out of order");
  const uint32_t k = frame.cluster_count;
  for (size_t i = 0; i < frame.changed_faces.size(); ++i) labels[frame.changed_faces[i]] = frame.new_labels[i];
  for (uint32_t label : labels)
    if (label >= k) return fail(where(chunk) + "a face keeps a label past this frame's cluster count");
  if (matrix_track.previous.size() != size_t(k) * 9) matrix_track.start(quantised_identity(k, header.matrix_step_log2));
  std::vector<int64_t> matrices(size_t(k) * 9);
  std::vector<Eigen::Matrix3d> clusters(k);
  for (uint32_t c = 0; c < k; ++c) {
    for (int i = 0; i < 9; ++i)
      if (!matrix_track.reconstruct(9 * c + i, frame.matrix_residuals[9 * c + i], matrices[9 * c + i]))
        return fail(where(chunk) + "a cluster matrix leaves the quantised range");
    clusters[c] = dequantise_matrix(&matrices[9 * c], header.matrix_step_log2);
  }
  matrix_track.push(std::move(matrices));
  std::vector<int64_t> anchor_q(frame.anchor_residuals.size());
  std::vector<double> anchor_positions(anchor_q.size());
  for (size_t i = 0; i < anchor_q.size(); ++i) {
    if (!anchor_track.reconstruct(i, frame.anchor_residuals[i], anchor_q[i]))
      return fail(where(chunk) + "an anchor leaves the quantised range");
    anchor_positions[i] = double(anchor_q[i]) * header.anchor_step;
    if (!std::isfinite(anchor_positions[i])) return fail(where(chunk) + "an anchor position is not finite");
  }
  anchor_track.push(std::move(anchor_q));
  if (!system.solve(labels, clusters, anchor_positions, positions)) return fail(where(chunk) + system.error());
  if (mode_count > 0) {
    mode_coefficients.add_to(&scaled_mode_values[size_t(mode_frame) * mode_count * 3], positions, mode_scratch);
    ++mode_frame;
  }
  if (!to_float(positions, xyz)) return fail(where(chunk) + "the reconstruction leaves the float range");
  return true;
}

}  // namespace ltmc
