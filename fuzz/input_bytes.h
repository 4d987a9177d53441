#pragma once
// The bytes of a fuzz input as a stream of choices, for the targets that build their case from any
// bytes (roundtrip, encoder): taken from the input, then from splitmix64, seeded by the input's
// hash, once the input is used up, so that every input gives a whole case and similar inputs give
// similar cases.
#include <cstddef>
#include <cstdint>

#include "codec/encoder/splitmix64.h"

namespace ltmc::fuzz {

class InputBytes {
 public:
  InputBytes(const uint8_t* data, size_t size) : data_(data), size_(size) {
    uint64_t h = 0xCBF29CE484222325ull;  // FNV-1a of the whole input
    for (size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 0x100000001B3ull;
    state_ = h;
  }
  uint8_t u8() {
    if (pos_ < size_) return data_[pos_++];
    return uint8_t(splitmix64_next(state_));
  }
  uint32_t u32() { return uint32_t(u8()) | uint32_t(u8()) << 8 | uint32_t(u8()) << 16 | uint32_t(u8()) << 24; }
  uint64_t u64() { return uint64_t(u32()) | uint64_t(u32()) << 32; }
  uint32_t below(uint32_t n) { return u8() % n; }  // n <= 256
  // In [0, 1], with 16-bit resolution.
  double unit() { return double(uint32_t(u8()) | uint32_t(u8()) << 8) / 65535.0; }
  // A coordinate in [-10, 10] with 16-bit resolution.
  double coordinate() {
    int v = int(u8()) | int(u8()) << 8;
    return (double(v) / 65535.0) * 20.0 - 10.0;
  }
  // A small signed offset in [-s, s].
  double offset(double s) { return (double(u8()) / 255.0 * 2.0 - 1.0) * s; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  uint64_t state_;
};

}  // namespace ltmc::fuzz
