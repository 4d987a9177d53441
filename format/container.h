#pragma once
// The outer layer of an .ltmc file (spec/ltmc-format.md §2–3): a 12-byte file header, then chunks
// of the form  type:u32  length:u32  payload[length]  crc32c:u32  until the final chunk.
#include <cstdint>
#include <string>
#include <vector>

#include "bitstream/byte_source.h"
#include "bitstream/byte_writer.h"

namespace ltmc::format {

constexpr uint8_t kMagic[8] = {0x89, 'L', 'T', 'M', 'C', '\r', '\n', 0x1A};
constexpr uint16_t kVersionMajor = 1;
// 1.8: segments, a topology that changes at key frames (SEGM); 1.7: mode coefficients in a depth-first order; 1.6: split mode coefficients, the vertex map by neighbours, a GOP's intermediate frames in one
// chunk (INTG); 1.5: texture coordinates (TEXC); 1.4: open-ended files, map deltas (spec §7)
constexpr uint16_t kVersionMinor = 8;
// The minor version a writer puts in a file. The header goes out before the encoder knows whether
// the topology will change (a live encoder), so every file is a 1.8 file; a file joined by
// ltmc-cat too, since a 1.8 decoder reads the older pieces' chunks.
constexpr uint16_t kWrittenMinorVersion = 8;
// Where the minor version lies in the file header.
constexpr size_t kMinorVersionOffset = 10;
constexpr size_t kFileHeaderSize = 12;
constexpr size_t kChunkOverhead = 12;  // type, length, CRC

// Four-character chunk types, stored as the little-endian u32 of their ASCII bytes. An upper-case
// first letter marks a chunk a decoder must understand (critical); lower-case ones may be skipped.
constexpr uint32_t fourcc(char a, char b, char c, char d) {
  return static_cast<uint32_t>(static_cast<uint8_t>(a)) | static_cast<uint32_t>(static_cast<uint8_t>(b)) << 8 |
         static_cast<uint32_t>(static_cast<uint8_t>(c)) << 16 | static_cast<uint32_t>(static_cast<uint8_t>(d)) << 24;
}
constexpr uint32_t kSequenceHeaderChunk = fourcc('S', 'E', 'Q', 'H');
constexpr uint32_t kConnectivityChunk = fourcc('C', 'O', 'N', 'N');
// Since 1.2, in CONN's place: the faces are the first key frame's (spec §3.2).
constexpr uint32_t kKeyFrameConnectivityChunk = fourcc('C', 'O', 'N', 'K');
constexpr uint32_t kKeyFrameChunk = fourcc('K', 'E', 'Y', 'F');
constexpr uint32_t kIntermediateFrameChunk = fourcc('I', 'N', 'T', 'F');
// Since 1.6: all the intermediate frames of a GOP, in place of its INTFs (spec §3.4a).
constexpr uint32_t kIntermediateGopChunk = fourcc('I', 'N', 'T', 'G');
// Since 1.3: a GOP's residual modes, right after its KEYF (spec §3.3a).
constexpr uint32_t kResidualModesChunk = fourcc('R', 'M', 'O', 'D');
constexpr uint32_t kFinalChunk = fourcc('F', 'E', 'N', 'D');

inline bool is_critical(uint32_t type) {
  char first = static_cast<char>(type & 0xFF);
  return first >= 'A' && first <= 'Z';
}
std::string chunk_name(uint32_t type);  // "KEYF", or hex for unprintable bytes

// Writers write kWrittenMinorVersion.
void write_file_header(ByteWriter& out, uint16_t minor_version);

// Checks a whole 12-byte file header (R4, R5). Returns the minor version, or false with `error`.
bool check_file_header(const uint8_t* header, uint16_t& minor_version, std::string& error, bool& wrong_version);
void write_chunk(ByteWriter& out, uint32_t type, const std::vector<uint8_t>& payload);

}  // namespace ltmc::format

namespace ltmc::format {
// FEND: the last chunk. Its payload is the number of frames the file holds (u32), which must
// equal the sequence header's frame count (unless that is 0: an open-ended file); nothing may follow it.
constexpr size_t kFinalChunkSize = 16;  // type, length 4, frame count, CRC
std::vector<uint8_t> serialize_final(uint32_t frame_count);
bool parse_final(const std::vector<uint8_t>& payload, uint32_t& frame_count);
// The frame count of the FEND chunk that ends a complete file of `file_size` bytes; false if its
// last 16 bytes are not a sound FEND chunk. (A reader that can seek learns an open-ended file's
// frame count this way before decoding it.) The source's position is left anywhere.
bool read_final_chunk_at_end(ByteSource& source, uint64_t file_size, uint32_t& frame_count);
}  // namespace ltmc::format
