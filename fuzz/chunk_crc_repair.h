#pragma once
// Helper for the fuzz targets that read .ltmc streams. Every chunk carries a CRC-32C, so almost
// every mutation of a payload is rejected before its parser sees it. The targets therefore run
// each input twice: as it is (exercising the CRC check) and, when it differs, with the CRC of every
// complete chunk recomputed (exercising the parsers behind it).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "bitstream/crc32c.h"
#include "format/container.h"

namespace ltmc::fuzz {

// Rewrites the CRC of every whole chunk of `file` (from the file header on, following the length
// fields until one runs past the end). True if any byte changed.
inline bool repair_chunk_crcs(std::vector<uint8_t>& file) {
  auto le32 = [&](size_t at) {
    return uint32_t(file[at]) | uint32_t(file[at + 1]) << 8 | uint32_t(file[at + 2]) << 16 |
           uint32_t(file[at + 3]) << 24;
  };
  bool changed = false;
  size_t pos = format::kFileHeaderSize;
  while (pos <= file.size() && file.size() - pos >= format::kChunkOverhead) {
    const uint32_t length = le32(pos + 4);
    if (file.size() - pos - format::kChunkOverhead < length) break;
    const uint32_t crc = crc32c(0, file.data() + pos, 8 + size_t(length));
    const size_t at = pos + 8 + length;
    if (le32(at) != crc) {
      for (int i = 0; i < 4; ++i) file[at + i] = uint8_t(crc >> (8 * i));
      changed = true;
    }
    pos = at + 4;
  }
  return changed;
}

}  // namespace ltmc::fuzz
