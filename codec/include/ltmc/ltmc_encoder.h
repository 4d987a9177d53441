/*
 * LTMC encoder, C API (C99), in its own library (libltmc_enc; libltmc stays the decoder alone). A
 * tool that makes animations opens an encoder with the mesh's faces, pushes the frames one by one
 * as they are made, and finishes; each group of frames (GOP) is coded while the next frames
 * arrive, and its bytes go out as soon as it is coded, to a write callback or a file.
 *
 * It follows the decoder API's conventions (ltmc.h, whose status codes and LTMC_API it uses; a
 * group of frames that cannot be coded gives LTMC_ERROR_ENCODING):
 * every function returns a status and never aborts, an encoder is handed out also on failure so
 * that its message can be read, buffers come with their capacities, settings left at 0 take their
 * defaults and reserved bytes must be zero, and there is no global state: separate encoders may
 * be used from separate threads at once (one encoder, one thread; it runs threads of its own).
 *
 * The bytes depend only on the frames and the settings, not on `threads` nor on how the frames are
 * timed: the same as `ltmc-enc -` (live input) writes for them, which uses this API. The one
 * exception is realtime_fps, which trades that away for keeping up with the input.
 */
#ifndef LTMC_LTMC_ENCODER_H
#define LTMC_LTMC_ENCODER_H

#include <stddef.h>
#include <stdint.h>

#include "ltmc/ltmc.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The encoder API's version: it goes up when a function's signature or meaning changes, a function
 * is removed, or a struct's layout changes, as LTMC_API_VERSION does for the decoder. */
#define LTMC_ENCODER_API_VERSION 1

typedef struct ltmc_encoder ltmc_encoder;

/* What a target asks for (ltmc_encoder_settings.target): each GOP then chooses its clusters, mode
 * step, residual modes, key frame qp and anchors so that its own measure meets target_value. */
#define LTMC_TARGET_NONE 0   /* the fixed settings below */
#define LTMC_TARGET_KG 1     /* KG error, in percent */
#define LTMC_TARGET_NORMAL 2 /* area-weighted mean normal error, in degrees */
#define LTMC_TARGET_VERTEX 3 /* largest vertex error, in mean edge lengths */
#define LTMC_TARGET_BPVF 4   /* bits per vertex and frame (the most accurate file within it) */

/* ltmc_encoder_settings.labels */
#define LTMC_LABELS_GOP 0   /* one clustering per GOP, on each face's trajectory (the default) */
#define LTMC_LABELS_FRAME 1 /* the paper's setting: a new clustering every frame */

/* ltmc_encoder_settings.flags */
#define LTMC_ENCODE_NO_CUTS 1u          /* key frames only every gop_length frames, not also at cuts */
#define LTMC_ENCODE_KEEP_FACE_ORDER 2u  /* keep the input's face order (a coded face list) */

/* For the integer settings whose 0 is a setting of its own (no residual modes, no anchors beyond
 * the required ones), since 0 means the default. */
#define LTMC_NONE (-1)

/* Encoder settings, each as ltmc-enc's option of the same name. A field left at 0 takes the
 * default in its comment. A value out of range, a reserved byte that is not zero, or a target
 * together with clusters, residual_modes or mode_bits (which the target chooses) makes open fail
 * with LTMC_ERROR_INVALID_ARGUMENT. */
typedef struct ltmc_encoder_settings {
  double target_value;       /* with a target: the value to meet, > 0 */
  double matrix_dead_zone;   /* 0: 0.4; negative: none (plain rounding); at most 0.5 */
  double mode_dead_zone;     /* 0: 0.3; negative: none; at most 0.5 */
  double mode_min_energy;    /* 0: every mode kept; else at least this many squared steps per vertex */
  double anchor_step;        /* 0: the first frame's bounding-box diagonal * 2^-anchor_bits; > 0: this
                                step (pieces of one sequence encoded apart, to be joined) */
  float fps;                 /* frame rate recorded in the file; 0: 30 */
  uint32_t target;           /* LTMC_TARGET_*; 0: none */
  uint32_t gop_length;       /* a key frame every N frames; 0: 150 */
  uint32_t max_delay;        /* frames held at most before they are coded; 0: gop_length */
  uint32_t threads;          /* GOPs coded at once; 0: one per core */
  uint32_t clusters;         /* k-means clusters per intermediate frame; 0: 32 */
  int32_t residual_modes;    /* per GOP, 1..64; 0: 40; LTMC_NONE: none */
  int32_t mode_bits;         /* mode coefficient step: diagonal * 2^-B, 1..30; 0: 10 */
  int32_t key_frame_qp;      /* Draco position bits of key frames, 1..24; 0: 11 with labels per GOP, 14 per frame */
  int32_t extra_anchors;     /* anchors beyond the required ones, 1..4096; 0: 16; LTMC_NONE: none */
  int32_t anchor_bits;       /* anchor step: diagonal * 2^-B, 4..30; 0: 10 */
  int32_t matrix_bits;       /* cluster matrix step 2^-B, 1..24; 0: 5; LTMC_NONE: 2^0 */
  uint32_t labels;           /* LTMC_LABELS_GOP (0) or LTMC_LABELS_FRAME */
  uint32_t flags;            /* LTMC_ENCODE_* */
  float realtime_fps;        /* > 0: keep up with frames pushed at this rate (ltmc-enc --realtime):
                                a target's search tries fewer settings while GOPs take longer than
                                their frames' time allows (never a lower target), so the bytes then
                                depend on the machine's speed and load; 0: the whole search */
  uint8_t reserved[60];      /* must be zero */
} ltmc_encoder_settings;

/* Fills `settings` with the defaults (all zero). */
LTMC_API void ltmc_encoder_default_settings(ltmc_encoder_settings *settings);

/* Takes the file's bytes in order. Returns 0 if it took them all; anything else stops the encoder
 * (its calls then fail with LTMC_ERROR_IO). It is called one call at a time, but from the encoder's
 * own coding threads as well as from the thread that calls push_frame and finish. */
typedef int (*ltmc_write_fn)(void *user, const void *data, size_t size);

/* Opens an encoder for a mesh of vertex_count vertices and face_count triangles, `faces` holding
 * 3 * face_count 0-based vertex indices (copied). `settings` may be NULL for the defaults.
 * ltmc_encoder_open writes through `write`; ltmc_encoder_open_file writes `path`, through a
 * temporary file beside it that takes its name once the file is finished, so that `path` never
 * holds a half-written file (an existing file there is replaced then).
 *
 * As for the decoder, an encoder is handed out also on failure (unless `out` is NULL or memory runs
 * out): every later call on it returns the same status, and ltmc_encoder_error_message says why.
 * Close it in every case. */
LTMC_API int ltmc_encoder_open(uint32_t vertex_count, const uint32_t *faces, size_t face_count,
                               const ltmc_encoder_settings *settings, ltmc_write_fn write, void *user,
                               ltmc_encoder **out);
LTMC_API int ltmc_encoder_open_file(const char *path, uint32_t vertex_count, const uint32_t *faces,
                                    size_t face_count, const ltmc_encoder_settings *settings, ltmc_encoder **out);

/* Texture coordinates (format 1.5), sent once in the file: `uv` holds `count` floats, which must
 * be 6 * face_count (u v per corner of the faces given to open, in their order: corner k of face j
 * at 2 * (3j + k)). Each axis is quantised to 2^bits - 1 steps over its range (`bits` 1 ... 24; 0
 * takes 12, 1/4095 of the range). Only before the first push_frame (else LTMC_ERROR_STATE); a wrong
 * count, bits out of range or a value that is not finite gives LTMC_ERROR_INVALID_ARGUMENT. Either
 * way the encoder stays usable and takes frames as before. Without this call the file has none. */
LTMC_API int ltmc_encoder_set_uvs(ltmc_encoder *encoder, const float *uv, size_t count, uint32_t bits);

/* The next frame: `xyz` holds `count` floats, which must be 3 * vertex_count (x y z per vertex, in
 * the faces' vertex order). LTMC_OK once it is taken; the GOPs it completes may be coded and
 * written before it returns, or while the next frames come, but a frame is written at most
 * max_delay - 1 frames after it was pushed, plus the time to code its GOP.
 * A frame of the wrong size, or with a value that is not finite or beyond ±1e18, is refused with
 * LTMC_ERROR_INVALID_ARGUMENT and a message naming it; the encoder then takes no more frames, and
 * finish still ends the file properly after the frames before. */
LTMC_API int ltmc_encoder_push_frame(ltmc_encoder *encoder, const float *xyz, size_t count);

/* Codes the frames still held, waits for every GOP and writes the end of the file (its seek index
 * and final chunk). LTMC_OK if every frame pushed is in the file. If frames were refused or a GOP
 * failed, the file still ends properly after the frames before (and a file path takes its name)
 * and the status says what went wrong (LTMC_ERROR_ENCODING first, if a GOP failed); with no frame
 * at all nothing is written and a file path is left as it was. If frames came but not one GOP
 * could be coded, a file path is left as it was too, while a write callback has had the file's
 * first bytes only, which are no file. Calls after finish return LTMC_ERROR_STATE. */
LTMC_API int ltmc_encoder_finish(ltmc_encoder *encoder);

/* What the encoder has done so far. */
typedef struct ltmc_encoder_stats {
  uint64_t bytes_written;
  /* The bytes by part; their sum is bytes_written once the encoder is finished. */
  uint64_t key_frame_bytes;    /* Draco meshes, vertex maps, skipped-face lists */
  uint64_t connectivity_bytes; /* the face list (CONN) or the first key frame's listed points (CONK) */
  uint64_t label_bytes;
  uint64_t matrix_bytes;
  uint64_t anchor_bytes;
  uint64_t mode_bytes;         /* residual modes */
  uint64_t container_bytes;    /* headers, CRCs, the seek index, the final chunk */
  uint32_t frames_pushed;      /* taken by push_frame */
  uint32_t frames_written;     /* whose bytes have been written */
  uint32_t gops_written;
  uint32_t gops_missing_target; /* with a target: GOPs that even at their finest setting miss it */
  double farthest_figure;      /* the figure the farthest of those reaches (0 if none) */
  uint64_t uv_bytes;           /* texture coordinates (TEXC, format 1.5; ltmc_encoder_set_uvs), 0 without */
  /* With realtime_fps: GOPs written later after their last frame was pushed than the GOP's frames
   * times the threads over realtime_fps (the time that keeps the threads up with the input), the
   * largest such lag in seconds, and the lowest search effort used (0, the whole search, to 3). */
  uint32_t gops_late;
  uint32_t lowest_effort;
  double largest_lag_seconds;
  uint8_t reserved[8];
} ltmc_encoder_stats;

LTMC_API int ltmc_encoder_get_stats(const ltmc_encoder *encoder, ltmc_encoder_stats *stats);

/* The GOP written `index`-th (0 .. gops_written - 1): its first frame, its frame count, and, with a
 * target, whether it met it and the figure it reached. LTMC_ERROR_INVALID_ARGUMENT past the last. */
typedef struct ltmc_encoder_gop {
  uint32_t first_frame;
  uint32_t frames;
  uint64_t bytes;
  uint32_t target_met;  /* 1, or 0 when it missed the target */
  double figure;        /* with a target: the figure of its measure that it reached */
  uint32_t search_effort; /* with realtime_fps: 0 (the whole search) to 3 (the fewest settings) */
  float lag_seconds;      /* with realtime_fps: from its last frame's push to its bytes' write */
  uint8_t reserved[8];
} ltmc_encoder_gop;

LTMC_API int ltmc_encoder_get_gop(const ltmc_encoder *encoder, uint32_t index, ltmc_encoder_gop *gop);

/* One line describing the last error (naming the frame where there is one), or "". The text stays
 * valid until the next call on the encoder. */
LTMC_API const char *ltmc_encoder_error_message(const ltmc_encoder *encoder);

/* Frees the encoder. An encoder that was not finished stops: the GOPs being coded are abandoned,
 * and a file path's temporary file is removed (`path` is left as it was). NULL is allowed. */
LTMC_API void ltmc_encoder_close(ltmc_encoder *encoder);

#ifdef __cplusplus
}
#endif

#endif /* LTMC_LTMC_ENCODER_H */
