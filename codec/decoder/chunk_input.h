#pragma once
// Where the sequence decoder's chunks come from: a ChunkReader that pulls them from a source
// (pull mode, which reads the file header first), or a ChunkAssembler into which the caller
// pushes the stream in pieces of any size (push mode, whose assembler reads the file header).
#include <cstdint>
#include <memory>
#include <string>

#include "bitstream/byte_source.h"
#include "format/chunk_assembler.h"
#include "format/chunk_reader.h"
#include "format/decode_error.h"

namespace ltmc {

class ChunkInput {
 public:
  // Pull mode over `source` if it is given, else push mode.
  ChunkInput(ByteSource* source, uint32_t max_chunk_size);

  enum class Next { kChunk, kNeedData, kEnd, kError };
  // The next whole chunk. kNeedData only in push mode, while its bytes have not all arrived; kEnd
  // at a clean end of the input; kError with error() set on damage.
  Next next(format::Chunk& chunk);
  // True if no bytes follow the last chunk read (push mode: none pushed yet).
  bool at_end();
  uint64_t offset() const;  // of the input, as far as it has been read
  uint16_t minor_version() const;
  const std::string& error() const;
  format::DecodeErrorKind error_kind() const;

  ByteSource* source() const { return source_; }                 // pull mode; else null
  format::ChunkReader* reader() const { return reader_.get(); }  // pull mode; else null
  format::ChunkAssembler& assembler() { return assembler_; }     // push mode

 private:
  ByteSource* source_;
  std::unique_ptr<format::ChunkReader> reader_;
  bool file_header_read_ = false;
  format::ChunkAssembler assembler_;
};

}  // namespace ltmc
