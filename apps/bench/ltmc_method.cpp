#include "ltmc_method.h"

#include <stdexcept>

#include "bitstream/byte_source.h"
#include "codec/decoder/sequence_decoder.h"
#include "decoded_error.h"
#include "decoder_memory.h"
#include "paper_rate.h"
#include "run_timer.h"

namespace ltmc::bench {
namespace {

// Decodes every frame, as a player would (timed); throws with the decoder's message.
void decode_all(const std::vector<uint8_t>& file, uint32_t expected_frames) {
  MemorySource source(file.data(), file.size());
  SequenceDecoder decoder(source);
  if (!decoder.open()) throw std::runtime_error("LTMC decoder: " + decoder.error());
  std::vector<float> xyz;
  for (uint32_t t = 0; t < expected_frames; ++t) {
    if (decoder.next_frame(xyz) != SequenceDecoder::Status::kFrame)
      throw std::runtime_error("LTMC decoder: frame " + std::to_string(t) + ": " + decoder.error());
  }
  if (decoder.next_frame(xyz) != SequenceDecoder::Status::kEnd)
    throw std::runtime_error("LTMC decoder: the stream does not end after its frames");
}

std::string method_key(const EncoderOptions& o) {
  return "ltmc-k" + std::to_string(o.clusters) + (o.labels_per_gop ? "-gop" : "-frame");
}

}  // namespace

bool decode_ltmc_only(const std::vector<uint8_t>& file) {
  MemorySource source(file.data(), file.size());
  SequenceDecoder decoder(source);
  if (!decoder.open()) return false;
  std::vector<float> xyz;
  SequenceDecoder::Status status;
  while ((status = decoder.next_frame(xyz)) == SequenceDecoder::Status::kFrame) {
  }
  return status == SequenceDecoder::Status::kEnd;
}

MethodResult run_ltmc(const BenchSequence& sequence, const EncoderOptions& options, int encode_runs, int decode_runs,
                      DecoderMemoryProbe* probe, int probe_decoder) {
  MethodResult result;
  result.key = method_key(options);
  result.label =
      "LTMC K=" + std::to_string(options.clusters) + (options.labels_per_gop ? " labels/GOP" : " labels/frame");
  const uint32_t frames = sequence.frame_count();
  // Reads only, so the encoder may call it from several threads at once.
  FrameSource source = [&sequence](uint32_t t, std::vector<double>& positions, std::string&) {
    positions = sequence.frames[t];
    return true;
  };

  std::vector<uint8_t> file;
  PartSizes sizes;
  std::vector<double> encode_seconds;
  for (int run = 0; run < encode_runs; ++run) {
    std::string error;
    file.clear();
    sizes = PartSizes{};
    Stopwatch watch;
    if (!encode_sequence(options, sequence.faces, sequence.vertex_count, frames, source, file, sizes, error))
      throw std::runtime_error("LTMC encoder: " + error);
    encode_seconds.push_back(watch.seconds());
  }
  result.bytes = file.size();
  result.bpvf = 8.0 * double(file.size()) / sequence.vertex_frames();
  result.encode_fps = frames / median(encode_seconds);

  result.errors =
      app::measure_decoded_file(file, "LTMC decoder", source, sequence.faces, sequence.vertex_count, frames);

  std::vector<double> decode_seconds;
  for (int run = 0; run < decode_runs; ++run) {
    Stopwatch watch;
    decode_all(file, frames);
    decode_seconds.push_back(watch.seconds());
  }
  result.decode_fps = frames / median(decode_seconds);
  if (probe) result.decoder_peak_mib = double(probe->peak_kib(probe_decoder, file)) / 1024.0;

  // The paper's accounting for the same settings: Eq. 11 for each intermediate frame, and the
  // sequence's average once this file's key frames are added (the paper codes none).
  const double vf = sequence.vertex_frames();
  const uint32_t gop = options.gop_length ? options.gop_length : 1;
  const uint32_t key_frames = (frames + gop - 1) / gop;
  const PaperRate eq11 = paper_eq11_rate(options.clusters, uint32_t(sequence.faces.size() / 3), sequence.vertex_count);
  const double intermediate_share = frames ? double(frames - key_frames) / frames : 0.0;
  auto part = [&](uint64_t bytes) { return 8.0 * double(bytes) / vf; };
  result.figures = {
      {"clusters", options.clusters},
      {"gop", options.gop_length},
      {"key_qp", ltmc::key_frame_qp_of(options)},
      {"labels_per_gop", options.labels_per_gop ? 1 : 0},
      {"encoder_threads", options.threads},
      {"paper_eq11_bpvf", eq11.total()},
      {"paper_eq11_matrices_bpvf", eq11.matrices_bpvf},
      {"paper_eq11_labels_bpvf", eq11.labels_bpvf},
      {"paper_eq11_with_key_frames_bpvf", eq11.total() * intermediate_share + part(sizes.key_frames)},
      {"key_frames_bpvf", part(sizes.key_frames)},
      {"connectivity_bpvf", part(sizes.connectivity)},
      {"labels_bpvf", part(sizes.labels)},
      {"matrices_bpvf", part(sizes.matrices)},
      {"anchors_bpvf", part(sizes.anchors)},
      {"modes_bpvf", part(sizes.modes)},
      {"container_bpvf", part(sizes.container)},
      {"encode_seconds", median(encode_seconds)},
  };
  return result;
}

}  // namespace ltmc::bench
