/*
 * LTMC decoder, C API (C99). A player links this one library, hands it an .ltmc file, a buffer
 * or a stream of bytes in pieces, and takes out vertex buffers frame by frame.
 *
 * Every function is safe on untrusted input: damaged or hostile bytes give a negative status,
 * never a crash, an abort or an out-of-bounds access. There is no global state; separate
 * decoders may be used from separate threads at the same time (one decoder, one thread).
 */
#ifndef LTMC_LTMC_H
#define LTMC_LTMC_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(_WIN32)
#define LTMC_API
#else
#define LTMC_API __attribute__((visibility("default")))
#endif

/* Status codes. The numbers are stable across versions. */
#define LTMC_OK 0
#define LTMC_END 1                    /* next_frame: no frame left */
#define LTMC_NEED_DATA 2              /* push mode: feed more bytes (not an error) */
#define LTMC_ERROR_INVALID_ARGUMENT (-1)
#define LTMC_ERROR_IO (-2)            /* the file could not be opened or read, or cannot seek */
#define LTMC_ERROR_NOT_LTMC (-3)      /* empty input or a wrong magic number */
#define LTMC_ERROR_VERSION (-4)       /* a major format version this decoder does not read */
#define LTMC_ERROR_TRUNCATED (-5)     /* the data ends inside a chunk or before the final chunk */
#define LTMC_ERROR_DAMAGED (-6)       /* a chunk's CRC does not match */
#define LTMC_ERROR_LIMIT (-7)         /* the file needs more memory or larger counts than allowed */
#define LTMC_ERROR_MALFORMED (-8)     /* any other violation of the format */
#define LTMC_ERROR_OUT_OF_MEMORY (-9)
#define LTMC_ERROR_STATE (-10)        /* the call does not fit the decoder's mode or state */

typedef struct ltmc_decoder ltmc_decoder;

typedef struct ltmc_info {
  uint32_t vertex_count;
  uint32_t face_count;
  uint32_t frame_count;
  float fps;
  uint32_t gop_length;       /* informative: the encoder's key-frame interval */
  uint32_t version_major;
  uint32_t version_minor;
  uint8_t reserved[36];      /* zero; room to grow without breaking the layout */
} ltmc_info;

typedef struct ltmc_settings {
  uint64_t max_memory_bytes; /* refuse files whose decoding needs more (default 1 GiB) */
  uint32_t max_vertices;     /* default 2^24 */
  uint32_t max_faces;        /* default 2^25 */
  uint32_t max_frames;       /* default 2^24 */
  uint8_t reserved[44];
} ltmc_settings;

/* Fills `settings` with the defaults. */
LTMC_API void ltmc_default_settings(ltmc_settings *settings);

/* Open a decoder on a file or on a buffer (which must stay valid until close). The header is read
 * at once: a file that is not LTMC fails here. `settings` may be NULL for the defaults. On failure
 * *out is NULL. */
LTMC_API int ltmc_decoder_open_file(const char *path, ltmc_decoder **out);
LTMC_API int ltmc_decoder_open_memory(const void *data, size_t size, ltmc_decoder **out);
LTMC_API int ltmc_decoder_open_file_with(const char *path, const ltmc_settings *settings, ltmc_decoder **out);
LTMC_API int ltmc_decoder_open_memory_with(const void *data, size_t size, const ltmc_settings *settings,
                                           ltmc_decoder **out);

/* Push mode: a decoder that is handed the stream in pieces of any size with ltmc_decoder_push,
 * and told the end with ltmc_decoder_push_end. get_info, get_faces and next_frame return
 * LTMC_NEED_DATA until the bytes they need have arrived. The bytes are copied. */
LTMC_API int ltmc_decoder_open_push(const ltmc_settings *settings, ltmc_decoder **out);
LTMC_API int ltmc_decoder_push(ltmc_decoder *decoder, const void *data, size_t size);
LTMC_API int ltmc_decoder_push_end(ltmc_decoder *decoder);

LTMC_API int ltmc_decoder_get_info(ltmc_decoder *decoder, ltmc_info *info);
/* 3 × face_count indices, 0-based, the input's face order. */
LTMC_API int ltmc_decoder_get_faces(ltmc_decoder *decoder, uint32_t *indices);
/* Decodes the next frame into 3 × vertex_count floats (x y z per vertex, the input's vertex order).
 * LTMC_OK, LTMC_END after the last frame, LTMC_NEED_DATA (push mode), or an error. After an error
 * the decoder stays failed. */
LTMC_API int ltmc_decoder_next_frame(ltmc_decoder *decoder, float *xyz);
/* File and memory decoders only: the next next_frame returns frame `frame`, bit-identical to a
 * sequential decode. LTMC_ERROR_INVALID_ARGUMENT past the last frame (the decoder stays usable). */
LTMC_API int ltmc_decoder_seek(ltmc_decoder *decoder, uint32_t frame);
/* One line describing the last error (with the byte offset and frame where known), or "". */
LTMC_API const char *ltmc_decoder_error_message(const ltmc_decoder *decoder);
LTMC_API void ltmc_decoder_close(ltmc_decoder *decoder);

/* A fixed English name for a status code. */
LTMC_API const char *ltmc_status_string(int status);

#ifdef __cplusplus
}
#endif

#endif /* LTMC_LTMC_H */
