#pragma once
// sidx: the seek index, an ancillary chunk just before FEND. For each key frame, its frame index
// and the byte offset of its KEYF chunk, so a player can jump to the GOP holding any frame. It is
// ancillary: a file cut before it still decodes front to back, and decoders that stream ignore it.
#include <cstdint>
#include <string>
#include <vector>

#include "bitstream/byte_source.h"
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

// Finds the seek index of a complete file of `file_size` bytes without walking its chunks: the
// file must end in a FEND chunk, the sidx chunk must end where FEND starts, and both CRCs must
// match. Reads only the file's tail. False (entries empty) if there is none or it is damaged or
// implausible (the first entry not frame 0, or an offset outside [first_offset, file_size));
// the caller then walks the chunks instead. Leaves the source's position undefined.
bool find_seek_index(ByteSource& source, uint64_t file_size, uint32_t frame_count, uint64_t first_offset,
                     std::vector<SeekEntry>& entries);

}  // namespace ltmc::format
