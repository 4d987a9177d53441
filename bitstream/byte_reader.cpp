#include "bitstream/byte_reader.h"

#include <cstring>

#include "bitstream/byte_writer.h"

namespace ltmc {

void ByteReader::fail(const std::string& message) {
  if (error_.empty()) error_ = message;
}

bool ByteReader::need(size_t n) {
  if (!ok()) return false;
  if (size_ - pos_ < n) {
    fail("unexpected end of data");
    return false;
  }
  return true;
}

uint8_t ByteReader::u8() {
  if (!need(1)) return 0;
  return data_[pos_++];
}

uint16_t ByteReader::u16() {
  if (!need(2)) return 0;
  uint16_t v = static_cast<uint16_t>(data_[pos_] | (data_[pos_ + 1] << 8));
  pos_ += 2;
  return v;
}

uint32_t ByteReader::u32() {
  if (!need(4)) return 0;
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(data_[pos_ + i]) << (8 * i);
  pos_ += 4;
  return v;
}

uint64_t ByteReader::u64() {
  if (!need(8)) return 0;
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(data_[pos_ + i]) << (8 * i);
  pos_ += 8;
  return v;
}

float ByteReader::f32() {
  uint32_t bits = u32();
  float v;
  std::memcpy(&v, &bits, 4);
  return v;
}

double ByteReader::f64() {
  uint64_t bits = u64();
  double v;
  std::memcpy(&v, &bits, 8);
  return v;
}

uint64_t ByteReader::varint() {
  uint64_t v = 0;
  for (int i = 0; i < 10; ++i) {
    if (!need(1)) return 0;
    uint8_t b = data_[pos_++];
    if (i == 9 && b > 1) {
      fail("varint overflows 64 bits");
      return 0;
    }
    v |= static_cast<uint64_t>(b & 0x7F) << (7 * i);
    if (!(b & 0x80)) return v;
  }
  fail("varint longer than 10 bytes");
  return 0;
}

int64_t ByteReader::svarint() { return zigzag_decode(varint()); }

const uint8_t* ByteReader::bytes(size_t size) {
  if (!need(size)) return nullptr;
  const uint8_t* p = data_ + pos_;
  pos_ += size;
  return p;
}

}  // namespace ltmc
