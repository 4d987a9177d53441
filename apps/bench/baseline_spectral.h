#pragma once
// The paper's §III spectral comparison: every frame projected onto the first coefficients of the
// key frame's Laplace–Beltrami eigenbasis and rebuilt from them.
#include "bench_types.h"

namespace ltmc::bench {

// The key frame is the sequence's first frame, as given (uncoded), as in the paper's test. The
// basis has min(coefficients, vertices / 2) functions. The rate is the paper's accounting:
// 3 × functions × 64 bits (one double per coordinate and function) per frame; the key frame is
// not counted. Encode and decode times both include the eigensolve, which a decoder must repeat
// on the key frame. Throws std::runtime_error if the eigensolver does not converge.
MethodResult run_spectral_baseline(const BenchSequence& sequence, uint32_t coefficients);

}  // namespace ltmc::bench
