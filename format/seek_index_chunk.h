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

// A segment after the first (since 1.8, spec §3.5): the entry of its first key frame, and where its
// SEGM chunk starts (its SEGM, TEXC and connectivity come between that and the KEYF).
struct SeekSegment {
  uint32_t first_entry = 0;
  uint64_t offset = 0;
};

// `segments` is given for a segmented file (SEQH's flag), whose index lists them after the
// entries, and null for any other.
std::vector<uint8_t> serialize_seek_index(const std::vector<SeekEntry>& entries,
                                          const std::vector<SeekSegment>* segments = nullptr);
// Entries must be strictly increasing in both frame index and offset, frames below frame_count;
// segments (read only when `segments` is given) strictly increasing in first entry, from 1, each
// SEGM after the KEYF before its first entry (R16).
bool parse_seek_index(const std::vector<uint8_t>& payload, uint32_t frame_count, std::vector<SeekEntry>& entries,
                      std::string& error, std::vector<SeekSegment>* segments = nullptr);

// Finds the seek index of a complete file of `file_size` bytes without walking its chunks: the
// file must end in a FEND chunk, the sidx chunk must end where FEND starts, and both CRCs must
// match. Reads only the file's tail. False (entries empty) if there is none or it is damaged or
// implausible (the first entry not frame 0, or an offset outside [first_offset, file_size));
// the caller then walks the chunks instead. Leaves the source's position undefined.
// In a segmented file, `segments` takes its segment list (and must be given).
bool find_seek_index(ByteSource& source, uint64_t file_size, uint32_t frame_count, uint64_t first_offset,
                     std::vector<SeekEntry>& entries, std::vector<SeekSegment>* segments = nullptr);

}  // namespace ltmc::format
