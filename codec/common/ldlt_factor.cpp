#include "codec/common/ldlt_factor.h"

#include <cstdint>

namespace ltmc {

// Rows of the work vector are padded to four doubles: a row is then two aligned SSE2 pairs, and
// its offset is a plain shift of the row number.
void LdltFactor::solve3(double* b, std::vector<double>& scratch) const {
  // y's rows of 4 on 64-byte boundaries, so that no row straddles a cache line: the scatter below
  // is most of a frame's solve, and with the vector's own 16-byte alignment a seek on crane took
  // 7 % longer, or not, by where the allocator happened to put the vector.
  scratch.resize(size_t(n) * 4 + 8);
  const uintptr_t address = reinterpret_cast<uintptr_t>(scratch.data());
  // Plain pointers, so that the compiler knows the stores into y cannot move the factor's arrays.
  double* __restrict y = reinterpret_cast<double*>((address + 63) & ~uintptr_t(63));
  const uint32_t* __restrict start = column_start.data();
  const uint32_t* __restrict rows = this->rows();
  const double* __restrict values = this->values();
  for (uint32_t k = 0; k < n; ++k) {
    const double* from = b + 3 * size_t(permutation[k]);
    y[4 * k] = from[0], y[4 * k + 1] = from[1], y[4 * k + 2] = from[2], y[4 * k + 3] = 0;
  }
  // L z = P b, column by column: each solved row is pushed into the rows below it; then D.
  for (uint32_t j = 0; j < n; ++j) {
    const double z0 = y[4 * j], z1 = y[4 * j + 1], z2 = y[4 * j + 2], z3 = y[4 * j + 3];
    for (uint32_t p = start[j], end = start[j + 1]; p < end; ++p) {
      double* t = y + 4 * size_t(rows[p]);
      const double l = values[p];
      t[0] -= l * z0, t[1] -= l * z1, t[2] -= l * z2, t[3] -= l * z3;
    }
    const double inverse = 1.0 / diagonal[j];
    y[4 * j] = z0 * inverse, y[4 * j + 1] = z1 * inverse, y[4 * j + 2] = z2 * inverse, y[4 * j + 3] = z3 * inverse;
  }
  // Lᵀ x = D⁻¹ z, from the last row up: each row gathers the rows below it.
  for (uint32_t j = n; j-- > 0;) {
    double s0 = y[4 * j], s1 = y[4 * j + 1], s2 = y[4 * j + 2], s3 = y[4 * j + 3];
    for (uint32_t p = start[j], end = start[j + 1]; p < end; ++p) {
      const double* t = y + 4 * size_t(rows[p]);
      const double l = values[p];
      s0 -= l * t[0], s1 -= l * t[1], s2 -= l * t[2], s3 -= l * t[3];
    }
    y[4 * j] = s0, y[4 * j + 1] = s1, y[4 * j + 2] = s2, y[4 * j + 3] = s3;
  }
  for (uint32_t k = 0; k < n; ++k) {
    double* to = b + 3 * size_t(permutation[k]);
    to[0] = y[4 * k], to[1] = y[4 * k + 1], to[2] = y[4 * k + 2];
  }
}

}  // namespace ltmc
