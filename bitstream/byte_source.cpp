#include "bitstream/byte_source.h"

#include <algorithm>
#include <cerrno>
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

size_t MemorySource::read(uint8_t* dst, size_t size) {
  size_t n = std::min(size, size_ - pos_);
  if (n) std::memcpy(dst, data_ + pos_, n);
  pos_ += n;
  return n;
}

}  // namespace ltmc
