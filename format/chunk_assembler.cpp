#include "format/chunk_assembler.h"

#include <cstring>

#include "bitstream/byte_reader.h"
#include "bitstream/crc32c.h"
#include "format/container.h"

namespace ltmc::format {

void ChunkAssembler::push(const uint8_t* data, size_t size) {
  if (!error_.empty() || size == 0) return;
  // Drop what was consumed once it is most of the buffer, so memory stays one chunk's worth.
  if (pos_ > 0 && pos_ >= buffer_.size() / 2) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + long(pos_));
    pos_ = 0;
  }
  buffer_.insert(buffer_.end(), data, data + size);
}

ChunkAssembler::Result ChunkAssembler::fail(DecodeErrorKind kind, const std::string& message) {
  if (error_.empty()) error_ = message, error_kind_ = kind;
  return Result::kError;
}

ChunkAssembler::Result ChunkAssembler::next(Chunk& chunk) {
  if (!error_.empty()) return Result::kError;
  const size_t available = buffer_.size() - pos_;
  const uint8_t* p = buffer_.data() + pos_;
  if (!header_done_) {
    // Reject a wrong magic as soon as its first differing byte arrives.
    size_t magic_bytes = std::min(available, sizeof kMagic);
    if (magic_bytes > 0 && std::memcmp(p, kMagic, magic_bytes) != 0)
      return fail(DecodeErrorKind::kNotLtmc, "not an .ltmc file (wrong magic number)");
    if (available < kFileHeaderSize) {
      if (!finished_) return Result::kNeedMore;
      return fail(DecodeErrorKind::kNotLtmc, available == 0 && consumed_ == 0
                                                 ? "empty input, not an .ltmc file"
                                                 : "file shorter than the .ltmc file header");
    }
    std::string message;
    bool wrong_version = false;
    if (!check_file_header(p, minor_version_, message, wrong_version))
      return fail(wrong_version ? DecodeErrorKind::kUnsupportedVersion : DecodeErrorKind::kNotLtmc, message);
    header_done_ = true;
    pos_ += kFileHeaderSize;
    consumed_ += kFileHeaderSize;
    return next(chunk);
  }
  if (available == 0) return finished_ ? Result::kEnd : Result::kNeedMore;
  if (available < 8) {
    if (!finished_) return Result::kNeedMore;
    return fail(DecodeErrorKind::kTruncated, "chunk header cut short at byte " + std::to_string(consumed_));
  }
  ByteReader r(p, 8);
  uint32_t type = r.u32();
  uint32_t length = r.u32();
  std::string name = chunk_name(type);
  if (length > max_chunk_size_)
    return fail(DecodeErrorKind::kLimit, name + " chunk at byte " + std::to_string(consumed_) + " claims " +
                                             std::to_string(length) + " bytes, more than the limit of " +
                                             std::to_string(max_chunk_size_));
  const size_t total = size_t(length) + kChunkOverhead;
  if (available < total) {
    if (!finished_) return Result::kNeedMore;
    return fail(DecodeErrorKind::kTruncated, name + " chunk at byte " + std::to_string(consumed_) + " is cut short");
  }
  uint32_t stored = ByteReader(p + 8 + length, 4).u32();
  if (crc32c(0, p, 8 + size_t(length)) != stored)
    return fail(DecodeErrorKind::kDamaged,
                name + " chunk at byte " + std::to_string(consumed_) + " is damaged (CRC mismatch)");
  chunk.type = type;
  chunk.offset = consumed_;
  chunk.payload.assign(p + 8, p + 8 + length);
  pos_ += total;
  consumed_ += total;
  return Result::kChunk;
}

}  // namespace ltmc::format
