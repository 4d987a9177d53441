#pragma once
// LTMC in the bench: encode the frames in memory (timed), decode the bytes from memory with
// SequenceDecoder (timed), measure the error, and set the paper's Eq. 11 rate beside the file's.
#include "bench_types.h"
#include "codec/encoder/sequence_encoder.h"

namespace ltmc::bench {

class DecoderMemoryProbe;

// encode_runs and decode_runs >= 1; the reported rates are medians. With a probe, the decoder's
// peak memory is measured in a child that only decodes (probe index `probe_decoder`). Throws
// std::runtime_error if encoding or decoding fails.
MethodResult run_ltmc(const BenchSequence& sequence, const EncoderOptions& options, int encode_runs, int decode_runs,
                      DecoderMemoryProbe* probe, int probe_decoder);

// Decodes a whole .ltmc byte stream held in memory; the probe's decoder for LTMC.
bool decode_ltmc_only(const std::vector<uint8_t>& file);

}  // namespace ltmc::bench
