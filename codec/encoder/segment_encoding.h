#pragma once
// A sequence whose topology changes (format 1.8, spec §3.2c): each segment, a run of frames over
// one mesh, is encoded as a sequence of its own (its GOPs placed from its first frame, its own
// anchor step and texture coordinates), and the segments are joined into one file, a SEGM chunk
// where each after the first begins. A key frame resets every decoder state but the vertex map,
// and a segment that too, so a segment costs what its own file would, less that file's header,
// sequence header, seek index and final chunk, plus its SEGM (36 bytes).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "codec/encoder/sequence_encoder.h"

namespace ltmc {

struct SegmentInput {
  uint32_t first_frame = 0;  // of the whole sequence
  uint32_t frame_count = 0;
  uint32_t vertex_count = 0;
  std::vector<uint32_t> faces;  // 3 per triangle, the input's
  // 2 per corner of `faces`, the segment's texture coordinates; null or empty without.
  std::shared_ptr<const std::vector<double>> texture_coordinates;
  // > 0: the segment's anchor step (a piece of a longer segment takes the whole segment's, so that
  // pieces join without a segment at every join); 0: from its first frame.
  double anchor_step = 0;
};

// Encodes the segments, which must follow one another from frame 0, into `out`; `source` gives the
// whole sequence's frames by their index in it, each with its segment's vertex count. One
// segment gives exactly encode_sequence's file. `options.texture_coordinates` is ignored (each
// segment brings its own). The records' frame numbers are the whole sequence's; `sizes` sums the
// segments' (the container part less the bytes the join saves). False with `error` naming the
// frame at fault.
bool encode_segments(const EncoderOptions& options, const std::vector<SegmentInput>& segments, const FrameSource& source,
                     std::vector<uint8_t>& out, PartSizes& sizes, std::string& error,
                     const ProgressCallback& progress = {}, std::vector<FrameRecord>* frame_records = nullptr,
                     std::vector<GopRecord>* gop_records = nullptr);

}  // namespace ltmc
