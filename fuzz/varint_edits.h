#pragma once
// The values and varint edits of the structure mutator (structure_mutator.h): its random numbers,
// varints on the edges of what the parsers accept, varints written canonically or not, and a
// varint's value nudged.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "bitstream/byte_writer.h"
#include "codec/encoder/splitmix64.h"

namespace ltmc::fuzz {

class MutationRandom {
 public:
  explicit MutationRandom(unsigned seed) : state_(0x4C544D43ull << 32 ^ seed) {}
  uint64_t next() { return splitmix64_next(state_); }
  size_t below(size_t n) { return n == 0 ? 0 : size_t(next() % n); }
  bool one_in(size_t n) { return below(n) == 0; }
  template <typename T, size_t N>
  T pick(const T (&values)[N]) {
    return values[below(N)];
  }

 private:
  uint64_t state_;
};

// Varints that sit on the edges of what the parsers accept: 7-bit and 32-bit boundaries, the
// ±2^40 bound on quantised values (as zigzag codes), and the zigzag codes of INT32/INT64 MIN and MAX.
constexpr uint64_t kExtremeVarints[] = {
    0,
    1,
    2,
    3,
    0x7F,
    0x80,
    0xFF,
    0x3FFF,
    0x4000,
    0xFFFF,
    0x10000,
    0x7FFFFFFF,
    0x80000000,
    0xFFFFFFFEull,  // zigzag(INT32_MAX)
    0xFFFFFFFFull,  // zigzag(INT32_MIN)
    0x100000000ull,
    0x100000001ull,
    1ull << 40,
    (1ull << 41) - 1,  // zigzag(-2^40)
    1ull << 41,        // zigzag(2^40)
    (1ull << 41) + 1,  // zigzag(-2^40 - 1)
    (1ull << 41) + 2,  // zigzag(2^40 + 1)
    0x7FFFFFFFFFFFFFFFull,
    0x8000000000000000ull,
    0xFFFFFFFFFFFFFFFEull,  // zigzag(INT64_MAX)
    0xFFFFFFFFFFFFFFFFull,  // zigzag(INT64_MIN)
};

inline void append_varint(std::vector<uint8_t>& out, uint64_t v) {
  do {
    out.push_back(uint8_t((v & 0x7F) | (v > 0x7F ? 0x80 : 0)));
    v >>= 7;
  } while (v != 0);
}

// The byte ranges of a run of varints: each ends at the first byte without its continuation bit
// (or at the end of the bytes). Block contents that hold other things (label masks) split too.
inline std::vector<std::pair<size_t, size_t>> varint_ranges(const std::vector<uint8_t>& bytes) {
  std::vector<std::pair<size_t, size_t>> ranges;
  size_t pos = 0;
  while (pos < bytes.size()) {
    size_t end = pos;
    while (end < bytes.size() && (bytes[end] & 0x80) != 0) ++end;
    if (end < bytes.size()) ++end;
    ranges.push_back({pos, end});
    pos = end;
  }
  return ranges;
}

inline uint64_t varint_value(const std::vector<uint8_t>& bytes, size_t begin, size_t end) {
  uint64_t value = 0;
  for (size_t i = begin; i < end && 7 * (i - begin) < 64; ++i) value |= uint64_t(bytes[i] & 0x7F) << (7 * (i - begin));
  return value;
}

// A varint of `value`, canonical or not: padded with 0x80 bytes to at most 10 (valid), overlong
// (11 to 16 bytes, R1), or a 10-byte one whose value needs more than 64 bits (R1).
inline std::vector<uint8_t> encode_varint(MutationRandom& random, uint64_t value, bool canonical) {
  std::vector<uint8_t> bytes;
  append_varint(bytes, value);
  if (canonical) return bytes;
  const size_t kind = random.below(4);
  if (kind == 3) {
    bytes.assign(9, 0xFF);
    bytes.push_back(uint8_t(2 + random.below(0x7E)));
    return bytes;
  }
  const size_t length =
      kind < 2 ? bytes.size() + 1 + random.below(10 - std::min<size_t>(bytes.size(), 9)) : 11 + random.below(6);
  while (bytes.size() < length) {
    bytes.back() |= 0x80;
    bytes.push_back(0);
  }
  return bytes;
}

// The value nudged: as a zigzag code (the signed residuals) or as an unsigned count.
inline uint64_t nudge(MutationRandom& random, uint64_t value) {
  const uint64_t small = 1 + random.below(16);
  if (random.one_in(2)) {
    const uint64_t s = uint64_t(zigzag_decode(value));
    uint64_t t = s;
    switch (random.below(6)) {
      case 0:
        t = s + 1;
        break;
      case 1:
        t = s - 1;
        break;
      case 2:
        t = s + small;
        break;
      case 3:
        t = s - small;
        break;
      case 4:
        t = 0 - s;
        break;
      default:
        t = s << 1;
        break;
    }
    return zigzag_encode(int64_t(t));
  }
  switch (random.below(5)) {
    case 0:
      return value + 1;
    case 1:
      return value - 1;
    case 2:
      return value + small;
    case 3:
      return value << 1;
    default:
      return value ^ (1ull << random.below(64));
  }
}

}  // namespace ltmc::fuzz
