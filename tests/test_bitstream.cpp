#include <catch2/catch.hpp>
#include <cstring>

#include "bitstream/byte_reader.h"
#include "bitstream/byte_writer.h"
#include "bitstream/crc32c.h"
#include "bitstream/zstd_block.h"

using namespace ltmc;

TEST_CASE("crc32c matches the published check value", "[bitstream]") {
  // RFC 3720 / iSCSI check value for "123456789".
  REQUIRE(crc32c(0, "123456789", 9) == 0xE3069283u);
  // Continuing over pieces gives the same result as one call.
  uint32_t part = crc32c(crc32c(0, "1234", 4), "56789", 5);
  REQUIRE(part == 0xE3069283u);
}

TEST_CASE("fixed-size values and varints round trip", "[bitstream]") {
  ByteWriter w;
  w.u8(0xAB);
  w.u16(0xBEEF);
  w.u32(0xDEADBEEFu);
  w.u64(0x0123456789ABCDEFull);
  w.f32(1.5f);
  w.f64(-2.25);
  const uint64_t values[] = {0, 1, 127, 128, 300, 1ull << 35, ~0ull};
  for (uint64_t v : values) w.varint(v);
  const int64_t signed_values[] = {0, -1, 1, -64, 64, INT64_MIN, INT64_MAX};
  for (int64_t v : signed_values) w.svarint(v);
  ByteReader r(w.data().data(), w.size());
  REQUIRE(r.u8() == 0xAB);
  REQUIRE(r.u16() == 0xBEEF);
  REQUIRE(r.u32() == 0xDEADBEEFu);
  REQUIRE(r.u64() == 0x0123456789ABCDEFull);
  REQUIRE(r.f32() == 1.5f);
  REQUIRE(r.f64() == -2.25);
  for (uint64_t v : values) REQUIRE(r.varint() == v);
  for (int64_t v : signed_values) REQUIRE(r.svarint() == v);
  REQUIRE(r.ok());
  REQUIRE(r.at_end());
}

TEST_CASE("values are written little-endian", "[bitstream]") {
  ByteWriter w;
  w.u32(0x04030201u);
  REQUIRE(w.data() == std::vector<uint8_t>{1, 2, 3, 4});
}

TEST_CASE("reading past the end sets a sticky error and returns zero", "[bitstream]") {
  const uint8_t bytes[] = {1, 2, 3};
  ByteReader r(bytes, sizeof bytes);
  REQUIRE(r.u16() == 0x0201);
  REQUIRE(r.u32() == 0);
  REQUIRE_FALSE(r.ok());
  REQUIRE(r.u8() == 0);  // sticky: even the byte that remains is not read
  REQUIRE(r.bytes(1) == nullptr);
}

TEST_CASE("varints longer than ten bytes or past 64 bits are rejected", "[bitstream]") {
  std::vector<uint8_t> too_long(11, 0x80);
  too_long.back() = 0;
  ByteReader a(too_long.data(), too_long.size());
  a.varint();
  REQUIRE_FALSE(a.ok());
  std::vector<uint8_t> overflow(9, 0xFF);
  overflow.push_back(0x02);
  ByteReader b(overflow.data(), overflow.size());
  b.varint();
  REQUIRE_FALSE(b.ok());
}

TEST_CASE("zstd blocks round trip and respect the output bound", "[bitstream]") {
  std::vector<uint8_t> data(10000);
  for (size_t i = 0; i < data.size(); ++i) data[i] = uint8_t(i % 7);
  std::vector<uint8_t> block = zstd_compress_block(data, 19);
  REQUIRE(block.size() < data.size());
  std::vector<uint8_t> out;
  std::string error;
  REQUIRE(zstd_decompress_block(block.data(), block.size(), data.size(), out, error));
  REQUIRE(out == data);
  REQUIRE_FALSE(zstd_decompress_block(block.data(), block.size(), data.size() - 1, out, error));
  block.push_back(0);
  REQUIRE_FALSE(zstd_decompress_block(block.data(), block.size(), data.size(), out, error));
  std::vector<uint8_t> garbage = {1, 2, 3, 4, 5};
  REQUIRE_FALSE(zstd_decompress_block(garbage.data(), garbage.size(), 100, out, error));
}

TEST_CASE("a skippable zstd frame is not a zstd block (spec §1)", "[bitstream]") {
  // Magic 0x184D2A50 (little-endian), a 4-byte frame size, then that many bytes to skip. zstd
  // itself would decompress this to nothing.
  const std::vector<uint8_t> skippable = {0x50, 0x2A, 0x4D, 0x18, 2, 0, 0, 0, 7, 7};
  std::vector<uint8_t> out;
  std::string error;
  REQUIRE_FALSE(zstd_decompress_block(skippable.data(), skippable.size(), 100, out, error));
  REQUIRE(error == "not a zstd frame");
}
