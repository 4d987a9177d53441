#pragma once
// Writes a sequence's chunks in the order of spec §2 (file header, SEQH, CONN or CONK, each GOP's
// KEYF, RMOD and INTG or INTFs, the seek index, FEND), and counts the bytes of each part as it goes.
#include <cstdint>
#include <vector>

#include "bitstream/byte_writer.h"
#include "codec/encoder/gop_encoder.h"
#include "codec/encoder/sequence_encoder.h"
#include "format/seek_index_chunk.h"
#include "format/sequence_header.h"

namespace ltmc {

class SequenceWriter {
 public:
  // `sizes` is reset; `records`, if given, is cleared and gets one record per frame.
  SequenceWriter(PartSizes& sizes, std::vector<FrameRecord>* records);

  // The file header (format::kWrittenMinorVersion), SEQH, TEXC if `texture_coordinates` is not
  // empty, and the connectivity chunk (CONN or CONK, with its payload).
  void begin(const format::SequenceHeader& header, uint32_t connectivity_type,
             const std::vector<uint8_t>& connectivity_payload, const std::vector<uint8_t>& texture_coordinates = {});
  // The next GOP's chunks; returns its record with its bytes per part and its errors (if measured)
  // filled in. `gop` is emptied.
  GopRecord add_gop(CodedGop& gop);
  // The bytes written since the last call, for a writer that sends the file as it goes (a live
  // encoder); the seek index still counts them.
  std::vector<uint8_t> take_written();
  // The seek index and FEND, then the file (what take_written() has not taken of it).
  std::vector<uint8_t> finish(uint32_t frame_count);

 private:
  void add_chunk(uint32_t type, const std::vector<uint8_t>& payload);

  ByteWriter file_;
  uint64_t taken_ = 0;  // bytes of the file already taken by take_written()
  PartSizes& sizes_;
  std::vector<FrameRecord>* records_;
  std::vector<uint32_t> previous_map_;  // the vertex map in force: a KEYF with the same one omits it
  std::vector<format::SeekEntry> seek_index_;
};

}  // namespace ltmc
