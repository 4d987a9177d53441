#include "format/significance_split.h"

#include <limits>

#include "format/block_field.h"

namespace ltmc::format {

void write_significance_split(ByteWriter& w, const std::vector<int32_t>& residuals) {
  std::vector<uint8_t> mask((residuals.size() + 7) / 8, 0);
  ByteWriter nonzero;
  for (size_t i = 0; i < residuals.size(); ++i) {
    const int32_t value = residuals[i];
    if (value == 0) continue;
    mask[i / 8] |= uint8_t(1u << (i % 8));
    nonzero.svarint(value > 0 ? int64_t(value) - 1 : int64_t(value));  // 1 -> 0, -1 -> -1
  }
  write_block_field(w, mask);
  write_block_field(w, nonzero.take());
}

bool read_significance_split(ByteReader& r, const char* chunk, const char* what, std::vector<int32_t>& values,
                             std::string& error) {
  const std::string prefix = std::string(chunk) + ": " + what;
  const size_t count = values.size();
  std::vector<uint8_t> mask;
  if (!read_block_field(r, chunk, (std::string(what) + " mask").c_str(), (std::string(what) + " mask").c_str(),
                        (count + 7) / 8, mask, error))
    return false;
  if (mask.size() != (count + 7) / 8) return error = prefix + " mask has the wrong length", false;
  if (count % 8 != 0 && (mask.back() >> (count % 8)) != 0) return error = prefix + " mask has padding bits set", false;
  size_t set = 0;
  for (uint8_t byte : mask)
    for (; byte != 0; byte &= uint8_t(byte - 1)) ++set;  // C++17 has no std::popcount, nor MSVC the builtin
  // An svarint of a 32-bit value takes at most 5 bytes; the bound is kept at 10 as for the others.
  std::vector<uint8_t> raw;
  if (!read_block_field(r, chunk, (std::string(what) + " values").c_str(), what, set * 10, raw, error)) return false;
  ByteReader nonzero(raw.data(), raw.size());
  for (size_t i = 0; i < count; ++i) {
    if (!(mask[i / 8] >> (i % 8) & 1)) {
      values[i] = 0;
      continue;
    }
    const int64_t moved = nonzero.svarint();
    if (!nonzero.ok()) break;
    // Checked before the step back from 0, which then cannot overflow.
    if (moved < int64_t(std::numeric_limits<int32_t>::min()) || moved > int64_t(std::numeric_limits<int32_t>::max()) - 1)
      return error = prefix + " out of range", false;
    values[i] = int32_t(moved >= 0 ? moved + 1 : moved);
  }
  if (!nonzero.ok() || !nonzero.at_end())
    return error = prefix + " values do not match the mask's set bits", false;
  return true;
}

}  // namespace ltmc::format
