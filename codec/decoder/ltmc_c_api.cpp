// The C API (include/ltmc/ltmc.h) over SequenceDecoder. No exception crosses it: each function
// turns failures into a status.
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <string>

#include "bitstream/byte_source.h"
#include "codec/decoder/sequence_decoder.h"
#include "codec/decoder/vertex_normals.h"
#include "format/container.h"
#include "ltmc/ltmc.h"

struct ltmc_decoder {
  std::FILE* file = nullptr;
  std::unique_ptr<ltmc::ByteSource> source;
  std::unique_ptr<ltmc::SequenceDecoder> decoder;
  std::vector<float> frame;
  std::string message;
  int sticky_status = LTMC_OK;
  bool push_mode = false;
  uint32_t threads = 0;  // ltmc_settings.threads
  // Segments (format 1.8). A frame is handed out only if it is of the announced segment, the one
  // whose mesh the player was last told of: 0 at open, then each that LTMC_NEW_TOPOLOGY announced.
  bool accept_topology_changes = false;
  uint32_t announced_segment = 0;
  bool frame_held = false;  // `frame` is the announced segment's first frame, decoded before the announcement
  // The file's segments, listed at open (pull mode) or once the header is in (push mode); empty
  // when they cannot be known.
  bool segments_listed = false;
  std::vector<ltmc::SequenceDecoder::Segment> segments;

  ~ltmc_decoder() {
    decoder.reset();
    if (file) std::fclose(file);
  }
};

namespace {

using ltmc::format::DecodeErrorKind;

// Settings as the header promises them: 0 takes the default, reserved bytes must be zero, and no
// limit may pass its LTMC_MAX_*_LIMIT. An empty message means the settings are good.
std::string limits_from(const ltmc_settings* settings, ltmc::format::DecodeLimits& limits, uint32_t& threads,
                        bool& accept_topology_changes) {
  limits = {};
  threads = 0;
  accept_topology_changes = false;
  if (!settings) return {};
  for (uint8_t byte : settings->reserved)
    if (byte != 0) return "settings: a reserved byte is not zero";
  if (settings->max_vertices > LTMC_MAX_VERTICES_LIMIT)
    return "settings: max_vertices " + std::to_string(settings->max_vertices) + " is over the largest, " +
           std::to_string(LTMC_MAX_VERTICES_LIMIT);
  if (settings->max_faces > LTMC_MAX_FACES_LIMIT)
    return "settings: max_faces " + std::to_string(settings->max_faces) + " is over the largest, " +
           std::to_string(LTMC_MAX_FACES_LIMIT);
  if (settings->max_memory_bytes) limits.max_memory_bytes = settings->max_memory_bytes;
  if (settings->max_vertices) limits.max_vertices = settings->max_vertices;
  if (settings->max_faces) limits.max_faces = settings->max_faces;
  if (settings->max_frames) limits.max_frames = settings->max_frames;
  if (settings->threads > LTMC_MAX_THREADS)
    return "settings: threads " + std::to_string(settings->threads) + " is over the largest, " +
           std::to_string(LTMC_MAX_THREADS);
  threads = settings->threads;
  if (settings->accept_topology_changes > 1)
    return "settings: accept_topology_changes " + std::to_string(settings->accept_topology_changes) +
           " is neither 0 nor 1";
  accept_topology_changes = settings->accept_topology_changes == 1;
  return {};
}

int status_of(DecodeErrorKind kind) {
  switch (kind) {
    case DecodeErrorKind::kNone:
      return LTMC_OK;
    case DecodeErrorKind::kNotLtmc:
      return LTMC_ERROR_NOT_LTMC;
    case DecodeErrorKind::kUnsupportedVersion:
      return LTMC_ERROR_VERSION;
    case DecodeErrorKind::kTruncated:
      return LTMC_ERROR_TRUNCATED;
    case DecodeErrorKind::kDamaged:
      return LTMC_ERROR_DAMAGED;
    case DecodeErrorKind::kLimit:
      return LTMC_ERROR_LIMIT;
    case DecodeErrorKind::kMalformed:
      return LTMC_ERROR_MALFORMED;
    case DecodeErrorKind::kIo:
      return LTMC_ERROR_IO;
  }
  return LTMC_ERROR_MALFORMED;
}

// Records the decoder's error as the handle's sticky status.
int fail_from_decoder(ltmc_decoder* d) {
  d->message = d->decoder->error();
  d->sticky_status = status_of(d->decoder->error_kind());
  if (d->sticky_status == LTMC_OK) d->sticky_status = LTMC_ERROR_MALFORMED;
  return d->sticky_status;
}

// Runs `body`, mapping exceptions (allocation failure is the only one expected) to a status.
template <typename Body>
int guarded(ltmc_decoder* d, Body body) {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    if (d) d->message = "out of memory", d->sticky_status = LTMC_ERROR_OUT_OF_MEMORY;
    return LTMC_ERROR_OUT_OF_MEMORY;
  } catch (...) {
    if (d) d->message = "internal error", d->sticky_status = LTMC_ERROR_MALFORMED;
    return LTMC_ERROR_MALFORMED;
  }
}

// Marks d failed with `status` and `message`: every later call returns the status.
int fail_with(ltmc_decoder* d, int status, std::string message) {
  d->message = std::move(message);
  d->sticky_status = status;
  return status;
}

// Hands d out, failed or not (the header's open contract), with the status of its open.
int hand_out(std::unique_ptr<ltmc_decoder>& d, int status, ltmc_decoder** out) {
  *out = d.release();
  return status;
}

const char* const kOneTopology = "; this player takes one topology (set ltmc_settings.accept_topology_changes)";

// The file's segments, listed once the header is in (read at open in pull mode, so that a seekable
// input's list costs no time while the frames play).
const std::vector<ltmc::SequenceDecoder::Segment>& listed_segments(ltmc_decoder* d) {
  if (!d->segments_listed) {
    d->segments_listed = true;
    d->decoder->list_segments(d->segments);
  }
  return d->segments;
}

// A player that takes one topology is refused, at open, a file whose topology is known to change.
int finish_open(std::unique_ptr<ltmc_decoder>& d, ltmc_decoder** out) {
  d->decoder->set_threads(d->threads);
  if (!d->decoder->open()) return hand_out(d, fail_from_decoder(d.get()), out);
  uint32_t change = 0;
  if (!d->accept_topology_changes && d->decoder->first_topology_change(change))
    return hand_out(d,
                    fail_with(d.get(), LTMC_ERROR_TOPOLOGY_CHANGES,
                              "the file's topology changes at frame " + std::to_string(change) + kOneTopology),
                    out);
  listed_segments(d.get());
  if (!d->decoder->error().empty()) return hand_out(d, fail_from_decoder(d.get()), out);  // could not seek back
  return hand_out(d, LTMC_OK, out);
}

// Creates the handle with checked settings; false (with d failed) when they are refused.
bool start_handle(const ltmc_settings* settings, std::unique_ptr<ltmc_decoder>& d, ltmc::format::DecodeLimits& limits) {
  d = std::make_unique<ltmc_decoder>();
  std::string problem = limits_from(settings, limits, d->threads, d->accept_topology_changes);
  if (problem.empty()) return true;
  fail_with(d.get(), LTMC_ERROR_INVALID_ARGUMENT, problem);
  return false;
}

// A caller's buffer too small for what it asked: refused, with a message, and the decoder usable.
int too_small(ltmc_decoder* d, const char* call, size_t needed, size_t capacity) {
  d->message = std::string(call) + ": the buffer holds " + std::to_string(capacity) + " elements, " +
               std::to_string(needed) + " are needed";
  return LTMC_ERROR_INVALID_ARGUMENT;
}

// Push mode: reads the header if its bytes are in, else LTMC_NEED_DATA.
int ensure_header(ltmc_decoder* d) {
  if (d->sticky_status < 0) return d->sticky_status;
  if (d->decoder->header_ready()) return LTMC_OK;
  if (d->decoder->open()) return LTMC_OK;
  if (!d->decoder->error().empty()) return fail_from_decoder(d);
  return LTMC_NEED_DATA;
}

// The mesh in force, for get_info, get_faces and get_uvs: LTMC_OK once it is known. In push mode
// a segment's start that next_frame has begun to read is not yet announced: the mesh of the frames
// before it is gone, and the new one is given once next_frame has announced it.
int ensure_mesh(ltmc_decoder* d) {
  const int status = ensure_header(d);
  if (status != LTMC_OK) return status;
  return d->push_mode && d->decoder->segment() != d->announced_segment ? LTMC_NEED_DATA : LTMC_OK;
}

// The frame about to be returned is of another segment than the announced one: announced (and,
// when it is decoded already, held for the next call), or refused to a player of one topology.
int announce_segment(ltmc_decoder* d, bool frame_decoded, const std::string& frame_is) {
  if (!d->accept_topology_changes) return fail_with(d, LTMC_ERROR_TOPOLOGY_CHANGES, frame_is + kOneTopology);
  d->announced_segment = d->decoder->segment();
  d->frame_held = frame_decoded;
  return LTMC_NEW_TOPOLOGY;
}

}  // namespace

extern "C" {

void ltmc_default_settings(ltmc_settings* settings) {
  if (!settings) return;
  std::memset(settings, 0, sizeof *settings);
  ltmc::format::DecodeLimits limits;
  settings->max_memory_bytes = limits.max_memory_bytes;
  settings->max_vertices = limits.max_vertices;
  settings->max_faces = limits.max_faces;
  settings->max_frames = limits.max_frames;
}

uint32_t ltmc_version(void) {
  return uint32_t(LTMC_VERSION_MAJOR) << 16 | uint32_t(LTMC_VERSION_MINOR) << 8 | uint32_t(LTMC_VERSION_PATCH);
}

int ltmc_decoder_open_file_with(const char* path, const ltmc_settings* settings, ltmc_decoder** out) {
  if (!out) return LTMC_ERROR_INVALID_ARGUMENT;
  *out = nullptr;
  return guarded(nullptr, [&] {
    std::unique_ptr<ltmc_decoder> d;
    ltmc::format::DecodeLimits limits;
    if (!start_handle(settings, d, limits)) return hand_out(d, d->sticky_status, out);
    if (!path) return hand_out(d, fail_with(d.get(), LTMC_ERROR_INVALID_ARGUMENT, "the path is NULL"), out);
    d->file = std::fopen(path, "rb");
    if (!d->file)
      return hand_out(d, fail_with(d.get(), LTMC_ERROR_IO, std::string(path) + ": cannot open"), out);
    d->source = std::make_unique<ltmc::StdioSource>(d->file);
    d->decoder = std::make_unique<ltmc::SequenceDecoder>(*d->source, limits);
    return finish_open(d, out);
  });
}

int ltmc_decoder_open_file(const char* path, ltmc_decoder** out) {
  return ltmc_decoder_open_file_with(path, nullptr, out);
}

int ltmc_decoder_open_memory_with(const void* data, size_t size, const ltmc_settings* settings, ltmc_decoder** out) {
  if (!out) return LTMC_ERROR_INVALID_ARGUMENT;
  *out = nullptr;
  return guarded(nullptr, [&] {
    std::unique_ptr<ltmc_decoder> d;
    ltmc::format::DecodeLimits limits;
    if (!start_handle(settings, d, limits)) return hand_out(d, d->sticky_status, out);
    if (!data && size > 0)
      return hand_out(d, fail_with(d.get(), LTMC_ERROR_INVALID_ARGUMENT, "the data is NULL"), out);
    d->source = std::make_unique<ltmc::MemorySource>(static_cast<const uint8_t*>(data), size);
    d->decoder = std::make_unique<ltmc::SequenceDecoder>(*d->source, limits);
    return finish_open(d, out);
  });
}

int ltmc_decoder_open_memory(const void* data, size_t size, ltmc_decoder** out) {
  return ltmc_decoder_open_memory_with(data, size, nullptr, out);
}

int ltmc_decoder_open_push(const ltmc_settings* settings, ltmc_decoder** out) {
  if (!out) return LTMC_ERROR_INVALID_ARGUMENT;
  *out = nullptr;
  return guarded(nullptr, [&] {
    std::unique_ptr<ltmc_decoder> d;
    ltmc::format::DecodeLimits limits;
    if (!start_handle(settings, d, limits)) return hand_out(d, d->sticky_status, out);
    d->push_mode = true;
    d->decoder = std::make_unique<ltmc::SequenceDecoder>(limits);
    return hand_out(d, LTMC_OK, out);
  });
}

int ltmc_decoder_push(ltmc_decoder* d, const void* data, size_t size) {
  if (!d || (!data && size > 0)) return LTMC_ERROR_INVALID_ARGUMENT;
  if (d->sticky_status < 0) return d->sticky_status;
  if (!d->push_mode) return LTMC_ERROR_STATE;
  return guarded(d, [&] {
    d->decoder->push(static_cast<const uint8_t*>(data), size);
    return LTMC_OK;
  });
}

int ltmc_decoder_push_end(ltmc_decoder* d) {
  if (!d) return LTMC_ERROR_INVALID_ARGUMENT;
  if (d->sticky_status < 0) return d->sticky_status;
  if (!d->push_mode) return LTMC_ERROR_STATE;
  d->decoder->finish_input();
  return LTMC_OK;
}

int ltmc_decoder_get_info(ltmc_decoder* d, ltmc_info* info) {
  if (!d || !info) return LTMC_ERROR_INVALID_ARGUMENT;
  return guarded(d, [&] {
    int status = ensure_mesh(d);
    if (status != LTMC_OK) return status;
    const auto& h = d->decoder->header();
    std::memset(info, 0, sizeof *info);
    info->vertex_count = h.vertex_count;
    info->face_count = h.face_count;
    info->frame_count = h.frame_count;
    info->fps = h.frames_per_second;
    info->gop_length = h.gop_length;
    info->version_major = ltmc::format::kVersionMajor;
    info->version_minor = d->decoder->minor_version();
    info->face_order = d->decoder->faces_in_key_frame_order() ? LTMC_FACE_ORDER_KEY_FRAME : LTMC_FACE_ORDER_INPUT;
    const ltmc::format::TextureCoordinatesChunk* uvs = d->decoder->texture_coordinates();
    info->uv_count = uvs ? uvs->entry_count() : 0;
    info->segment = d->decoder->segment();
    info->segment_count = uint32_t(listed_segments(d).size());
    info->segmented = h.segmented ? 1 : 0;
    return LTMC_OK;
  });
}

int ltmc_decoder_get_segment(ltmc_decoder* d, uint32_t segment, ltmc_segment* out) {
  if (!d || !out) return LTMC_ERROR_INVALID_ARGUMENT;
  return guarded(d, [&] {
    const int status = ensure_header(d);
    if (status != LTMC_OK) return status;
    const auto& segments = listed_segments(d);
    if (segment >= segments.size()) {
      d->message = "get_segment: segment " + std::to_string(segment) + " is not below the segment count, " +
                   std::to_string(segments.size());
      return LTMC_ERROR_INVALID_ARGUMENT;
    }
    // A segment's frames run to the next one's first frame, the last one's to the file's count.
    const uint32_t frame_count = d->decoder->header().frame_count;
    const uint32_t end = segment + 1 < segments.size() ? segments[segment + 1].first_frame : frame_count;
    std::memset(out, 0, sizeof *out);
    out->first_frame = segments[segment].first_frame;
    out->frame_count = end > out->first_frame ? end - out->first_frame : 0;
    out->vertex_count = segments[segment].vertex_count;
    out->face_count = segments[segment].face_count;
    return LTMC_OK;
  });
}

int ltmc_decoder_get_faces(ltmc_decoder* d, uint32_t* indices, size_t capacity) {
  if (!d || !indices) return LTMC_ERROR_INVALID_ARGUMENT;
  return guarded(d, [&] {
    int status = ensure_mesh(d);
    if (status != LTMC_OK) return status;
    const auto& faces = d->decoder->faces();
    if (capacity < faces.size()) return too_small(d, "get_faces", faces.size(), capacity);
    std::memcpy(indices, faces.data(), faces.size() * sizeof(uint32_t));
    return LTMC_OK;
  });
}

// The file's texture coordinates, once its header is read: LTMC_OK with `uvs` set, or the status
// that ends the call. A file without them is not an error of the file: the call asks for what it
// does not carry, and the decoder stays usable.
static int texture_coordinates(ltmc_decoder* d, const char* call, const ltmc::format::TextureCoordinatesChunk*& uvs) {
  const int status = ensure_mesh(d);
  if (status != LTMC_OK) return status;
  uvs = d->decoder->texture_coordinates();
  if (uvs) return LTMC_OK;
  d->message = std::string(call) + (d->decoder->segmented() ? ": the segment has no texture coordinates"
                                                            : ": the file has no texture coordinates");
  return LTMC_ERROR_STATE;
}

int ltmc_decoder_get_uvs(ltmc_decoder* d, float* uv, size_t capacity) {
  if (!d || !uv) return LTMC_ERROR_INVALID_ARGUMENT;
  return guarded(d, [&] {
    const ltmc::format::TextureCoordinatesChunk* uvs = nullptr;
    const int status = texture_coordinates(d, "get_uvs", uvs);
    if (status != LTMC_OK) return status;
    const size_t needed = size_t(uvs->entry_count()) * 2;
    if (capacity < needed) return too_small(d, "get_uvs", needed, capacity);
    for (uint32_t e = 0; e < uvs->entry_count(); ++e) {
      uv[2 * e] = uvs->u(e);
      uv[2 * e + 1] = uvs->v(e);
    }
    return LTMC_OK;
  });
}

int ltmc_decoder_get_uv_indices(ltmc_decoder* d, uint32_t* indices, size_t capacity) {
  if (!d || !indices) return LTMC_ERROR_INVALID_ARGUMENT;
  return guarded(d, [&] {
    const ltmc::format::TextureCoordinatesChunk* uvs = nullptr;
    const int status = texture_coordinates(d, "get_uv_indices", uvs);
    if (status != LTMC_OK) return status;
    if (capacity < uvs->corners.size()) return too_small(d, "get_uv_indices", uvs->corners.size(), capacity);
    std::memcpy(indices, uvs->corners.data(), uvs->corners.size() * sizeof(uint32_t));
    return LTMC_OK;
  });
}

int ltmc_decoder_next_frame(ltmc_decoder* d, float* xyz, size_t capacity) {
  if (!d || !xyz) return LTMC_ERROR_INVALID_ARGUMENT;
  if (d->sticky_status < 0) return d->sticky_status;
  return guarded(d, [&] {
    // The buffer is checked before anything is decoded, so a call with too small a buffer leaves
    // the decoder where it was.
    int status = ensure_header(d);
    if (status != LTMC_OK) return status;
    // A seek into another segment, or (push mode) a segment's start read before its first frame
    // came: announced before the frame is decoded.
    const uint32_t frame_index = d->decoder->frames_decoded();
    if (d->decoder->segment() != d->announced_segment)
      return announce_segment(d, false,
                              d->push_mode ? "the file's topology changes at frame " + std::to_string(frame_index)
                                           : "frame " + std::to_string(frame_index) +
                                                 " has another topology than the frames before the seek");
    const size_t needed = size_t(d->decoder->header().vertex_count) * 3;
    if (capacity < needed) return too_small(d, "next_frame", needed, capacity);
    if (d->frame_held) {
      d->frame_held = false;
      std::memcpy(xyz, d->frame.data(), d->frame.size() * sizeof(float));
      return LTMC_OK;
    }
    switch (d->decoder->next_frame(d->frame)) {
      case ltmc::SequenceDecoder::Status::kFrame:
        // The first frame of another segment: its mesh is announced before the frame is given.
        if (d->decoder->segment() != d->announced_segment)
          return announce_segment(d, true, "the file's topology changes at frame " + std::to_string(frame_index));
        std::memcpy(xyz, d->frame.data(), d->frame.size() * sizeof(float));
        return LTMC_OK;
      case ltmc::SequenceDecoder::Status::kEnd:
        return LTMC_END;
      case ltmc::SequenceDecoder::Status::kNeedData:
        return LTMC_NEED_DATA;
      case ltmc::SequenceDecoder::Status::kError:
        break;
    }
    return fail_from_decoder(d);
  });
}

int ltmc_decoder_seek(ltmc_decoder* d, uint32_t frame) {
  if (!d) return LTMC_ERROR_INVALID_ARGUMENT;
  if (d->sticky_status < 0) return d->sticky_status;
  if (d->push_mode) return LTMC_ERROR_STATE;
  if (frame >= d->decoder->header().frame_count) return LTMC_ERROR_INVALID_ARGUMENT;
  return guarded(d, [&] {
    if (!d->decoder->seek(frame)) return fail_from_decoder(d);
    d->frame_held = false;  // the frame it held is not the next one
    return LTMC_OK;
  });
}

const char* ltmc_decoder_error_message(const ltmc_decoder* d) { return d ? d->message.c_str() : ""; }

void ltmc_decoder_close(ltmc_decoder* d) { delete d; }

int ltmc_vertex_normals(const float* xyz, uint32_t vertex_count, const uint32_t* faces, uint32_t face_count,
                        float* normals) {
  if (!xyz || !normals || (face_count && !faces)) return LTMC_ERROR_INVALID_ARGUMENT;
  for (size_t i = 0; i < 3 * size_t{face_count}; ++i)
    if (faces[i] >= vertex_count) return LTMC_ERROR_INVALID_ARGUMENT;
  ltmc::vertex_normals(xyz, vertex_count, faces, face_count, normals);
  return LTMC_OK;
}

const char* ltmc_status_string(int status) {
  switch (status) {
    case LTMC_OK:
      return "ok";
    case LTMC_END:
      return "end of the frames";
    case LTMC_NEED_DATA:
      return "more data needed";
    case LTMC_NEW_TOPOLOGY:
      return "the next frame has another topology";
    case LTMC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case LTMC_ERROR_IO:
      return "input/output error";
    case LTMC_ERROR_NOT_LTMC:
      return "not an .ltmc file";
    case LTMC_ERROR_VERSION:
      return "unsupported format version";
    case LTMC_ERROR_TRUNCATED:
      return "the data is cut short";
    case LTMC_ERROR_DAMAGED:
      return "damaged data (checksum mismatch)";
    case LTMC_ERROR_LIMIT:
      return "the file exceeds a decoder limit";
    case LTMC_ERROR_MALFORMED:
      return "malformed data";
    case LTMC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case LTMC_ERROR_STATE:
      return "call not valid in this state";
    case LTMC_ERROR_ENCODING:
      return "a group of frames could not be encoded";
    case LTMC_ERROR_TOPOLOGY_CHANGES:
      return "the file's topology changes";
  }
  return "unknown status";
}

}  // extern "C"
