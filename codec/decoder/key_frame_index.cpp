#include "codec/decoder/key_frame_index.h"

#include "bitstream/byte_reader.h"
#include "format/container.h"
#include "format/seek_index_chunk.h"
#include "format/segment_chunk.h"

namespace ltmc {

bool KeyFrameIndex::read_seek_index(ByteSource& source, uint32_t frame_count, uint64_t frames_start,
                                    bool segmented) {
  uint64_t size = 0;
  std::vector<format::SeekEntry> entries;
  std::vector<format::SeekSegment> segments;
  if (!source.size(size) ||
      !format::find_seek_index(source, size, frame_count, frames_start, entries, segmented ? &segments : nullptr))
    return false;
  entries_.clear();
  segments_.assign(1, {format::kFileHeaderSize, 0});
  for (const format::SeekSegment& segment : segments) segments_.push_back({segment.offset, segment.first_entry});
  size_t segment = 0;
  for (size_t k = 0; k < entries.size(); ++k) {
    if (segment + 1 < segments_.size() && segments_[segment + 1].first_entry == k) ++segment;
    entries_.push_back({entries[k].frame_index, entries[k].offset, Entry::Map::kUnknown, uint32_t(segment)});
  }
  from_seek_index_ = true;
  return true;
}

bool KeyFrameIndex::walk(format::ChunkReader& reader, uint64_t frames_start, std::string& error,
                         format::DecodeErrorKind& kind) {
  entries_.clear();
  segments_.assign(1, {format::kFileHeaderSize, 0});
  from_seek_index_ = false;
  kind = format::DecodeErrorKind::kMalformed;
  if (!reader.seek(frames_start)) return error = "the input cannot seek", kind = format::DecodeErrorKind::kIo, false;
  format::Chunk chunk;
  while (reader.next(chunk)) {
    if (chunk.type == format::kFinalChunk) break;
    if (chunk.type == format::kSegmentChunk) segments_.push_back({chunk.offset, uint32_t(entries_.size())});
    if (chunk.type != format::kKeyFrameChunk) continue;
    if (chunk.payload.size() < 5)
      return error = "key frame chunk at byte " + std::to_string(chunk.offset) + " is too short", false;
    ByteReader fields(chunk.payload.data(), chunk.payload.size());
    const uint32_t frame = fields.u32();
    const bool has_map = (fields.u8() & 1) != 0;
    if (!entries_.empty() && frame <= entries_.back().frame)
      return error = "key frames out of order at byte " + std::to_string(chunk.offset), false;
    const uint32_t segment = uint32_t(segments_.size() - 1);
    if (segments_[segment].first_entry == entries_.size() && !has_map)
      return error = "the key frame at byte " + std::to_string(chunk.offset) + " starts a segment without a vertex map",
             false;
    entries_.push_back({frame, chunk.offset, has_map ? Entry::Map::kYes : Entry::Map::kNo, segment});
  }
  if (!reader.error().empty()) return error = reader.error(), kind = reader.error_kind(), false;
  if (entries_.empty() || entries_[0].frame != 0 || entries_[0].vertex_map != Entry::Map::kYes)
    return error = "the file has no usable first key frame", false;
  for (size_t i = 1; i < segments_.size(); ++i)
    if (segments_[i].first_entry <= segments_[i - 1].first_entry || segments_[i].first_entry >= entries_.size())
      return error = "the segment at byte " + std::to_string(segments_[i].offset) + " has no key frame", false;
  return true;
}

namespace {

// The first `N` bytes of the chunk at `offset` (its type, length and what follows), read before
// the chunk itself, and the source's size; false if they are not all there.
template <size_t N>
bool read_chunk_head(ByteSource& source, uint64_t offset, uint8_t (&head)[N], uint64_t& size) {
  return source.size(size) && offset + N <= size && source.seek(offset) && source.read(head, N) == N;
}

}  // namespace

bool KeyFrameIndex::segment_start_is_segment(uint32_t segment, ByteSource& source) {
  const Segment& start = segments_[segment];
  uint8_t head[12];
  uint64_t size = 0;
  if (!read_chunk_head(source, start.offset, head, size)) return false;
  ByteReader fields(head, sizeof head);
  const uint32_t type = fields.u32(), length = fields.u32(), frame = fields.u32();
  return type == format::kSegmentChunk && length == 24 && frame == entries_[start.first_entry].frame;
}

bool KeyFrameIndex::read_key_frame(size_t k, ByteSource& source, format::ChunkReader& reader, format::Chunk& chunk) {
  Entry& entry = entries_[k];
  // The chunk's header first: a stale or hostile index must not make the reader allocate for a
  // length that is not a KEYF's.
  uint8_t head[8];
  uint64_t size = 0;
  if (!read_chunk_head(source, entry.offset, head, size)) return false;
  ByteReader fields(head, sizeof head);
  const uint32_t type = fields.u32(), length = fields.u32();
  if (type != format::kKeyFrameChunk || length < 5 || size - entry.offset < format::kChunkOverhead ||
      length > size - entry.offset - format::kChunkOverhead)
    return false;
  if (!reader.seek(entry.offset) || !reader.next(chunk)) return false;
  ByteReader payload(chunk.payload.data(), chunk.payload.size());
  if (payload.u32() != entry.frame) return false;
  entry.vertex_map = (payload.u8() & 1) ? Entry::Map::kYes : Entry::Map::kNo;
  return true;
}

}  // namespace ltmc
