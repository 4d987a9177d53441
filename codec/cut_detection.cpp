#include "codec/cut_detection.h"

#include <cmath>
#include <functional>

namespace ltmc {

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
