#include "format/seek_index_chunk.h"

#include <algorithm>

#include "bitstream/byte_reader.h"
#include "bitstream/byte_writer.h"
#include "bitstream/crc32c.h"

namespace ltmc::format {

// Count, then each entry as the increase over the previous one (the first over frame 0, byte 0).
// Then, in a segmented file, the segments after the first: each one's first entry as gaps, and
// the bytes from its SEGM to that entry's KEYF.
std::vector<uint8_t> serialize_seek_index(const std::vector<SeekEntry>& entries,
                                          const std::vector<SeekSegment>* segments) {
  ByteWriter w;
  w.varint(entries.size());
  SeekEntry previous;
  for (const SeekEntry& e : entries) {
    w.varint(e.frame_index - previous.frame_index);
    w.varint(e.offset - previous.offset);
    previous = e;
  }
  if (segments) {
    w.varint(segments->size());
    uint64_t next_entry = 0;
    for (const SeekSegment& segment : *segments) {
      w.varint(segment.first_entry - next_entry);
      w.varint(entries[segment.first_entry].offset - segment.offset);
      next_entry = uint64_t(segment.first_entry) + 1;
    }
  }
  return w.take();
}

bool parse_seek_index(const std::vector<uint8_t>& payload, uint32_t frame_count, std::vector<SeekEntry>& entries,
                      std::string& error, std::vector<SeekSegment>* segments) {
  ByteReader r(payload.data(), payload.size());
  uint64_t count = r.varint();
  if (!r.ok() || count > frame_count || count * 2 > r.remaining()) return error = "seek index: bad entry count", false;
  entries.resize(count);
  uint64_t frame = 0, offset = 0;
  for (uint64_t i = 0; i < count; ++i) {
    uint64_t frame_step = r.varint(), offset_step = r.varint();
    if (i > 0 && (frame_step == 0 || offset_step == 0)) return error = "seek index: entries not increasing", false;
    frame += frame_step;
    offset += offset_step;
    if (!r.ok() || frame >= frame_count || offset_step > (uint64_t(1) << 62))
      return error = "seek index: entry out of range", false;
    entries[i] = {uint32_t(frame), offset};
  }
  if (segments) {
    const uint64_t segment_count = r.varint();
    if (!r.ok() || (segment_count > 0 && segment_count >= count)) return error = "seek index: bad segment count", false;
    segments->resize(segment_count);
    uint64_t next_entry = 0;
    for (uint64_t i = 0; i < segment_count; ++i) {
      const uint64_t entry = next_entry + r.varint(), back = r.varint();
      if (!r.ok() || entry == 0 || entry >= count || back == 0 ||
          back >= entries[entry].offset - entries[entry - 1].offset)
        return error = "seek index: segment out of range", false;
      (*segments)[i] = {uint32_t(entry), entries[entry].offset - back};
      next_entry = entry + 1;
    }
  }
  if (!r.at_end()) return error = "seek index: bytes after the last entry", false;
  return true;
}

namespace {

uint32_t u32_at(const uint8_t* p) { return ByteReader(p, 4).u32(); }

bool read_at(ByteSource& source, uint64_t offset, uint8_t* dst, size_t size) {
  return source.seek(offset) && source.read(dst, size) == size;
}

}  // namespace

bool find_seek_index(ByteSource& source, uint64_t file_size, uint32_t frame_count, uint64_t first_offset,
                     std::vector<SeekEntry>& entries, std::vector<SeekSegment>* segments) {
  entries.clear();
  if (segments) segments->clear();
  if (file_size < first_offset + kFinalChunkSize + kChunkOverhead) return false;
  const uint64_t final_at = file_size - kFinalChunkSize;
  uint32_t final_count = 0;
  if (!read_final_chunk_at_end(source, file_size, final_count)) return false;
  // The sidx chunk ends at final_at; its payload holds a count and two varints (≤ 10 bytes each)
  // per entry, and as much again for the segments, so only that much of the tail can hold it.
  const uint64_t longest_chunk = kChunkOverhead + (segments ? 2 : 1) * (10 + 20 * uint64_t(frame_count));
  std::vector<uint8_t> tail(size_t(std::min<uint64_t>(longest_chunk, final_at - first_offset)));
  if (!read_at(source, final_at - tail.size(), tail.data(), tail.size())) return false;
  for (size_t length = 0; length + kChunkOverhead <= tail.size(); ++length) {
    const uint8_t* chunk = tail.data() + tail.size() - kChunkOverhead - length;
    if (u32_at(chunk) != kSeekIndexChunk || u32_at(chunk + 4) != length) continue;
    if (crc32c(0, chunk, 8 + length) != u32_at(chunk + 8 + length)) return false;
    std::string error;
    const std::vector<uint8_t> payload(chunk + 8, chunk + 8 + length);
    const uint64_t index_at = final_at - kChunkOverhead - length;
    if (!parse_seek_index(payload, frame_count, entries, error, segments) || entries.empty() ||
        entries[0].frame_index != 0 || entries[0].offset < first_offset || entries.back().offset >= index_at) {
      entries.clear();
      if (segments) segments->clear();
      return false;
    }
    return true;
  }
  return false;
}

}  // namespace ltmc::format
