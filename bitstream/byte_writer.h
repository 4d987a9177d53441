#pragma once
// Appends little-endian fixed-size values and LEB128 varints to a growing byte vector.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ltmc {

class ByteWriter {
 public:
  void u8(uint8_t v) { bytes_.push_back(v); }
  void u16(uint16_t v);
  void u32(uint32_t v);
  void u64(uint64_t v);
  void f32(float v);
  void f64(double v);
  // Unsigned LEB128: 7 bits per byte, low bits first, high bit set on all but the last byte.
  void varint(uint64_t v);
  // Signed values as zigzag (0, -1, 1, -2, ... -> 0, 1, 2, 3, ...) then varint.
  void svarint(int64_t v);
  void bytes(const void* data, size_t size);
  void bytes(const std::vector<uint8_t>& data) { bytes(data.data(), data.size()); }

  // Overwrites a u16 already written (a header field known only later).
  void set_u16(size_t offset, uint16_t v) {
    bytes_.at(offset) = uint8_t(v);
    bytes_.at(offset + 1) = uint8_t(v >> 8);
  }

  const std::vector<uint8_t>& data() const { return bytes_; }
  std::vector<uint8_t> take() {  // the bytes so far; the writer is empty after
    std::vector<uint8_t> bytes = std::move(bytes_);
    bytes_.clear();
    return bytes;
  }
  size_t size() const { return bytes_.size(); }

 private:
  std::vector<uint8_t> bytes_;
};

inline uint64_t zigzag_encode(int64_t v) { return (static_cast<uint64_t>(v) << 1) ^ static_cast<uint64_t>(v >> 63); }
inline int64_t zigzag_decode(uint64_t v) { return static_cast<int64_t>(v >> 1) ^ -static_cast<int64_t>(v & 1); }

}  // namespace ltmc
