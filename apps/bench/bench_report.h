#pragma once
// ltmc-bench's outputs: the table on stdout, the paper-parity lines, and the JSON object with one
// entry per method.
#include <cstdio>
#include <string>
#include <vector>

#include "bench_types.h"

namespace ltmc::bench {

struct BenchRun {
  const BenchSequence* sequence = nullptr;
  int encode_runs = 1, decode_runs = 1;
  double decoder_floor_mib = NAN;  // a child that only receives the bytes: what every peak includes
  std::vector<MethodResult> methods;
};

void print_table(const BenchRun& run, std::FILE* out);
// For each LTMC method: the paper's Eq. 11 rate for its settings beside the file's real parts.
void print_paper_parity(const BenchRun& run, std::FILE* out);
std::string to_json(const BenchRun& run);

}  // namespace ltmc::bench
