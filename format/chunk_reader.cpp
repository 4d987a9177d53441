#include "format/chunk_reader.h"

#include <cstring>

#include "bitstream/byte_reader.h"
#include "bitstream/crc32c.h"
#include "format/container.h"

namespace ltmc::format {

bool ChunkReader::fail(DecodeErrorKind kind, const std::string& message) {
  if (error_.empty()) error_ = message, error_kind_ = kind;
  return false;
}

bool ChunkReader::read_exact(uint8_t* dst, size_t size, bool& clean_end) {
  // A source may deliver fewer bytes than asked (a pipe, a network); only 0 means the end.
  size_t n = 0;
  while (n < size) {
    size_t got = source_.read(dst + n, size - n);
    if (got == 0) break;
    n += got;
  }
  offset_ += n;
  clean_end = (n == 0);
  if (n == size) return true;
  std::string source_error = source_.error();
  if (!source_error.empty()) fail(DecodeErrorKind::kIo, source_error);
  return false;
}

bool ChunkReader::read_file_header() {
  uint8_t header[kFileHeaderSize];
  bool clean_end = false;
  if (!read_exact(header, sizeof header, clean_end)) {
    if (offset_ == 0) return fail(DecodeErrorKind::kNotLtmc, "empty input, not an .ltmc file");
    return fail(DecodeErrorKind::kNotLtmc, "file shorter than the .ltmc file header");
  }
  std::string message;
  bool wrong_version = false;
  if (!check_file_header(header, minor_version_, message, wrong_version))
    return fail(wrong_version ? DecodeErrorKind::kUnsupportedVersion : DecodeErrorKind::kNotLtmc, message);
  return true;
}

bool ChunkReader::next(Chunk& chunk) {
  uint8_t head[8];
  uint64_t start = offset_;
  bool clean_end = false;
  if (!read_exact(head, sizeof head, clean_end)) {
    if (clean_end && error_.empty()) return false;
    return fail(DecodeErrorKind::kTruncated, "chunk header cut short at byte " + std::to_string(start));
  }
  ByteReader r(head, sizeof head);
  chunk.type = r.u32();
  uint32_t length = r.u32();
  chunk.offset = start;
  std::string name = chunk_name(chunk.type);
  if (length > max_chunk_size_)
    return fail(DecodeErrorKind::kLimit, name + " chunk at byte " + std::to_string(start) + " claims " +
                                             std::to_string(length) + " bytes, more than the limit of " +
                                             std::to_string(max_chunk_size_));
  chunk.payload.resize(length);
  uint8_t crc_bytes[4];
  if (!read_exact(chunk.payload.data(), length, clean_end) || !read_exact(crc_bytes, 4, clean_end))
    return fail(DecodeErrorKind::kTruncated, name + " chunk at byte " + std::to_string(start) + " is cut short");
  uint32_t stored = ByteReader(crc_bytes, 4).u32();
  uint32_t crc = crc32c(crc32c(0, head, sizeof head), chunk.payload.data(), length);
  if (crc != stored)
    return fail(DecodeErrorKind::kDamaged,
                name + " chunk at byte " + std::to_string(start) + " is damaged (CRC mismatch)");
  return true;
}

bool ChunkReader::seek(uint64_t offset) {
  if (!source_.seek(offset)) return false;
  offset_ = offset;
  error_.clear();
  error_kind_ = DecodeErrorKind::kNone;
  return true;
}

bool ChunkReader::at_end() {
  uint8_t byte;
  return source_.read(&byte, 1) == 0;
}

}  // namespace ltmc::format
