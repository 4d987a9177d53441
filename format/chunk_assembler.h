#pragma once
// The push side of the container: bytes arrive in pieces of any size (a network, a player's
// download), and whole chunks come out as soon as their last byte is in. Same checks as
// ChunkReader: magic and version, length limit before buffering, CRC-32C.
#include <cstdint>
#include <string>
#include <vector>

#include "format/chunk_reader.h"

namespace ltmc::format {

class ChunkAssembler {
 public:
  enum class Result { kChunk, kNeedMore, kEnd, kError };

  explicit ChunkAssembler(uint32_t max_chunk_size) : max_chunk_size_(max_chunk_size) {}

  void push(const uint8_t* data, size_t size);
  // No more bytes will come: a partial chunk then becomes an error, no bytes at all a clean end.
  void finish() { finished_ = true; }
  // The file header is checked on the first call. kNeedMore: push more bytes (not an error).
  Result next(Chunk& chunk);
  bool has_pending_bytes() const { return pos_ < buffer_.size(); }

  const std::string& error() const { return error_; }
  DecodeErrorKind error_kind() const { return error_kind_; }
  uint64_t offset() const { return consumed_; }  // bytes of the stream consumed so far
  uint16_t minor_version() const { return minor_version_; }

 private:
  Result fail(DecodeErrorKind kind, const std::string& message);

  uint32_t max_chunk_size_;
  std::vector<uint8_t> buffer_;
  size_t pos_ = 0;         // first unconsumed byte in buffer_
  uint64_t consumed_ = 0;  // stream offset of buffer_[pos_]
  bool header_done_ = false, finished_ = false;
  uint16_t minor_version_ = 0;
  std::string error_;
  DecodeErrorKind error_kind_ = DecodeErrorKind::kNone;
};

}  // namespace ltmc::format
