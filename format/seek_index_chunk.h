#pragma once
// sidx: the seek index, an ancillary chunk just before FEND. For each key frame, its frame index
// and the byte offset of its KEYF chunk, so a player can jump to the GOP holding any frame. It is
// ancillary: a file cut before it still decodes front to back, and decoders that stream ignore it.
#include <cstdint>
#include <string>
#include <vector>

#include "format/container.h"

namespace ltmc::format {

constexpr uint32_t kSeekIndexChunk = fourcc('s', 'i', 'd', 'x');

struct SeekEntry {
  uint32_t frame_index = 0;
  uint64_t offset = 0;  // of the KEYF chunk's type field, from the start of the file
};

std::vector<uint8_t> serialize_seek_index(const std::vector<SeekEntry>& entries);
// Entries must be strictly increasing in both frame index and offset, frames below frame_count.
bool parse_seek_index(const std::vector<uint8_t>& payload, uint32_t frame_count, std::vector<SeekEntry>& entries,
                      std::string& error);

}  // namespace ltmc::format
