#pragma once
// A GOP's residual modes (spec §3.3a): r temporal modes, their values for each intermediate frame
// and one coefficient per vertex and mode. Format 1.2 carries them inside the KEYF; since 1.3 they
// travel in RMOD, a chunk of their own right after the KEYF, so that a player can show the key
// frame before the modes (most of a GOP's bytes) have arrived.
#include <cstdint>
#include <string>
#include <vector>

#include "bitstream/byte_reader.h"
#include "bitstream/byte_writer.h"
#include "format/sequence_header.h"

namespace ltmc::format {

struct ResidualModeFields {
  // Intermediate frame m of the GOP (m = 0 for the frame after the key frame) adds Σᵢ cᵢ(v) · bᵢ(m)
  // to vertex v. mode_count 0: no modes.
  uint32_t mode_count = 0;
  int coefficient_step_shift = 0;  // coefficient step = SEQH's anchor step · 2^shift
  int mode_step_log2 = 0;          // mode values are quantised to steps of 2^-this
  uint32_t mode_frames = 0;        // the GOP's intermediate frames, which the modes cover
  // mode_frames · mode_count · 3: frame by frame, mode by mode, x y z, against constant velocity.
  std::vector<int32_t> mode_value_residuals;
  // V · mode_count: mode by mode, vertex by vertex, against the mean of the lower neighbours'.
  std::vector<int32_t> coefficient_residuals;
};

// Limits on the residual modes' fields (spec §3.3a).
constexpr uint32_t kMaxResidualModes = 64;
constexpr int kMaxCoefficientStepShift = 30;
constexpr int kMaxModeStepLog2 = 30;
constexpr uint64_t kMaxModeValues = uint64_t(1) << 22;  // mode_frames · mode_count · 3
// What the decoder needs per coefficient and per mode value while it reads and keeps them.
constexpr uint64_t kBytesPerModeNumber = 20;

// The fields as KEYF (1.2) and RMOD (1.3) both lay them out; mode_count must be 1 … 64. With
// `split_coefficients` (the GOP's KEYF flag bit 3, since 1.6) the coefficients are a significance
// mask and the nonzero ones (significance_split.h) instead of one svarint block.
void write_residual_mode_fields(ByteWriter& w, const ResidualModeFields& modes, bool split_coefficients);
// Checks every field against its range, the frames left after `key_frame_index` and the memory
// limit (before either block is read). Errors start with "<chunk>: ".
// `kind`, if given, tells a memory limit (kLimit) from a malformed field (kMalformed).
bool read_residual_mode_fields(ByteReader& r, const SequenceHeader& header, const DecodeLimits& limits,
                               uint32_t key_frame_index, bool split_coefficients, const char* chunk,
                               ResidualModeFields& modes, std::string& error, DecodeErrorKind* kind = nullptr);

// RMOD: the frame index of its KEYF, then the fields.
struct ResidualModesChunk {
  uint32_t frame_index = 0;
  ResidualModeFields modes;
  // The coefficients' layout, which the GOP's KEYF names (its flag bit 3), not the RMOD's own
  // bytes: the caller sets it before parse, and serialize writes that layout.
  bool split_coefficients = false;
};

std::vector<uint8_t> serialize(const ResidualModesChunk& chunk);
bool parse(const std::vector<uint8_t>& payload, const SequenceHeader& header, const DecodeLimits& limits,
           ResidualModesChunk& chunk, std::string& error, DecodeErrorKind* kind = nullptr);

}  // namespace ltmc::format
