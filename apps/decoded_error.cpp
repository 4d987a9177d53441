#include "decoded_error.h"

#include <stdexcept>

#include "bitstream/byte_source.h"
#include "codec/decoder/sequence_decoder.h"

namespace ltmc::app {

ErrorSummary measure_decoded_file(const std::vector<uint8_t>& ltmc_bytes, const std::string& name,
                                  const FrameSource& original, const std::vector<uint32_t>& faces,
                                  uint32_t vertex_count, uint32_t frame_count, const FramePairCallback& each_frame) {
  MemorySource source(ltmc_bytes.data(), ltmc_bytes.size());
  SequenceDecoder decoder(source);
  if (!decoder.open()) throw std::runtime_error(name + ": " + decoder.error());
  if (decoder.header().vertex_count != vertex_count || decoder.header().frame_count != frame_count)
    throw std::runtime_error(name + ": vertex or frame count differs from the original");
  ErrorAccumulator errors(faces);
  std::vector<float> xyz;
  std::vector<double> a, b;
  std::string error;
  for (uint32_t t = 0; t < frame_count; ++t) {
    if (decoder.next_frame(xyz) != SequenceDecoder::Status::kFrame) throw std::runtime_error(name + ": " + decoder.error());
    if (!original(t, a, error)) throw std::runtime_error(error);
    b.assign(xyz.begin(), xyz.end());
    errors.add_frame(a, b);
    if (each_frame) each_frame(t, a, b);
  }
  return errors.summary();
}

}  // namespace ltmc::app
