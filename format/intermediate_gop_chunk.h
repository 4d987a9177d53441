#pragma once
// INTG (format 1.6): all the intermediate frames of a GOP in one chunk, in place of its INTFs.
// The same fields as the INTFs it replaces, but each kind in one zstd block over the whole GOP:
// the frames' headers, their label changes, their matrix residuals and their anchor residuals.
// zstd codes each kind far better over all the frames than over one frame's few dozen bytes
// (pcow at KG 0.8 %: 12 KB, 15 % of the file), and the GOP pays one chunk's overhead, not one per
// frame. The residuals go value by value, each through the GOP's frames (a matrix entry of a
// cluster, or an anchor's coordinate, in frame after frame): a value's residuals are alike from one
// frame to the next, so this order is smaller than frame by frame (spec §3.4a).
#include <cstdint>
#include <string>
#include <vector>

#include "bitstream/byte_reader.h"
#include "format/decode_error.h"
#include "format/intermediate_frame_chunk.h"
#include "format/sequence_header.h"

namespace ltmc::format {

// What the decoder may need for each matrix and anchor residual of an INTG while it reads the
// chunk and keeps it: the value, and its bytes of block content (spec §5).
constexpr uint64_t kBytesPerIntermediateValue = 16;

struct IntermediateGopChunk {
  uint32_t frame_index = 0;  // the first frame's: its KEYF's plus one
  // At least one, numbered on from frame_index; each frame's anchors_compressed is not stored.
  std::vector<IntermediateFrameChunk> frames;
};

// Where the bytes of a serialised INTG went, for the encoder's reports.
struct IntermediateGopLayout {
  size_t header_bytes = 0;  // frame_index, n, flags and the frame-header block
  size_t label_bytes = 0;   // each block with its size varint (no label block: 0)
  size_t matrix_bytes = 0;
  size_t anchor_bytes = 0;
  // Per frame: its share of each block's content before compression, in bytes.
  std::vector<size_t> label_content, matrix_content, anchor_content;
};

std::vector<uint8_t> serialize(const IntermediateGopChunk& chunk, uint32_t face_count,
                               IntermediateGopLayout* layout = nullptr);

// A parsed INTG. parse() checks the whole chunk (every count, index, label and value range that
// the bytes alone decide) and keeps the blocks' decompressed contents; next() then hands out the
// frames one at a time, so that a decoder holds the GOP's compact bytes rather than every
// frame's fields at once. Safe on untrusted input.
class IntermediateGopFrames {
 public:
  // anchor_count comes from the GOP's key frame. What the chunk holds is held to the memory that
  // the limits leave beyond estimated_decoder_memory (a kLimit failure, spec §5): the frame header
  // and label blocks' contents, and kBytesPerIntermediateValue for each residual.
  bool parse(const std::vector<uint8_t>& payload, const SequenceHeader& header, const DecodeLimits& limits,
             uint32_t anchor_count, std::string& error, DecodeErrorKind* kind = nullptr);

  uint32_t first_frame_index() const { return first_frame_index_; }
  uint32_t frame_count() const { return uint32_t(headers_.size()); }
  uint32_t frames_left() const { return uint32_t(headers_.size() - next_frame_); }
  // The next frame's fields, as the INTF of that frame would hold them. Only after a successful
  // parse() and while frames_left() > 0.
  void next(IntermediateFrameChunk& frame);
  // Drops what is left (a seek leaves the GOP).
  void clear();

 private:
  struct FrameHeader {
    bool has_label_changes = false;
    uint32_t cluster_count = 0;
  };
  // Reads the frame at the cursors and moves them on; false with `error` on labels that break a rule.
  bool read_frame(const FrameHeader& header, IntermediateFrameChunk& frame, std::string& error);
  // The residual blocks, put back in frame order.
  bool read_matrices(ByteReader& r, uint64_t values, std::string& error, DecodeErrorKind& kind);
  bool read_anchors(ByteReader& r, std::string& error, DecodeErrorKind& kind);

  uint32_t first_frame_index_ = 0;
  uint32_t face_count_ = 0;
  uint32_t anchor_count_ = 0;
  std::vector<FrameHeader> headers_;
  std::vector<uint8_t> labels_;  // the label block's content, read frame by frame
  // The residuals put back in frame order: 9k per frame, then 3A per frame.
  std::vector<int32_t> matrices_, anchors_;
  size_t label_offset_ = 0, matrix_offset_ = 0;
  size_t next_frame_ = 0;
};

}  // namespace ltmc::format
