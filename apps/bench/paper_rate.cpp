#include "paper_rate.h"

namespace ltmc::bench {

int fixed_label_bits(uint32_t values) {
  int bits = 0;
  while (bits < 32 && (uint64_t(1) << bits) < values) ++bits;
  return bits;
}

PaperRate paper_eq11_rate(uint32_t clusters, uint32_t faces, uint32_t vertices) {
  PaperRate rate;
  if (vertices == 0) return rate;
  rate.matrices_bpvf = 9.0 * 64.0 * double(clusters) / double(vertices);
  rate.labels_bpvf = double(fixed_label_bits(clusters)) * double(faces) / double(vertices);
  return rate;
}

}  // namespace ltmc::bench
