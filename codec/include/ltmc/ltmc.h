/*
 * LTMC decoder, C API (C99). A player links this one library, hands it an .ltmc file, a buffer
 * or a stream of bytes in pieces, and takes out vertex buffers frame by frame.
 *
 * Every function is safe on untrusted input: damaged or hostile bytes give a negative status,
 * never a crash, an abort or an out-of-bounds access. There is no global state; separate
 * decoders may be used from separate threads at the same time (one decoder, one thread).
 *
 * Topology changes (format 1.8): a file may hold segments, runs of frames over one mesh each,
 * whose vertex counts, faces and texture coordinates differ. A player that takes them sets
 * ltmc_settings.accept_topology_changes; next_frame then returns LTMC_NEW_TOPOLOGY before the
 * first frame of another segment, and get_info, get_faces, get_uvs and get_uv_indices give that
 * segment's mesh. A player that does not is refused such a file with LTMC_ERROR_TOPOLOGY_CHANGES,
 * and is never given a frame of another mesh than the one it was told of.
 */
#ifndef LTMC_LTMC_H
#define LTMC_LTMC_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* LTMC_API marks the exported functions. Windows: dllexport while building the DLL, dllimport
 * when using it, nothing for the static library (its CMake target and ltmc.pc define LTMC_STATIC).
 * GCC and Clang: default visibility, so that a library built with hidden visibility exports them. */
#if defined(_WIN32) || defined(__CYGWIN__)
#if defined(LTMC_BUILDING_SHARED)
#define LTMC_API __declspec(dllexport)
#elif defined(LTMC_STATIC)
#define LTMC_API
#else
#define LTMC_API __declspec(dllimport)
#endif
#elif defined(__GNUC__) || defined(__clang__)
#define LTMC_API __attribute__((visibility("default")))
#else
#define LTMC_API
#endif

/* The library's version. LTMC_API_VERSION is the API's: it goes up when a function's signature or
 * meaning changes, a function is removed, or a struct's layout or size changes. Adding a function,
 * giving a reserved field a meaning (zero keeps the old behaviour) or adding a status code does not
 * bump it. Version 2 gave get_faces and next_frame their buffers' capacities. Version 3 made open
 * refuse a file whose topology changes unless the player opts in (ltmc_settings.
 * accept_topology_changes), and added segments; its structs keep version 2's sizes and layouts,
 * so a player built for version 2 runs unchanged, as one that does not opt in. */
#define LTMC_VERSION_MAJOR 0
#define LTMC_VERSION_MINOR 2
#define LTMC_VERSION_PATCH 0
#define LTMC_API_VERSION 3

/* (LTMC_VERSION_MAJOR << 16) | (LTMC_VERSION_MINOR << 8) | LTMC_VERSION_PATCH of the library
 * linked at run time, which may differ from the header compiled against. */
LTMC_API uint32_t ltmc_version(void);

/* Status codes. The numbers are stable across versions. */
#define LTMC_OK 0
#define LTMC_END 1                    /* next_frame: no frame left */
#define LTMC_NEED_DATA 2              /* push mode: feed more bytes (not an error) */
#define LTMC_NEW_TOPOLOGY 3           /* next_frame, with accept_topology_changes: the next frame is of
                                         another segment's mesh, which get_info and get_faces now give */
#define LTMC_ERROR_INVALID_ARGUMENT (-1)
#define LTMC_ERROR_IO (-2)            /* the file could not be opened or read, or cannot seek */
#define LTMC_ERROR_NOT_LTMC (-3)      /* empty input or a wrong magic number */
#define LTMC_ERROR_VERSION (-4)       /* a major format version this decoder does not read */
#define LTMC_ERROR_TRUNCATED (-5)     /* the data ends inside a chunk or before the final chunk */
#define LTMC_ERROR_DAMAGED (-6)       /* a chunk's CRC does not match */
#define LTMC_ERROR_LIMIT (-7)         /* the file needs more memory or larger counts than allowed */
#define LTMC_ERROR_MALFORMED (-8)     /* any other violation of the format */
#define LTMC_ERROR_OUT_OF_MEMORY (-9)
#define LTMC_ERROR_STATE (-10)        /* the call does not fit the decoder's (or encoder's) mode or state */
#define LTMC_ERROR_ENCODING (-11)     /* the encoder (ltmc_encoder.h) could not code a group of frames */
#define LTMC_ERROR_TOPOLOGY_CHANGES (-12) /* the file's topology changes, and the player takes one */

typedef struct ltmc_decoder ltmc_decoder;

/* Which order ltmc_decoder_get_faces gives the triangles in (ltmc_info.face_order). Either way they
 * are the input's triangles, each with its corners in the input's cyclic order (the same
 * orientation), and the vertices are always in the input's order. */
#define LTMC_FACE_ORDER_INPUT 0     /* the input's face order (the file carries a face list, CONN) */
#define LTMC_FACE_ORDER_KEY_FRAME 1 /* the first key frame's Draco mesh's order (CONK, the default) */

/* vertex_count, face_count, face_order and uv_count are those of the mesh in force: the segment of
 * the frame next_frame last returned (segment 0 before the first), or, once next_frame has returned
 * LTMC_NEW_TOPOLOGY or seek has returned, the segment of the frame next_frame returns next. A file
 * of one topology is one segment. In push mode, once the decoder has begun to read the next
 * segment's start and until next_frame announces it, get_info, get_faces and get_uvs return
 * LTMC_NEED_DATA: no call gives a mesh before its announcement. */
typedef struct ltmc_info {
  uint32_t vertex_count;
  uint32_t face_count;
  uint32_t frame_count;      /* 0: an open-ended file (a live stream, format 1.4) whose final chunk
                                has not been read yet; a file opened from seekable input gives its
                                count at once, a stream once it has ended */
  float fps;
  uint32_t gop_length;       /* informative: the encoder's key-frame interval */
  uint32_t version_major;    /* of the file's format */
  uint32_t version_minor;
  uint32_t face_order;       /* LTMC_FACE_ORDER_INPUT or LTMC_FACE_ORDER_KEY_FRAME */
  uint32_t uv_count;         /* texture coordinate pairs (u, v) the mesh carries (format 1.5),
                                for ltmc_decoder_get_uvs; 0: it has none */
  uint32_t segment;          /* the segment (format 1.8) of the mesh in force, counted from 0 */
  uint32_t segment_count;    /* the file's segments, for ltmc_decoder_get_segment: 1 for a file of
                                one topology; 0 while not known, for a file whose topology may
                                change read in push mode or from a pipe, or whose chunks do not say */
  uint32_t segmented;        /* 1 if the file's sequence header says its topology may change at key
                                frames, 0 if it has one topology throughout */
  uint8_t reserved[16];      /* zero; room to grow without breaking the layout */
} ltmc_info;

/* A segment (format 1.8): a run of frames over one mesh. */
typedef struct ltmc_segment {
  uint32_t first_frame;
  uint32_t frame_count;      /* 0 while not known: the last segment of an open-ended file (format
                                1.4) whose end has not been read (ltmc_info.frame_count 0) */
  uint32_t vertex_count;
  uint32_t face_count;
  uint8_t reserved[16];      /* zero */
} ltmc_segment;

/* The largest limits a decoder accepts in ltmc_settings (larger counts could not be addressed on
 * 32-bit hosts such as WebAssembly). */
#define LTMC_MAX_VERTICES_LIMIT (1u << 28)
#define LTMC_MAX_FACES_LIMIT (1u << 28)
#define LTMC_MAX_FRAMES_LIMIT 0xFFFFFFFFu
#define LTMC_MAX_THREADS 256u

/* Decoder limits. A field left at 0 takes its default; a value over its LTMC_MAX_*_LIMIT, or a
 * reserved byte that is not zero, makes open fail with LTMC_ERROR_INVALID_ARGUMENT. */
typedef struct ltmc_settings {
  uint64_t max_memory_bytes; /* refuse files whose decoding needs more (default 1 GiB) */
  uint32_t max_vertices;     /* default 2^24 */
  uint32_t max_faces;        /* default 2^25 */
  uint32_t max_frames;       /* default 2^24 */
  /* Threads the decoder may take (at most LTMC_MAX_THREADS); 0 and 1: the caller's alone. With 2
   * or more, a decoder opened on a file or memory prepares the next GOP's start (its key frame and
   * the factorisation of its system, seconds on a large mesh) on a thread of its own while the
   * current GOP plays, so that a GOP's first intermediate frame need not wait; it then holds up to
   * two GOPs' systems, and so does it only where twice the file's estimated decoder memory stays
   * within max_memory_bytes. The frames are the same bits for any number. Push mode ignores it. */
  uint32_t threads;
  /* 1: the player takes files whose topology changes (format 1.8 segments), and next_frame returns
   * LTMC_NEW_TOPOLOGY before each frame of another segment than the one last announced. 0 (the
   * default, and every player built for API version 2): open on a file or memory whose topology
   * changes fails with LTMC_ERROR_TOPOLOGY_CHANGES, naming the frame where it first does; where
   * that cannot be known at open (push mode, a pipe, chunks that do not say), next_frame fails so
   * when it meets that frame, after the frames before. Any other value is refused. */
  uint32_t accept_topology_changes;
  uint8_t reserved[36]; /* must be zero */
} ltmc_settings;

/* Fills `settings` with the defaults. */
LTMC_API void ltmc_default_settings(ltmc_settings *settings);

/* Open a decoder on a file or on a buffer (which must stay valid until close). The file header,
 * the sequence header and the faces are read at once: a file that is not LTMC fails here.
 * `settings` may be NULL for the defaults.
 *
 * Like sqlite3_open, a decoder is handed out also on failure, so that its error message can be
 * read: unless `out` is NULL or memory runs out (then *out is NULL), *out is a decoder, and on
 * failure every later call on it returns the same status and ltmc_decoder_error_message says why.
 * Close it in every case. */
LTMC_API int ltmc_decoder_open_file(const char *path, ltmc_decoder **out);
LTMC_API int ltmc_decoder_open_memory(const void *data, size_t size, ltmc_decoder **out);
LTMC_API int ltmc_decoder_open_file_with(const char *path, const ltmc_settings *settings, ltmc_decoder **out);
LTMC_API int ltmc_decoder_open_memory_with(const void *data, size_t size, const ltmc_settings *settings,
                                           ltmc_decoder **out);

/* Push mode: a decoder that is handed the stream in pieces of any size with ltmc_decoder_push,
 * and told the end with ltmc_decoder_push_end. get_info, get_faces and next_frame return
 * LTMC_NEED_DATA until the bytes they need have arrived. The bytes are copied. On failure (bad
 * settings) *out is a failed decoder, as for open. */
LTMC_API int ltmc_decoder_open_push(const ltmc_settings *settings, ltmc_decoder **out);
LTMC_API int ltmc_decoder_push(ltmc_decoder *decoder, const void *data, size_t size);
LTMC_API int ltmc_decoder_push_end(ltmc_decoder *decoder);

LTMC_API int ltmc_decoder_get_info(ltmc_decoder *decoder, ltmc_info *info);

/* Writes the 3 × face_count vertex indices (0-based) of the triangles of the mesh in force (see
 * ltmc_info), in the order info.face_order names, into `indices`, which holds `capacity` elements.
 * LTMC_ERROR_INVALID_ARGUMENT, and nothing written, if capacity < 3 × face_count; the decoder stays
 * usable. */
LTMC_API int ltmc_decoder_get_faces(ltmc_decoder *decoder, uint32_t *indices, size_t capacity);

/* Texture coordinates (format 1.5) of the mesh in force, the same for each of its frames. get_uvs
 * writes the 2 × uv_count floats of the table (u v per entry) into `uv`, which holds `capacity`
 * elements; get_uv_indices writes 3 × face_count table entries, one per corner of the triangles of
 * get_faces, in the same order (corner k of triangle j at 3j + k). A vertex on a seam has corners
 * on different entries. LTMC_ERROR_INVALID_ARGUMENT, and nothing written, if the capacity is too
 * small; LTMC_ERROR_STATE if the mesh has no texture coordinates (uv_count 0). The decoder stays
 * usable either way. */
LTMC_API int ltmc_decoder_get_uvs(ltmc_decoder *decoder, float *uv, size_t capacity);
LTMC_API int ltmc_decoder_get_uv_indices(ltmc_decoder *decoder, uint32_t *indices, size_t capacity);

/* Decodes the next frame into `xyz`, which holds `capacity` floats: 3 × vertex_count are written
 * (x y z per vertex, the input's vertex order). LTMC_OK, LTMC_END after the last frame,
 * LTMC_NEED_DATA (push mode), LTMC_NEW_TOPOLOGY (below), or an error; after an error the decoder
 * stays failed. If capacity < 3 × vertex_count: LTMC_ERROR_INVALID_ARGUMENT, nothing written,
 * nothing decoded, and the decoder stays usable (the next call with a large enough buffer returns
 * the same frame).
 *
 * Segments: a frame comes with LTMC_OK only if it is of the segment last announced, segment 0 at
 * open. With accept_topology_changes, before a frame of another segment (the first frame of each
 * later segment, as a sequential decode meets it; the frame after a seek into a segment other
 * than the announced one) next_frame returns LTMC_NEW_TOPOLOGY, writes nothing, and announces
 * that segment; get_info, get_faces and get_uvs give its mesh, and the next call returns the
 * frame, with the capacity checked against its vertex count. Without it, the call fails with
 * LTMC_ERROR_TOPOLOGY_CHANGES naming the frame. */
LTMC_API int ltmc_decoder_next_frame(ltmc_decoder *decoder, float *xyz, size_t capacity);

/* File and memory decoders only: the next next_frame returns frame `frame`, bit-identical to a
 * sequential decode; LTMC_NEW_TOPOLOGY comes first if the frame is of another segment than the one
 * last announced (the mesh in force is the frame's segment's from here on).
 * LTMC_ERROR_INVALID_ARGUMENT past the last frame (the decoder stays usable). */
LTMC_API int ltmc_decoder_seek(ltmc_decoder *decoder, uint32_t frame);

/* Segment `segment` (below ltmc_info.segment_count) of the file into *out: its first frame, its
 * frame count and its mesh's counts, the reserved bytes zeroed. LTMC_ERROR_INVALID_ARGUMENT, with
 * nothing written and the decoder usable, if segment >= segment_count (also while the segments are
 * not known, segment_count 0); LTMC_NEED_DATA in push mode until the header has arrived. */
LTMC_API int ltmc_decoder_get_segment(ltmc_decoder *decoder, uint32_t segment, ltmc_segment *out);

/* One line describing the last error (with the byte offset and frame where known), or "". The
 * text stays valid until the next call on the decoder. */
LTMC_API const char *ltmc_decoder_error_message(const ltmc_decoder *decoder);
/* NULL is allowed. */
LTMC_API void ltmc_decoder_close(ltmc_decoder *decoder);

/* Area-weighted vertex normals of a frame, as three.js's computeVertexNormals forms them: each
 * triangle adds its unnormalised normal, (c - b) x (a - b) for corners a b c, to its three vertices,
 * and each sum is scaled to unit length (0 0 0 for a vertex in no triangle). `xyz` and `normals`
 * hold 3 x vertex_count floats (a frame of next_frame), `faces` 3 x face_count indices (get_faces).
 * LTMC_ERROR_INVALID_ARGUMENT, and nothing written, if a pointer is NULL or an index is not below
 * vertex_count. Needs no decoder, and may be called from any thread. */
LTMC_API int ltmc_vertex_normals(const float *xyz, uint32_t vertex_count, const uint32_t *faces, uint32_t face_count,
                                 float *normals);

/* A fixed English name for a status code. */
LTMC_API const char *ltmc_status_string(int status);

#ifdef __cplusplus
}
#endif

#endif /* LTMC_LTMC_H */
