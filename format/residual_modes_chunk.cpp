#include "format/residual_modes_chunk.h"

#include <cstdlib>

#include "format/block_field.h"
#include "format/significance_split.h"

namespace ltmc::format {

void write_residual_mode_fields(ByteWriter& w, const ResidualModeFields& m, bool split_coefficients) {
  w.u8(uint8_t(m.mode_count));
  w.u8(uint8_t(int8_t(m.coefficient_step_shift)));
  w.u8(uint8_t(m.mode_step_log2));
  w.varint(m.mode_frames);
  write_block_field(w, svarint_bytes(m.mode_value_residuals));
  if (split_coefficients)
    write_significance_split(w, m.coefficient_residuals);
  else
    write_block_field(w, svarint_bytes(m.coefficient_residuals));
}

bool read_residual_mode_fields(ByteReader& r, const SequenceHeader& h, const DecodeLimits& limits,
                               uint32_t key_frame_index, bool split_coefficients, const char* chunk,
                               ResidualModeFields& m, std::string& error, DecodeErrorKind* kind) {
  const std::string prefix = std::string(chunk) + ": ";
  if (kind) *kind = DecodeErrorKind::kMalformed;
  m.mode_count = r.u8();
  m.coefficient_step_shift = int8_t(r.u8());
  m.mode_step_log2 = r.u8();
  uint64_t mode_frames = r.varint();
  if (!r.ok()) return error = prefix + "the residual modes are cut short", false;
  if (m.mode_count == 0 || m.mode_count > kMaxResidualModes)
    return error = prefix + "residual mode count out of range", false;
  if (std::abs(m.coefficient_step_shift) > kMaxCoefficientStepShift || m.mode_step_log2 < 1 ||
      m.mode_step_log2 > kMaxModeStepLog2)
    return error = prefix + "residual mode step out of range", false;
  // The modes cover the frames after the key frame, at least one and never past the sequence's end.
  if (key_frame_index >= h.frame_count || mode_frames == 0 || mode_frames > h.frame_count - 1 - key_frame_index ||
      mode_frames * m.mode_count * 3 > kMaxModeValues)
    return error = prefix + "residual mode frame count out of range", false;
  m.mode_frames = uint32_t(mode_frames);
  // Checked before either block is read: the modes' numbers on top of the decoder's estimate.
  const uint64_t numbers = uint64_t(h.vertex_count) * m.mode_count + mode_frames * m.mode_count * 3;
  const uint64_t memory =
      estimated_decoder_memory(h.vertex_count, h.face_count, h.max_clusters) + numbers * kBytesPerModeNumber;
  if (memory > limits.max_memory_bytes) {
    if (kind) *kind = DecodeErrorKind::kLimit;
    error = prefix + "its residual modes would need " + std::to_string(memory >> 20) + " MiB, more than the limit of " +
            std::to_string(limits.max_memory_bytes >> 20) + " MiB";
    return false;
  }
  m.mode_value_residuals.resize(size_t(mode_frames) * m.mode_count * 3);
  if (!read_svarint_block(r, chunk, "mode value", "mode values", "mode value", m.mode_value_residuals, error))
    return false;
  m.coefficient_residuals.resize(size_t(h.vertex_count) * m.mode_count);
  if (split_coefficients) return read_significance_split(r, chunk, "mode coefficient", m.coefficient_residuals, error);
  return read_svarint_block(r, chunk, "coefficient", "coefficients", "mode coefficient", m.coefficient_residuals,
                            error);
}

std::vector<uint8_t> serialize(const ResidualModesChunk& c) {
  ByteWriter w;
  w.u32(c.frame_index);
  write_residual_mode_fields(w, c.modes, c.split_coefficients);
  return w.take();
}

bool parse(const std::vector<uint8_t>& payload, const SequenceHeader& h, const DecodeLimits& limits,
           ResidualModesChunk& c, std::string& error, DecodeErrorKind* kind) {
  if (kind) *kind = DecodeErrorKind::kMalformed;
  ByteReader r(payload.data(), payload.size());
  c.frame_index = r.u32();
  if (!r.ok()) return error = "residual modes chunk is cut short", false;
  if (!read_residual_mode_fields(r, h, limits, c.frame_index, c.split_coefficients, "residual modes", c.modes, error,
                                 kind))
    return false;
  if (!r.ok()) return error = "residual modes chunk is cut short", false;
  if (!r.at_end()) return error = "residual modes chunk has bytes after its last field", false;
  return true;
}

}  // namespace ltmc::format
