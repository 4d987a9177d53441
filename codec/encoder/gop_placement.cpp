#include "codec/encoder/gop_placement.h"

#include <cmath>
#include <functional>

namespace ltmc {

std::vector<uint32_t> gop_boundaries(uint32_t frame_count, uint32_t gop_length, const std::vector<uint32_t>& cuts) {
  std::vector<uint32_t> boundaries;
  std::vector<uint32_t> segment_ends = cuts;
  segment_ends.push_back(frame_count);
  uint32_t start = 0;
  for (uint32_t end : segment_ends) {
    const uint64_t length = end - start;
    uint64_t gop_count = (length + gop_length - 1) / gop_length;
    if (gop_count > 1 && 2 * (length - (gop_count - 1) * gop_length) < gop_length) --gop_count;
    for (uint64_t g = 0; g < gop_count; ++g) boundaries.push_back(uint32_t(start + g * gop_length));
    start = end;
  }
  boundaries.push_back(frame_count);
  return boundaries;
}

double mean_edge_length(const std::vector<double>& p, const std::vector<uint32_t>& faces) {
  double sum = 0;
  for (size_t j = 0; j < faces.size(); ++j) {
    const uint32_t a = faces[j], b = faces[j - j % 3 + (j % 3 + 1) % 3];
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += (p[3 * size_t(a) + k] - p[3 * size_t(b) + k]) * (p[3 * size_t(a) + k] - p[3 * size_t(b) + k]);
    sum += std::sqrt(d2);
  }
  return faces.empty() ? 0 : sum / double(faces.size());
}

double mean_displacement(const std::vector<double>& previous, const std::vector<double>& current) {
  double sum = 0;
  for (size_t v = 0; v < current.size(); v += 3) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += (current[v + k] - previous[v + k]) * (current[v + k] - previous[v + k]);
    sum += std::sqrt(d2);
  }
  return current.empty() ? 0 : sum / double(current.size() / 3);
}

void RunningMedian::add(double value) {
  if (!upper_.empty() && value < upper_.top())
    lower_.push(value);
  else
    upper_.push(value);
  // Keep upper_ holding ceil(n / 2) values, all at least every value of lower_.
  if (lower_.size() > upper_.size()) {
    upper_.push(lower_.top());
    lower_.pop();
  } else if (upper_.size() > lower_.size() + 1) {
    lower_.push(upper_.top());
    upper_.pop();
  }
}

}  // namespace ltmc
