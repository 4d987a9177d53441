#pragma once
// Fields shared by the frame chunks: a zstd block behind its varint byte count, and runs of
// svarint residuals. Error messages start with the chunk's name ("key frame: ", …).
#include <cstdint>
#include <string>
#include <vector>

#include "bitstream/byte_reader.h"
#include "bitstream/byte_writer.h"

namespace ltmc::format {

// A varint byte count, then a zstd block (level 19) of `content`.
void write_block_field(ByteWriter& w, const std::vector<uint8_t>& content);
// Reads a block field whose content holds at most `bound` bytes. Errors name the block
// ("<chunk>: matrix block past the chunk") or its content ("<chunk>: matrices: " and zstd's message).
bool read_block_field(ByteReader& r, const char* chunk, const char* block, const char* content_name, size_t bound,
                      std::vector<uint8_t>& content, std::string& error);

std::vector<uint8_t> svarint_bytes(const std::vector<int32_t>& values);
// values.size() svarints, each within the signed 32-bit range ("<chunk>: <what> out of range").
bool read_svarints(ByteReader& r, const char* chunk, const char* what, std::vector<int32_t>& values,
                   std::string& error);
// A block field holding exactly values.size() svarints ("<chunk>: <block> block has the wrong length").
bool read_svarint_block(ByteReader& r, const char* chunk, const char* block, const char* content_name,
                        const char* what, std::vector<int32_t>& values, std::string& error);

}  // namespace ltmc::format
