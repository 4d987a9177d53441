#pragma once
// The error measures of an .ltmc file held in memory against the frames it was made from: decodes
// it front to back and feeds every frame to an ErrorAccumulator.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "codec/encoder/error_measures.h"
#include "codec/encoder/sequence_encoder.h"

namespace ltmc::app {

// Sees each frame pair as it is measured (ltmc-eval's heatmap).
using FramePairCallback =
    std::function<void(uint32_t frame, const std::vector<double>& original, const std::vector<double>& decoded)>;

// `name` is used in error messages. Throws std::runtime_error if the file does not decode or does
// not match the original's vertex or frame count.
ErrorSummary measure_decoded_file(const std::vector<uint8_t>& ltmc_bytes, const std::string& name,
                                  const FrameSource& original, const std::vector<uint32_t>& faces,
                                  uint32_t vertex_count, uint32_t frame_count, const FramePairCallback& each_frame = {});

}  // namespace ltmc::app
