#include "codec/encoder/point_matching.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "codec/encoder/bounding_box.h"

namespace ltmc {

std::vector<uint32_t> match_points(const std::vector<double>& positions, const std::vector<float>& points,
                                   double radius) {
  const size_t n = positions.size() / 3, m = points.size() / 3;
  const BoundingBox box = BoundingBox::of(positions);
  double lo[3] = {box.lo[0], box.lo[1], box.lo[2]};
  // Cells no smaller than the radius (so neighbours cover it) and few enough per axis that the
  // cell coordinates fit the key's 21 bits, whatever the extent of the points.
  double extent = box.largest_side(0.0);
  const double cell = std::max({radius, extent / 1e6, std::numeric_limits<double>::min()});
  for (int k = 0; k < 3; ++k) lo[k] -= 2 * cell;
  auto cell_of = [&](double x, double y, double z) {
    auto c = [&](double v, int k) {
      double index = std::floor((v - lo[k]) / cell);
      return int64_t(std::clamp(std::isfinite(index) ? index : 0.0, 1.0, double((1 << 21) - 2)));
    };
    return std::array<int64_t, 3>{c(x, 0), c(y, 1), c(z, 2)};
  };
  auto key = [](int64_t a, int64_t b, int64_t c) { return uint64_t(a) << 42 | uint64_t(b) << 21 | uint64_t(c); };
  std::vector<std::pair<uint64_t, uint32_t>> cells(m);
  for (size_t p = 0; p < m; ++p) {
    auto c = cell_of(points[3 * p], points[3 * p + 1], points[3 * p + 2]);
    cells[p] = {key(c[0], c[1], c[2]), uint32_t(p)};
  }
  std::sort(cells.begin(), cells.end());
  std::vector<uint32_t> map(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const double* x = &positions[3 * i];
    auto c = cell_of(x[0], x[1], x[2]);
    double best = radius * radius;
    uint32_t best_point = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          uint64_t k = key(c[0] + dx, c[1] + dy, c[2] + dz);
          auto it = std::lower_bound(cells.begin(), cells.end(), std::make_pair(k, uint32_t(0)));
          for (; it != cells.end() && it->first == k; ++it) {
            const float* q = &points[3 * it->second];
            double d = 0;
            for (int a = 0; a < 3; ++a) d += (x[a] - q[a]) * (x[a] - q[a]);
            if (d < best || (d == best && (best_point == 0 || it->second + 1 < best_point))) {
              best = d;
              best_point = it->second + 1;
            }
          }
        }
    map[i] = best_point;
  }
  return map;
}

}  // namespace ltmc
