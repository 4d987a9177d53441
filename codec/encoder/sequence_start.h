#pragma once
// What every encoder of a sequence does before its first GOP: check the options and each frame,
// and let frame 0 decide the file's sequence header, face order and connectivity chunk. Shared by
// the whole-file encoder (encode_sequence) and the live one (LiveEncoder).
#include <cstdint>
#include <string>
#include <vector>

#include "codec/common/residual_modes.h"
#include "codec/encoder/key_frame_encoding.h"
#include "codec/encoder/sequence_encoder.h"
#include "format/sequence_header.h"

namespace ltmc {

bool check_options(const EncoderOptions& options, std::string& error);

// The largest coordinate a frame may hold, in magnitude. Far beyond any scene's scale, and below it
// every span and square the encoder and Draco form in float32 stays finite (at ±3e38, a span
// that overflowed float32 took Draco's position coder out of its tables).
constexpr double kLargestCoordinate = 1e18;

// A frame as the encoder needs it: 3 finite coordinates per vertex, within ±kLargestCoordinate.
bool check_frame(uint32_t index, const std::vector<double>& frame, uint32_t vertex_count, std::string& error);

struct SequenceStart {
  format::SequenceHeader header;
  CodedKeyFrame first_key;          // frame 0's key frame, which GOP 0 takes
  std::vector<uint32_t> faces;      // the file's face order: the first key frame's, or the input's
  uint32_t connectivity_type = 0;   // CONK or CONN
  std::vector<uint8_t> connectivity;
  CoefficientOrder coefficient_order;  // the depth-first walk (format 1.7); empty unless the GOPs may have residual modes
};

// `frame_count` 0: an open-ended file (format 1.4), whose FEND gives the count.
bool start_sequence(const EncoderOptions& options, const std::vector<uint32_t>& input_faces, uint32_t vertex_count,
                    uint32_t frame_count, const std::vector<double>& first_frame, SequenceStart& start,
                    std::string& error);

}  // namespace ltmc
