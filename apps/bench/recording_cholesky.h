#pragma once
// The bench programs' view of the codec's own factorisation. The system is private to
// ReconstructionSystem, which hands it to make_sparse_cholesky's backend and to nothing else.
// recording_cholesky.cpp, linked into a bench program, defines that factory itself, so that the
// linker leaves sparse_cholesky.cpp's out of the static library (a second definition would fail
// the link, not pass silently): the matrix and the factor measured are then the decoder's,
// assembled by the codec's code, with none of its maths repeated in the bench.
#include <vector>

#include "codec/common/sparse_cholesky.h"

namespace ltmc::bench {

// What the codec's backend did with the system it was handed.
struct FactorRecording {
  bool keep_system = false;            // copy the matrix into `system` before the backend takes it
  bool capture_only = false;           // take the matrix and factor nothing (factor() then fails)
  LowerTriangle system;                // with keep_system: the matrix as the backend was given it
  double factor_seconds = 0;           // the backend's factor(): ordering, factorisation, layout
  const LdltFactor* factor = nullptr;  // the ReconstructionSystem's, renumbered to vertices after
};

// Where the factorisations write what they did; nullptr (the start): nowhere. Set it around the
// factor() of the system to be measured, on the same thread.
extern FactorRecording* factor_recording;

}  // namespace ltmc::bench
