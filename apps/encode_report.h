#pragma once
// ltmc-enc --report: one JSON object with the settings, the bytes per part, the error measures
// of the decoded file, per GOP its settings, bytes and errors, and per frame its kind, cluster
// count, bytes per part and errors. A GOP whose intermediate frames share one INTG chunk (format
// 1.6) gives each frame a share of it: of each block's bytes (labels, matrices, anchors) in
// proportion to the frame's part of that block's content before compression, and of the chunk's
// own fields and overhead an equal share; the shares sum to the chunk's bytes.
#include <string>
#include <vector>

#include "codec/encoder/error_measures.h"
#include "codec/encoder/sequence_encoder.h"

namespace ltmc::app {

struct EncodeReportInput {
  std::string input, output;
  EncoderOptions options;
  uint32_t vertex_count = 0, face_count = 0, frame_count = 0;
  PartSizes sizes;
  std::vector<FrameRecord> frames;
  std::vector<GopRecord> gops;
  ErrorSummary errors;  // of the decoded file, with per-frame values
  double encode_seconds = 0;
};

std::string encode_report_json(const EncodeReportInput& report);

}  // namespace ltmc::app
