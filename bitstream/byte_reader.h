#pragma once
// Bounds-checked reading of untrusted bytes. Every read checks what remains; an overrun or a
// malformed varint sets a sticky error, after which every read returns zero. Callers check ok()
// at unit boundaries (dav1d's habit) instead of after every field.
#include <cstddef>
#include <cstdint>
#include <string>

namespace ltmc {

class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  uint8_t u8();
  uint16_t u16();
  uint32_t u32();
  uint64_t u64();
  float f32();
  double f64();
  // LEB128 of at most 10 bytes whose value fits in 64 bits; anything else is an error.
  uint64_t varint();
  int64_t svarint();
  // Returns a pointer to the next `size` bytes and skips them, or nullptr (and the error) if fewer remain.
  const uint8_t* bytes(size_t size);

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  // Records the first error only; later ones are consequences.
  void fail(const std::string& message);

  size_t position() const { return pos_; }
  size_t remaining() const { return ok() ? size_ - pos_ : 0; }
  bool at_end() const { return pos_ == size_; }

 private:
  bool need(size_t n);

  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  std::string error_;
};

}  // namespace ltmc
