#include "codec/decoder/chunk_input.h"

namespace ltmc {

ChunkInput::ChunkInput(ByteSource* source, uint32_t max_chunk_size) : source_(source), assembler_(max_chunk_size) {
  if (source) reader_ = std::make_unique<format::ChunkReader>(*source, max_chunk_size);
}

ChunkInput::Next ChunkInput::next(format::Chunk& chunk) {
  if (reader_) {
    if (!file_header_read_) {
      if (!reader_->read_file_header()) return Next::kError;
      file_header_read_ = true;
    }
    if (reader_->next(chunk)) return Next::kChunk;
    return reader_->error().empty() ? Next::kEnd : Next::kError;
  }
  switch (assembler_.next(chunk)) {
    case format::ChunkAssembler::Result::kChunk:
      return Next::kChunk;
    case format::ChunkAssembler::Result::kNeedMore:
      return Next::kNeedData;
    case format::ChunkAssembler::Result::kEnd:
      return Next::kEnd;
    case format::ChunkAssembler::Result::kError:
      break;
  }
  return Next::kError;
}

bool ChunkInput::at_end() { return reader_ ? reader_->at_end() : !assembler_.has_pending_bytes(); }
uint64_t ChunkInput::offset() const { return reader_ ? reader_->offset() : assembler_.offset(); }
uint16_t ChunkInput::minor_version() const { return reader_ ? reader_->minor_version() : assembler_.minor_version(); }
const std::string& ChunkInput::error() const { return reader_ ? reader_->error() : assembler_.error(); }
format::DecodeErrorKind ChunkInput::error_kind() const {
  return reader_ ? reader_->error_kind() : assembler_.error_kind();
}

}  // namespace ltmc
