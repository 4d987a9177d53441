#pragma once
// The axis-aligned bounding box of x y z positions: the encoder's anchor step (its diagonal), the
// key frame's quantisation step and the point matcher's grid (its largest extent).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace ltmc {

struct BoundingBox {
  double lo[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                  std::numeric_limits<double>::infinity()};
  double hi[3] = {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                  -std::numeric_limits<double>::infinity()};

  // xyz: 3 per position. Empty: lo = +inf, hi = −inf.
  static BoundingBox of(const std::vector<double>& xyz) {
    BoundingBox box;
    for (size_t i = 0; i + 2 < xyz.size(); i += 3)
      for (int k = 0; k < 3; ++k) box.lo[k] = std::min(box.lo[k], xyz[i + k]), box.hi[k] = std::max(box.hi[k], xyz[i + k]);
    return box;
  }
  double diagonal() const {
    double d = 0;
    for (int k = 0; k < 3; ++k) d += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    return std::sqrt(d);
  }
  // The largest side, at least `floor` (also for an empty box, whose sides are −inf).
  double largest_side(double floor) const { return std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], floor}); }
};

}  // namespace ltmc
