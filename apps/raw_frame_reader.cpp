#include "raw_frame_reader.h"

#include <cstring>

namespace ltmc::app {

RawFrameReader::Result RawFrameReader::next(std::vector<double>& xyz) {
  size_t got = 0;
  while (got < buffer_.size()) {
    const size_t n = std::fread(buffer_.data() + got, 1, buffer_.size() - got, file_);
    if (n == 0) break;
    got += n;
  }
  if (got < buffer_.size()) {
    if (std::ferror(file_)) return Result::kError;
    partial_ = got;
    return got == 0 ? Result::kEnd : Result::kPartial;
  }
  xyz.resize(buffer_.size() / 4);
  for (size_t i = 0; i < xyz.size(); ++i) {
    const uint8_t* b = &buffer_[4 * i];
    const uint32_t bits = uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
    float value;
    std::memcpy(&value, &bits, 4);
    xyz[i] = value;
  }
  return Result::kFrame;
}

}  // namespace ltmc::app
