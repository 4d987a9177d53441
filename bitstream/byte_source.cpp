#include "bitstream/byte_source.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>

namespace ltmc {

size_t StdioSource::read(uint8_t* dst, size_t size) {
  size_t total = 0;
  while (total < size) {
    size_t n = std::fread(dst + total, 1, size - total, file_);
    if (n == 0) break;
    total += n;
  }
  return total;
}

std::string StdioSource::error() const {
  if (std::ferror(file_)) return std::string("read error: ") + std::strerror(errno);
  return {};
}

bool StdioSource::seek(uint64_t offset) {
  return offset <= uint64_t(LONG_MAX) && std::fseek(file_, long(offset), SEEK_SET) == 0;
}

bool StdioSource::size(uint64_t& bytes) {
  const long here = std::ftell(file_);
  if (here < 0 || std::fseek(file_, 0, SEEK_END) != 0) return false;
  const long end = std::ftell(file_);
  const bool back = std::fseek(file_, here, SEEK_SET) == 0;
  if (end < 0 || !back) return false;
  bytes = uint64_t(end);
  return true;
}

bool MemorySource::seek(uint64_t offset) {
  if (offset > size_) return false;
  pos_ = size_t(offset);
  return true;
}

size_t MemorySource::read(uint8_t* dst, size_t size) {
  size_t n = std::min(size, size_ - pos_);
  if (n) std::memcpy(dst, data_ + pos_, n);
  pos_ += n;
  return n;
}

}  // namespace ltmc
