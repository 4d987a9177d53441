#pragma once
// Tests that damage files on purpose: a file's chunks written again, each through `edit`, which
// may change a chunk or drop it (by returning false); or a file's chunks as a list, to be put
// back together in another order. CRCs are computed afresh, as an attacker's would be.
#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

#include "bitstream/byte_source.h"
#include "bitstream/byte_writer.h"
#include "format/chunk_reader.h"
#include "format/container.h"
#include "format/intermediate_frame_chunk.h"
#include "format/intermediate_gop_chunk.h"
#include "format/key_frame_chunk.h"
#include "format/sequence_header.h"

namespace ltmc::test {

template <typename Edit>
std::vector<uint8_t> rewrite_chunks(const std::vector<uint8_t>& bytes, Edit edit) {
  MemorySource source(bytes.data(), bytes.size());
  format::ChunkReader reader(source, 1u << 30);
  REQUIRE(reader.read_file_header());
  ByteWriter out;
  format::write_file_header(out, reader.minor_version());
  format::Chunk chunk;
  size_t index = 0;
  while (reader.next(chunk))
    if (edit(index++, chunk)) format::write_chunk(out, chunk.type, chunk.payload);
  return out.take();
}

// A whole file's chunks, in order.
inline std::vector<format::Chunk> chunks_of(const std::vector<uint8_t>& bytes) {
  MemorySource source(bytes.data(), bytes.size());
  format::ChunkReader reader(source, 1u << 30);
  REQUIRE(reader.read_file_header());
  std::vector<format::Chunk> chunks;
  format::Chunk chunk;
  while (reader.next(chunk)) chunks.push_back(chunk);
  REQUIRE(reader.error().empty());
  return chunks;
}

// A file of these chunks, with a header of format 1.`minor_version`.
inline std::vector<uint8_t> file_of(const std::vector<format::Chunk>& chunks, uint16_t minor_version) {
  ByteWriter out;
  format::write_file_header(out, minor_version);
  for (const format::Chunk& chunk : chunks) format::write_chunk(out, chunk.type, chunk.payload);
  return out.take();
}

// The same file with each GOP's INTG (1.6) sent as the INTFs it replaces, one per frame, as an
// encoder of 1.1 to 1.5 would have sent them (the file keeps its minor version).
inline std::vector<uint8_t> with_intermediate_frames(const std::vector<uint8_t>& bytes) {
  format::SequenceHeader header;
  uint32_t anchor_count = 0;
  std::string error;
  std::vector<format::Chunk> chunks;
  MemorySource source(bytes.data(), bytes.size());
  format::ChunkReader reader(source, 1u << 30);
  REQUIRE(reader.read_file_header());
  format::Chunk chunk;
  while (reader.next(chunk)) {
    if (chunk.type == format::kSequenceHeaderChunk) REQUIRE(format::parse(chunk.payload, {}, header, error));
    if (chunk.type == format::kKeyFrameChunk) {
      format::KeyFrameChunk key;
      REQUIRE(format::parse(chunk.payload, format::chunk_bounds(header, {}), {}, key, error));
      anchor_count = uint32_t(key.anchors.size());
    }
    if (chunk.type != format::kIntermediateGopChunk) {
      chunks.push_back(chunk);
      continue;
    }
    format::IntermediateGopFrames frames;
    INFO(error);
    REQUIRE(frames.parse(chunk.payload, format::chunk_bounds(header, {}), {}, anchor_count, error));
    while (frames.frames_left() > 0) {
      format::IntermediateFrameChunk frame;
      frames.next(frame);
      chunks.push_back({format::kIntermediateFrameChunk, 0, format::serialize(frame, header.face_count)});
    }
  }
  return file_of(chunks, reader.minor_version());
}

}  // namespace ltmc::test
