#pragma once
// zstd compression of one self-contained block (a zstd frame with its content size recorded).
// Decompression is bounded: the caller states the most bytes it accepts, so a hostile block cannot
// make the decoder allocate more than the format allows.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ltmc {

// Deterministic for the same input and level (single-threaded zstd).
std::vector<uint8_t> zstd_compress_block(const std::vector<uint8_t>& data, int level);

// Decompresses `size` bytes holding exactly one zstd frame. Returns false and sets `error` if the frame
// is damaged, does not record its content size, would exceed `max_output` bytes, or is followed by extra bytes.
// The content size that a zstd frame's header records, read without decompressing it (so that a caller
// can hold a block to a memory budget first). False if `data` does not start with such a header.
bool zstd_block_content_size(const uint8_t* data, size_t size, uint64_t& content_size);

bool zstd_decompress_block(const uint8_t* data, size_t size, size_t max_output, std::vector<uint8_t>& out,
                           std::string& error);

}  // namespace ltmc
