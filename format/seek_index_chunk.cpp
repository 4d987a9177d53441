#include "format/seek_index_chunk.h"

#include "bitstream/byte_reader.h"
#include "bitstream/byte_writer.h"

namespace ltmc::format {

// Count, then each entry as the increase over the previous one (the first over frame 0, byte 0).
std::vector<uint8_t> serialize_seek_index(const std::vector<SeekEntry>& entries) {
  ByteWriter w;
  w.varint(entries.size());
  SeekEntry previous;
  for (const SeekEntry& e : entries) {
    w.varint(e.frame_index - previous.frame_index);
    w.varint(e.offset - previous.offset);
    previous = e;
  }
  return w.take();
}

bool parse_seek_index(const std::vector<uint8_t>& payload, uint32_t frame_count, std::vector<SeekEntry>& entries,
                      std::string& error) {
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
  if (!r.at_end()) return error = "seek index: bytes after the last entry", false;
  return true;
}

}  // namespace ltmc::format
