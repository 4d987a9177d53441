#pragma once
// The paper's rate accounting (its Eq. 11): what one intermediate frame costs when every cluster
// sends a 3×3 matrix of doubles and every face a fixed-length label, without entropy coding.
#include <cstdint>

namespace ltmc::bench {

struct PaperRate {
  double matrices_bpvf = 0;  // B_M · N_C / N_V
  double labels_bpvf = 0;    // log2(N_C) · N_F / N_V
  double total() const { return matrices_bpvf + labels_bpvf; }
};

// Eq. 11, (B_M·N_C + log2(N_C)·N_F) / N_V bits per vertex per intermediate frame, with B_M = 9 × 64
// (nine doubles). Labels take ceil(log2 N_C) bits, the width of a fixed-length code; at N_C = 256 on
// crane (20000 faces, 10002 vertices) this gives the paper's 30.74.
PaperRate paper_eq11_rate(uint32_t clusters, uint32_t faces, uint32_t vertices);

// Bits of a fixed-length label among `values` choices, ceil(log2 values); 0 for one choice.
int fixed_label_bits(uint32_t values);

}  // namespace ltmc::bench
