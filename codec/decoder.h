#pragma once
// The LTMC decoder: reads an .ltmc stream front to back and gives back frames in the input's
// vertex order as they complete. Safe on untrusted input: every failure is a status and a message
// naming the frame and byte offset, never a crash.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bitstream/byte_source.h"
#include "format/sequence_header.h"

namespace ltmc {

class SequenceDecoder {
 public:
  enum class Status { kFrame, kEnd, kError };

  explicit SequenceDecoder(ByteSource& source, const format::DecodeLimits& limits = {});
  ~SequenceDecoder();

  // Reads the file header, the sequence header and the connectivity. False with error() on failure.
  bool open();
  const format::SequenceHeader& header() const;
  const std::vector<uint32_t>& faces() const;  // 3 per triangle, the input's order

  // Decodes the next frame into xyz (3 floats per vertex). kEnd after the final chunk (and only if
  // no bytes follow it); kError with error() set on any damage.
  Status next_frame(std::vector<float>& xyz);
  uint32_t frames_decoded() const;
  const std::string& error() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace ltmc
