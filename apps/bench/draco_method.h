#pragma once
// The peer: Draco (the library) coding every frame on its own, with draco_encoder's -cl 7
// (encoding and decoding speed 3) and position quantisation qp. Draco's vertex order is undone by
// matching each input vertex to the nearest decoded point before the error is measured; the
// matching is not timed, since a Draco user gets the points in Draco's order.
#include "bench_types.h"

namespace ltmc::bench {

class DecoderMemoryProbe;

// One Draco mesh per frame; bytes is the sum of every frame's Draco bytes. encode_runs and
// decode_runs >= 1. Throws std::runtime_error if Draco fails.
MethodResult run_draco(const BenchSequence& sequence, int qp, int encode_runs, int decode_runs,
                       DecoderMemoryProbe* probe, int probe_decoder);

// Decodes frames packed as [uint32 little-endian size][Draco bytes]... ; the probe's decoder for Draco.
bool decode_draco_frames_only(const std::vector<uint8_t>& packed);

}  // namespace ltmc::bench
