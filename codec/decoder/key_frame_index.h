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
  };

  bool empty() const { return entries_.empty(); }
  size_t size() const { return entries_.size(); }
  Entry& operator[](size_t k) { return entries_[k]; }
  bool from_seek_index() const { return from_seek_index_; }

  // Takes the key frames from the seek index, if the file (of frame_count frames, its first chunk
  // after the connectivity at frames_start) ends in a sound one. False, and nothing taken, if not.
  bool read_seek_index(ByteSource& source, uint32_t frame_count, uint64_t frames_start);
  // Walks the chunks from frames_start, noting each key frame. False with `error` and its kind if
  // the chunks cannot be read or the key frames are out of order or start without a vertex map.
  bool walk(format::ChunkReader& reader, uint64_t frames_start, std::string& error, format::DecodeErrorKind& kind);
  // Reads the KEYF of entry k (from the seek index) into `chunk`; false if it is not the KEYF of
  // that frame, which means that the seek index does not describe the file.
  bool read_key_frame(size_t k, ByteSource& source, format::ChunkReader& reader, format::Chunk& chunk);

 private:
  std::vector<Entry> entries_;
  bool from_seek_index_ = false;
};

}  // namespace ltmc
