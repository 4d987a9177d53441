#pragma once
// Reads the container front to back from a ByteSource, one chunk at a time, without seeking:
// a decoder can start on the first bytes of a stream. Safe on untrusted input: lengths are checked
// against a limit before anything is allocated, and each chunk's CRC-32C is verified.
#include <cstdint>
#include <string>
#include <vector>

#include "bitstream/byte_source.h"
#include "format/decode_error.h"

namespace ltmc::format {

struct Chunk {
  uint32_t type = 0;
  uint64_t offset = 0;  // byte offset of the chunk's type field in the file
  std::vector<uint8_t> payload;
};

class ChunkReader {
 public:
  ChunkReader(ByteSource& source, uint32_t max_chunk_size) : source_(source), max_chunk_size_(max_chunk_size) {}

  // Checks magic and version. False with error() set on failure.
  bool read_file_header();
  // Reads the next chunk. Returns false at a clean end of data (error() empty) or on damage (error() set).
  bool next(Chunk& chunk);
  // True when the source holds no more bytes (used to reject trailing data after the final chunk).
  bool at_end();
  // Continues reading at `offset` (a chunk boundary) if the source can seek.
  bool seek(uint64_t offset);

  const std::string& error() const { return error_; }
  DecodeErrorKind error_kind() const { return error_kind_; }
  uint64_t offset() const { return offset_; }
  uint16_t minor_version() const { return minor_version_; }

 private:
  bool read_exact(uint8_t* dst, size_t size, bool& clean_end);
  bool fail(DecodeErrorKind kind, const std::string& message);

  ByteSource& source_;
  uint32_t max_chunk_size_;
  uint64_t offset_ = 0;
  uint16_t minor_version_ = 0;
  std::string error_;
  DecodeErrorKind error_kind_ = DecodeErrorKind::kNone;
};

}  // namespace ltmc::format
