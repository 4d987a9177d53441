#pragma once
// The structure mutator's view of an .ltmc file (structure_mutator.h): the file header, the
// complete chunks, and whatever follows them; inside a payload, its zstd blocks. Only for
// rewriting fuzz inputs: it parses nothing a decoder would check, and writing the file back
// recomputes every chunk's length and CRC-32C, so that an edited payload passes the CRC check.
#include <zstd.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "bitstream/crc32c.h"
#include "format/container.h"

namespace ltmc::fuzz {

struct ChunkRecord {
  uint32_t type = 0;
  std::vector<uint8_t> payload;
};

struct ChunkLayout {
  std::vector<uint8_t> header;      // the first 12 bytes (all of a shorter file)
  std::vector<ChunkRecord> chunks;  // every complete chunk, in file order
  std::vector<uint8_t> tail;        // what follows the last complete chunk (a chunk cut short)
};

inline uint32_t load_le32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

inline void store_le32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = uint8_t(v >> (8 * i));
}

inline void append_le32(std::vector<uint8_t>& out, uint32_t v) {
  uint8_t bytes[4];
  store_le32(bytes, v);
  out.insert(out.end(), bytes, bytes + 4);
}

// Follows the length fields from the file header on; the first chunk that runs past the end,
// and everything after it, goes to `tail`. The stored CRCs are dropped (join_chunks rewrites them).
inline ChunkLayout split_chunks(const uint8_t* data, size_t size) {
  ChunkLayout layout;
  const size_t header_size = size < format::kFileHeaderSize ? size : format::kFileHeaderSize;
  layout.header.assign(data, data + header_size);
  size_t pos = header_size;
  while (size - pos >= format::kChunkOverhead) {
    const uint32_t length = load_le32(data + pos + 4);
    if (size - pos - format::kChunkOverhead < length) break;
    ChunkRecord chunk;
    chunk.type = load_le32(data + pos);
    chunk.payload.assign(data + pos + 8, data + pos + 8 + length);
    layout.chunks.push_back(std::move(chunk));
    pos += format::kChunkOverhead + length;
  }
  layout.tail.assign(data + pos, data + size);
  return layout;
}

// The file again, each chunk with its payload's length and a fresh CRC-32C.
inline std::vector<uint8_t> join_chunks(const ChunkLayout& layout) {
  std::vector<uint8_t> file = layout.header;
  for (const ChunkRecord& chunk : layout.chunks) {
    const size_t start = file.size();
    append_le32(file, chunk.type);
    append_le32(file, uint32_t(chunk.payload.size()));
    file.insert(file.end(), chunk.payload.begin(), chunk.payload.end());
    append_le32(file, crc32c(0, file.data() + start, file.size() - start));
  }
  file.insert(file.end(), layout.tail.begin(), layout.tail.end());
  return file;
}

// A zstd block inside a payload: either the whole payload (CONN) or a frame right behind a varint
// holding its size (every other block field, spec §3.3–3.4).
struct BlockSpan {
  size_t field_at = 0;  // where the size varint starts (== frame_at for a whole-payload block)
  size_t frame_at = 0;  // where the zstd frame starts
  size_t frame_size = 0;
};

// The varint of exactly `length` bytes ending just before `end`, if those bytes form one
// (continuation bits set on all but the last). Bits past 64 are dropped: the caller compares the
// value with a frame size, which such a varint can never match.
inline bool varint_ending_at(const std::vector<uint8_t>& bytes, size_t end, size_t length, uint64_t& value) {
  if (length == 0 || length > end || length > 10) return false;
  const size_t start = end - length;
  value = 0;
  for (size_t i = 0; i < length; ++i) {
    const uint8_t b = bytes[start + i];
    const bool last = i + 1 == length;
    if (((b & 0x80) != 0) == last) return false;
    if (7 * i < 64) value |= uint64_t(b & 0x7F) << (7 * i);
  }
  return true;
}

// Every zstd frame of `payload` whose size is given by the varint just before it (or that fills
// the payload from its first byte). A frame is recognised by its magic number and by zstd finding
// it exactly as long as the varint says, so bytes of a Draco mesh that happen to look like the
// magic are not taken for a block.
inline std::vector<BlockSpan> find_blocks(const std::vector<uint8_t>& payload) {
  static constexpr uint8_t kZstdMagic[4] = {0x28, 0xB5, 0x2F, 0xFD};
  std::vector<BlockSpan> blocks;
  size_t pos = 0;
  while (pos + 4 <= payload.size()) {
    if (payload[pos] != kZstdMagic[0] || payload[pos + 1] != kZstdMagic[1] || payload[pos + 2] != kZstdMagic[2] ||
        payload[pos + 3] != kZstdMagic[3]) {
      ++pos;
      continue;
    }
    const size_t frame_size = ZSTD_findFrameCompressedSize(payload.data() + pos, payload.size() - pos);
    bool found = false;
    if (!ZSTD_isError(frame_size)) {
      if (pos == 0 && frame_size == payload.size()) {
        blocks.push_back({0, 0, frame_size});
        found = true;
      }
      for (size_t length = 1; !found && length <= 10; ++length) {
        uint64_t value = 0;
        if (!varint_ending_at(payload, pos, length, value)) break;  // nor can a longer one
        if (value == frame_size) {
          blocks.push_back({pos - length, pos, frame_size});
          found = true;
        }
      }
    }
    pos += found ? frame_size : 1;
  }
  return blocks;
}

// The content of a block, if it records a content size of at most `max_content` bytes and
// decompresses to exactly that.
inline bool decompress_block(const std::vector<uint8_t>& payload, const BlockSpan& block, size_t max_content,
                             std::vector<uint8_t>& content) {
  const uint8_t* frame = payload.data() + block.frame_at;
  const unsigned long long declared = ZSTD_getFrameContentSize(frame, block.frame_size);
  if (declared == ZSTD_CONTENTSIZE_UNKNOWN || declared == ZSTD_CONTENTSIZE_ERROR || declared > max_content)
    return false;
  content.resize(size_t(declared));
  static ZSTD_DCtx* context = ZSTD_createDCtx();
  const size_t got = ZSTD_decompressDCtx(context, content.data(), content.size(), frame, block.frame_size);
  return !ZSTD_isError(got) && got == content.size();
}

// Puts `frame` in the block's place, with a fresh size varint (none for a whole-payload block).
inline void replace_block(std::vector<uint8_t>& payload, const BlockSpan& block, const std::vector<uint8_t>& frame) {
  std::vector<uint8_t> field;
  if (block.field_at != block.frame_at) {
    uint64_t v = frame.size();
    do {
      field.push_back(uint8_t((v & 0x7F) | (v > 0x7F ? 0x80 : 0)));
      v >>= 7;
    } while (v != 0);
  }
  field.insert(field.end(), frame.begin(), frame.end());
  const auto first = payload.begin() + ptrdiff_t(block.field_at);
  const auto last = payload.begin() + ptrdiff_t(block.frame_at + block.frame_size);
  payload.insert(payload.erase(first, last), field.begin(), field.end());
}

}  // namespace ltmc::fuzz
