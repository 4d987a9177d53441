#include "format/container.h"

#include <cstdio>
#include <cstring>

#include "bitstream/byte_reader.h"
#include "bitstream/crc32c.h"

namespace ltmc::format {

std::string chunk_name(uint32_t type) {
  std::string name;
  for (int i = 0; i < 4; ++i) {
    char c = static_cast<char>((type >> (8 * i)) & 0xFF);
    if (c < 0x20 || c > 0x7E) {
      char hex[16];
      std::snprintf(hex, sizeof hex, "0x%08X", type);
      return hex;
    }
    name += c;
  }
  return name;
}

void write_file_header(ByteWriter& out, uint16_t minor_version) {
  out.bytes(kMagic, sizeof kMagic);
  out.u16(kVersionMajor);
  out.u16(minor_version);
}

bool check_file_header(const uint8_t* header, uint16_t& minor_version, std::string& error, bool& wrong_version) {
  wrong_version = false;
  if (std::memcmp(header, kMagic, sizeof kMagic) != 0) return error = "not an .ltmc file (wrong magic number)", false;
  uint16_t major = uint16_t(header[8] | header[9] << 8);
  minor_version = uint16_t(header[10] | header[11] << 8);
  if (major == kVersionMajor) return true;
  wrong_version = true;
  error = "format version " + std::to_string(major) + "." + std::to_string(minor_version) +
          " is not supported (this decoder reads version " + std::to_string(kVersionMajor) + ")";
  return false;
}

void write_chunk(ByteWriter& out, uint32_t type, const std::vector<uint8_t>& payload) {
  ByteWriter head;
  head.u32(type);
  head.u32(static_cast<uint32_t>(payload.size()));
  uint32_t crc = crc32c(0, head.data().data(), head.size());
  crc = crc32c(crc, payload.data(), payload.size());
  out.bytes(head.data());
  out.bytes(payload);
  out.u32(crc);
}

}  // namespace ltmc::format

namespace ltmc::format {

std::vector<uint8_t> serialize_final(uint32_t frame_count) {
  ByteWriter w;
  w.u32(frame_count);
  return w.take();
}

bool parse_final(const std::vector<uint8_t>& payload, uint32_t& frame_count) {
  if (payload.size() != 4) return false;
  frame_count =
      uint32_t(payload[0]) | uint32_t(payload[1]) << 8 | uint32_t(payload[2]) << 16 | uint32_t(payload[3]) << 24;
  return true;
}

bool read_final_chunk_at_end(ByteSource& source, uint64_t file_size, uint32_t& frame_count) {
  uint8_t chunk[kFinalChunkSize];
  if (file_size < kFinalChunkSize || !source.seek(file_size - kFinalChunkSize) ||
      source.read(chunk, sizeof chunk) != sizeof chunk)
    return false;
  ByteReader fields(chunk, sizeof chunk);
  const uint32_t type = fields.u32(), length = fields.u32();
  frame_count = fields.u32();
  const uint32_t crc = fields.u32();
  return type == kFinalChunk && length == 4 && crc32c(0, chunk, 12) == crc;
}

}  // namespace ltmc::format
