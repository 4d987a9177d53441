#include "codec/decoder/vertex_normals.h"

#include <algorithm>
#include <cmath>

namespace ltmc {

void vertex_normals(const float* xyz, uint32_t vertex_count, const uint32_t* faces, size_t face_count, float* normals) {
  std::fill(normals, normals + 3 * size_t{vertex_count}, 0.0f);
  for (size_t t = 0; t < face_count; ++t) {
    const float* a = xyz + 3 * size_t{faces[3 * t]};
    const float* b = xyz + 3 * size_t{faces[3 * t + 1]};
    const float* c = xyz + 3 * size_t{faces[3 * t + 2]};
    const double cb[3] = {double{c[0]} - b[0], double{c[1]} - b[1], double{c[2]} - b[2]};
    const double ab[3] = {double{a[0]} - b[0], double{a[1]} - b[1], double{a[2]} - b[2]};
    const double n[3] = {cb[1] * ab[2] - cb[2] * ab[1], cb[2] * ab[0] - cb[0] * ab[2], cb[0] * ab[1] - cb[1] * ab[0]};
    for (uint32_t corner = 0; corner < 3; ++corner) {
      float* sum = normals + 3 * size_t{faces[3 * t + corner]};
      for (int k = 0; k < 3; ++k) sum[k] = static_cast<float>(double{sum[k]} + n[k]);
    }
  }
  for (size_t v = 0; v < vertex_count; ++v) {
    float* n = normals + 3 * v;
    double length = std::sqrt(double{n[0]} * n[0] + double{n[1]} * n[1] + double{n[2]} * n[2]);
    if (length == 0) length = 1;
    for (int k = 0; k < 3; ++k) n[k] = static_cast<float>(n[k] / length);
  }
}

}  // namespace ltmc
