#pragma once
// Where a file's key frames are, for seeking: from its seek index (sidx, spec §3.7) when the file
// ends in a sound one, else from one walk over its chunk headers, which needs no index and so also
// serves files written without one or with a damaged one. Whether a key frame carries a vertex map
// is known after a walk; from the index, only once its chunk has been read.
#include <cstdint>
#include <string>
#include <vector>

#include "bitstream/byte_source.h"
#include "format/chunk_reader.h"
#include "format/decode_error.h"

namespace ltmc {

class KeyFrameIndex {
 public:
  struct Entry {
    uint32_t frame;
    uint64_t offset;
    enum class Map : uint8_t { kUnknown, kYes, kNo } vertex_map;
    uint32_t segment = 0;  // the segment the key frame is in (format 1.8), 0 in a file of one topology
  };

  bool empty() const { return entries_.empty(); }
  size_t size() const { return entries_.size(); }
  Entry& operator[](size_t k) { return entries_[k]; }
  bool from_seek_index() const { return from_seek_index_; }
  // Segments (format 1.8): segment 0 starts at the file's SEQH, each later one at its SEGM.
  size_t segment_count() const { return segments_.size(); }
  uint64_t segment_offset(uint32_t segment) const { return segments_[segment].offset; }
  uint32_t segment_first_entry(uint32_t segment) const { return segments_[segment].first_entry; }

  // Takes the key frames from the seek index, if the file (of frame_count frames, its first chunk
  // after the connectivity at frames_start; `segmented` as its SEQH says) ends in a sound one.
  // False, and nothing taken, if not.
  bool read_seek_index(ByteSource& source, uint32_t frame_count, uint64_t frames_start, bool segmented);
  // Walks the chunks from frames_start, noting each key frame and segment. False with `error` and
  // its kind if the chunks cannot be read or the key frames are out of order or start without a
  // vertex map.
  bool walk(format::ChunkReader& reader, uint64_t frames_start, std::string& error, format::DecodeErrorKind& kind);
  // Whether a SEGM of the segment's first frame starts where the index says segment `segment`
  // (after the first) starts: read before the chunk itself, so that a stale or hostile index
  // makes the reader neither fail nor allocate for a length that is not a SEGM's.
  bool segment_start_is_segment(uint32_t segment, ByteSource& source);
  // Reads the KEYF of entry k (from the seek index) into `chunk`; false if it is not the KEYF of
  // that frame, which means that the seek index does not describe the file.
  bool read_key_frame(size_t k, ByteSource& source, format::ChunkReader& reader, format::Chunk& chunk);

 private:
  struct Segment {
    uint64_t offset;
    uint32_t first_entry;
  };
  std::vector<Entry> entries_;
  std::vector<Segment> segments_;
  bool from_seek_index_ = false;
};

}  // namespace ltmc
