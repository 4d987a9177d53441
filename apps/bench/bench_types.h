#pragma once
// What ltmc-bench measures on: the frames of one sequence held in memory, and what it reports
// for each method (a codec at one setting, or one of the paper's baselines).
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "codec/encoder/error_measures.h"

namespace ltmc::bench {

struct BenchSequence {
  std::string input;
  std::vector<uint32_t> faces;  // 3 per triangle
  uint32_t vertex_count = 0;
  std::vector<std::vector<double>> frames;  // 3 per vertex each, the input's order
  uint32_t frame_count() const { return uint32_t(frames.size()); }
  double vertex_frames() const { return double(vertex_count) * double(frames.size()); }
};

struct MethodResult {
  std::string key;    // JSON key, e.g. ltmc-k256-gop, draco-qp10, spectral-1000, global-256
  std::string label;  // the table's method column
  // Coded size of the whole sequence. 0 for the baselines, whose rate is the paper's accounting.
  uint64_t bytes = 0;
  double bpvf = 0;
  bool rate_from_accounting = false;  // true: bpvf is coefficients × bits, not bytes of a file
  ErrorSummary errors;
  double encode_fps = NAN, decode_fps = NAN;  // frames per second, medians over the runs
  double decoder_peak_mib = NAN;              // a child that only decodes: wait4's ru_maxrss
  // Method-specific figures (Eq. 11 rates, rate parts, eigen-solver time, ...), in the JSON entry.
  std::vector<std::pair<std::string, double>> figures;
};

}  // namespace ltmc::bench
