// The C API (include/ltmc/ltmc.h) over SequenceDecoder. No exception crosses it: each function
// turns failures into a status.
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <string>

#include "bitstream/byte_source.h"
#include "codec/decoder.h"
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

  ~ltmc_decoder() {
    decoder.reset();
    if (file) std::fclose(file);
  }
};

namespace {

using ltmc::format::DecodeErrorKind;

ltmc::format::DecodeLimits limits_from(const ltmc_settings* settings) {
  ltmc::format::DecodeLimits limits;
  if (settings) {
    limits.max_memory_bytes = settings->max_memory_bytes;
    limits.max_vertices = settings->max_vertices;
    limits.max_faces = settings->max_faces;
    limits.max_frames = settings->max_frames;
  }
  return limits;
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

int finish_open(std::unique_ptr<ltmc_decoder> d, ltmc_decoder** out) {
  if (!d->decoder->open()) {
    return fail_from_decoder(d.get());  // d is freed here; *out stays NULL
  }
  *out = d.release();
  return LTMC_OK;
}

// Push mode: reads the header if its bytes are in, else LTMC_NEED_DATA.
int ensure_header(ltmc_decoder* d) {
  if (d->sticky_status < 0) return d->sticky_status;
  if (d->decoder->header_ready()) return LTMC_OK;
  if (d->decoder->open()) return LTMC_OK;
  if (!d->decoder->error().empty()) return fail_from_decoder(d);
  return LTMC_NEED_DATA;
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

int ltmc_decoder_open_file_with(const char* path, const ltmc_settings* settings, ltmc_decoder** out) {
  if (!out) return LTMC_ERROR_INVALID_ARGUMENT;
  *out = nullptr;
  if (!path) return LTMC_ERROR_INVALID_ARGUMENT;
  return guarded(nullptr, [&] {
    auto d = std::make_unique<ltmc_decoder>();
    d->file = std::fopen(path, "rb");
    if (!d->file) return LTMC_ERROR_IO;
    d->source = std::make_unique<ltmc::StdioSource>(d->file);
    d->decoder = std::make_unique<ltmc::SequenceDecoder>(*d->source, limits_from(settings));
    return finish_open(std::move(d), out);
  });
}

int ltmc_decoder_open_file(const char* path, ltmc_decoder** out) {
  return ltmc_decoder_open_file_with(path, nullptr, out);
}

int ltmc_decoder_open_memory_with(const void* data, size_t size, const ltmc_settings* settings, ltmc_decoder** out) {
  if (!out) return LTMC_ERROR_INVALID_ARGUMENT;
  *out = nullptr;
  if (!data && size > 0) return LTMC_ERROR_INVALID_ARGUMENT;
  return guarded(nullptr, [&] {
    auto d = std::make_unique<ltmc_decoder>();
    d->source = std::make_unique<ltmc::MemorySource>(static_cast<const uint8_t*>(data), size);
    d->decoder = std::make_unique<ltmc::SequenceDecoder>(*d->source, limits_from(settings));
    return finish_open(std::move(d), out);
  });
}

int ltmc_decoder_open_memory(const void* data, size_t size, ltmc_decoder** out) {
  return ltmc_decoder_open_memory_with(data, size, nullptr, out);
}

int ltmc_decoder_open_push(const ltmc_settings* settings, ltmc_decoder** out) {
  if (!out) return LTMC_ERROR_INVALID_ARGUMENT;
  *out = nullptr;
  return guarded(nullptr, [&] {
    auto d = std::make_unique<ltmc_decoder>();
    d->push_mode = true;
    d->decoder = std::make_unique<ltmc::SequenceDecoder>(limits_from(settings));
    *out = d.release();
    return LTMC_OK;
  });
}

int ltmc_decoder_push(ltmc_decoder* d, const void* data, size_t size) {
  if (!d || (!data && size > 0)) return LTMC_ERROR_INVALID_ARGUMENT;
  if (!d->push_mode) return LTMC_ERROR_STATE;
  if (d->sticky_status < 0) return d->sticky_status;
  return guarded(d, [&] {
    d->decoder->push(static_cast<const uint8_t*>(data), size);
    return LTMC_OK;
  });
}

int ltmc_decoder_push_end(ltmc_decoder* d) {
  if (!d) return LTMC_ERROR_INVALID_ARGUMENT;
  if (!d->push_mode) return LTMC_ERROR_STATE;
  d->decoder->finish_input();
  return LTMC_OK;
}

int ltmc_decoder_get_info(ltmc_decoder* d, ltmc_info* info) {
  if (!d || !info) return LTMC_ERROR_INVALID_ARGUMENT;
  return guarded(d, [&] {
    int status = ensure_header(d);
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
    return LTMC_OK;
  });
}

int ltmc_decoder_get_faces(ltmc_decoder* d, uint32_t* indices) {
  if (!d || !indices) return LTMC_ERROR_INVALID_ARGUMENT;
  return guarded(d, [&] {
    int status = ensure_header(d);
    if (status != LTMC_OK) return status;
    const auto& faces = d->decoder->faces();
    std::memcpy(indices, faces.data(), faces.size() * sizeof(uint32_t));
    return LTMC_OK;
  });
}

int ltmc_decoder_next_frame(ltmc_decoder* d, float* xyz) {
  if (!d || !xyz) return LTMC_ERROR_INVALID_ARGUMENT;
  if (d->sticky_status < 0) return d->sticky_status;
  return guarded(d, [&] {
    switch (d->decoder->next_frame(d->frame)) {
      case ltmc::SequenceDecoder::Status::kFrame:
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
  if (d->push_mode) return LTMC_ERROR_STATE;
  if (d->sticky_status < 0) return d->sticky_status;
  if (frame >= d->decoder->header().frame_count) return LTMC_ERROR_INVALID_ARGUMENT;
  return guarded(d, [&] { return d->decoder->seek(frame) ? LTMC_OK : fail_from_decoder(d); });
}

const char* ltmc_decoder_error_message(const ltmc_decoder* d) { return d ? d->message.c_str() : ""; }

void ltmc_decoder_close(ltmc_decoder* d) { delete d; }

const char* ltmc_status_string(int status) {
  switch (status) {
    case LTMC_OK:
      return "ok";
    case LTMC_END:
      return "end of the frames";
    case LTMC_NEED_DATA:
      return "more data needed";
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
      return "call not valid in this decoder state";
  }
  return "unknown status";
}

}  // extern "C"
