#pragma once
// What an encode holds at its peak, estimated before any GOP is coded, and the GOPs made to fit
// a limit (EncoderOptions::memory_limit, ltmc-enc --memory-limit). A GOP being coded holds its
// frames as read (3 doubles per vertex and frame, or 3 floats: gop_frames.h) and, for the
// residual modes, what the solves miss in each of them (3 doubles); the rest is the key frame's
// (its factorisation, Draco's coder, the faces' local frames) and grows with the mesh alone.
// Measured on elephant-gallop at 42 k, 169 k and 677 k vertices, GOPs of 48 frames (docs/cli.md,
// --memory-limit).
#include <cstdint>
#include <string>
#include <vector>

#include "codec/encoder/sequence_encoder.h"

namespace ltmc {

// The estimate for GOPs of at most `longest_gop` frames, `gops_at_once` of them coded at once,
// with `measured` errors (a report), of frames held in float (`float_frames`) or in double:
// bytes, the process's own included.
uint64_t estimated_encoder_memory(const EncoderOptions& options, uint32_t vertex_count, uint32_t face_count,
                                  uint32_t longest_gop, uint32_t gops_at_once, bool measured, bool float_frames);

// Within options.memory_limit (none if 0): first fewer GOPs coded at once (the bytes do not
// change), then shorter GOPs (options.gop_length lowered: the bytes do change), each said in one
// line to options.notify. `gops_at_once` comes in as the most the threads allow and goes out as
// the most to code at once; `float_frames`: the frames are held in float (as the first one is).
// False, with `error` naming the need and the limit, if even GOPs of one frame, one at a time,
// would need more.
bool fit_memory_limit(EncoderOptions& options, uint32_t vertex_count, uint32_t face_count, uint32_t frame_count,
                      const std::vector<uint32_t>& cuts, bool measured, bool float_frames, uint32_t& gops_at_once,
                      std::string& error);

// Whether options.memory_limit (none if 0) holds GOPs of one frame, one at a time: what is
// checked before any frame is read (the need then does not depend on where the cuts are). False
// with `error` naming the need and the limit.
bool memory_limit_allows_any_gop(const EncoderOptions& options, uint32_t vertex_count, uint32_t face_count,
                                 uint32_t frame_count, bool measured, std::string& error);

// "1.5 GiB", "380 MiB": a size for messages.
std::string memory_size_text(uint64_t bytes);

}  // namespace ltmc
