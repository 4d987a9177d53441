#include "format/block_field.h"

#include <limits>

#include "bitstream/zstd_block.h"

namespace ltmc::format {

void write_block_field(ByteWriter& w, const std::vector<uint8_t>& content) {
  std::vector<uint8_t> block = zstd_compress_block(content, 19);
  w.varint(block.size());
  w.bytes(block);
}

bool read_block_field(ByteReader& r, const char* chunk, const char* block, const char* content_name, size_t bound,
                      std::vector<uint8_t>& content, std::string& error) {
  uint64_t size = r.varint();
  if (!r.ok() || size > r.remaining())
    return error = std::string(chunk) + ": " + block + " block past the chunk", false;
  const uint8_t* bytes = r.bytes(size);
  if (!zstd_decompress_block(bytes, size, bound, content, error))
    return error = std::string(chunk) + ": " + content_name + ": " + error, false;
  return true;
}

std::vector<uint8_t> svarint_bytes(const std::vector<int32_t>& values) {
  ByteWriter w;
  for (int32_t v : values) w.svarint(v);
  return w.take();
}

bool read_svarints(ByteReader& r, const char* chunk, const char* what, std::vector<int32_t>& values,
                   std::string& error) {
  for (auto& v : values) {
    int64_t value = r.svarint();
    if (value < std::numeric_limits<int32_t>::min() || value > std::numeric_limits<int32_t>::max())
      return error = std::string(chunk) + ": " + what + " out of range", false;
    v = int32_t(value);
  }
  return true;
}

bool read_svarint_block(ByteReader& r, const char* chunk, const char* block, const char* content_name,
                        const char* what, std::vector<int32_t>& values, std::string& error) {
  // An svarint of a 32-bit value takes at most 5 bytes; the bound is kept at 10 as the spec states.
  std::vector<uint8_t> raw;
  if (!read_block_field(r, chunk, block, content_name, values.size() * 10, raw, error)) return false;
  ByteReader content(raw.data(), raw.size());
  if (!read_svarints(content, chunk, what, values, error)) return false;
  if (!content.ok() || !content.at_end())
    return error = std::string(chunk) + ": " + block + " block has the wrong length", false;
  return true;
}

}  // namespace ltmc::format
