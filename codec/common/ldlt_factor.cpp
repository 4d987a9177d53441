#include "codec/common/ldlt_factor.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "codec/common/avx2_clones.h"

namespace ltmc {

void LdltFactor::group_into_panels() {
  uint32_t* rows = mutable_rows();
  double* values = mutable_values();
  const uint32_t* start = column_start.data();
  auto count = [&](uint32_t j) { return start[j + 1] - start[j]; };
  // Column a + 1 joins column a's panel if a's rows are a + 1 and then exactly a + 1's rows.
  auto continues = [&](uint32_t a) {
    const uint32_t b = a + 1;
    return count(a) == count(b) + 1 && rows[start[a]] == b &&
           std::equal(rows + start[a] + 1, rows + start[a + 1], rows + start[b]);
  };
  panel_first_column.clear(), panel_value_start.clear(), panel_row_start.clear();
  std::vector<double> panel_values;  // one panel's, in the column layout
  uint32_t rows_kept = 0;
  for (uint32_t j = 0; j < n;) {
    uint32_t w = 1;
    while (w < kMaxPanelWidth && j + w < n && continues(j + w - 1)) ++w;
    const uint32_t last = j + w - 1, below = count(last);
    panel_first_column.push_back(j);
    panel_value_start.push_back(start[j]);
    panel_row_start.push_back(rows_kept);
    // Column j + c holds its w - 1 - c rows within the panel, then the `below` rows.
    panel_values.assign(values + start[j], values + start[last + 1]);
    double* out = values + start[j];
    for (uint32_t c = 0; c + 1 < w; ++c)
      for (uint32_t k = 0; k < w - 1 - c; ++k) *out++ = panel_values[start[j + c] - start[j] + k];
    for (uint32_t i = 0; i < below; ++i)
      for (uint32_t c = 0; c < w; ++c) *out++ = panel_values[start[j + c] - start[j] + (w - 1 - c) + i];
    // The rows below are the last column's; earlier panels kept fewer rows than they had, so the
    // copy moves them down (or leaves them) and never over rows still to be read.
    if (below > 0) std::memmove(rows + rows_kept, rows + start[last], size_t(below) * sizeof(uint32_t));
    rows_kept += below;
    j += w;
  }
  panel_first_column.push_back(n);
  panel_value_start.push_back(n ? start[n] : 0);
  panel_row_start.push_back(rows_kept);
  panel_first_column.shrink_to_fit(), panel_value_start.shrink_to_fit(), panel_row_start.shrink_to_fit();
  std::vector<uint32_t>().swap(column_start);
  if (!library_storage) row_index.resize(rows_kept), row_index.shrink_to_fit();
}

namespace {

// A row of the work vector: x, y, z and a pad. GCC's and Clang's vector type, so that a row's
// multiply or subtract is one instruction where the target has 256-bit vectors (AVX2) and two SSE2
// ones otherwise: the same IEEE operations, rounded the same, so the same bits either way.
typedef double Row4 __attribute__((vector_size(32)));

#define LTMC_ALWAYS_INLINE inline __attribute__((always_inline))

LTMC_ALWAYS_INLINE Row4& row(double* y, size_t r) { return *reinterpret_cast<Row4*>(y + 4 * r); }

// L z = P b for one panel of W columns from column j0, and z scaled by D⁻¹: each solved row is
// pushed into the rows below it. The rows within the panel first, column by column; then each row
// below takes the W columns' terms at once, in column order, as a column-by-column solve applies
// them one after another.
template <uint32_t W>
LTMC_ALWAYS_INLINE void forward_panel(double* y, uint32_t j0, const double* __restrict v,
                                      const uint32_t* __restrict below, uint32_t below_count,
                                      const double* __restrict diagonal) {
  Row4 z[W];
  for (uint32_t c = 0; c < W; ++c) {
    z[c] = row(y, j0 + c);
    for (uint32_t k = c + 1; k < W; ++k, ++v) row(y, j0 + k) -= *v * z[c];
    const double inverse = 1.0 / diagonal[j0 + c];
    row(y, j0 + c) = z[c] * inverse;
  }
  for (uint32_t i = 0; i < below_count; ++i, v += W) {
    Row4 t = row(y, below[i]);
    for (uint32_t c = 0; c < W; ++c) t -= v[c] * z[c];
    row(y, below[i]) = t;
  }
}

// Lᵀ x = D⁻¹ z for one panel, its last column first: each column gathers its rows within the panel
// and then those below it, ascending, one term after another as a column-by-column solve does.
// The rows below are read W times, all but the first from the cache.
template <uint32_t W>
LTMC_ALWAYS_INLINE void backward_panel(double* y, uint32_t j0, const double* __restrict v,
                                       const uint32_t* __restrict below, uint32_t below_count) {
  const double* below_values = v + W * (W - 1) / 2;
  for (uint32_t c = W; c-- > 0;) {
    Row4 s = row(y, j0 + c);
    const double* l = v + (c * (2 * W - 1 - c)) / 2;  // column c's rows within the panel
    for (uint32_t k = c + 1; k < W; ++k, ++l) s -= *l * row(y, j0 + k);
    for (uint32_t i = 0; i < below_count; ++i) s -= below_values[size_t(i) * W + c] * row(y, below[i]);
    row(y, j0 + c) = s;
  }
}

// The backward solve walks the factor's arrays from their end down, a panel (a few hundred bytes)
// at a time, ascending within it: a pattern the hardware's prefetcher does not follow, so the
// solve asks for the bytes this far ahead itself (at 169 k vertices the backward solve took 9.4 ms
// without, 5.9 ms with).
constexpr size_t kBackwardPrefetchBytes = 4096;

// Asks for the cache lines below `next` down to `distance` bytes below `from`, and not below
// `begin`, the array's start; moves `next` there. Addresses as integers: one before the array would
// not be a pointer.
template <typename T>
LTMC_ALWAYS_INLINE void prefetch_down(uintptr_t& next, const T* begin, const T* from, size_t distance) {
  const uintptr_t first = reinterpret_cast<uintptr_t>(begin), at = reinterpret_cast<uintptr_t>(from);
  const uintptr_t to = at - first > distance ? at - distance : first;
  for (; next > to; next -= 64) __builtin_prefetch(reinterpret_cast<const void*>(next - 64));
}

#define LTMC_PANEL_SWITCH(KERNEL, ...)                    \
  switch (w) {                                            \
    case 1: KERNEL<1>(__VA_ARGS__); break;                \
    case 2: KERNEL<2>(__VA_ARGS__); break;                \
    case 3: KERNEL<3>(__VA_ARGS__); break;                \
    case 4: KERNEL<4>(__VA_ARGS__); break;                \
    case 5: KERNEL<5>(__VA_ARGS__); break;                \
    case 6: KERNEL<6>(__VA_ARGS__); break;                \
    case 7: KERNEL<7>(__VA_ARGS__); break;                \
    default: KERNEL<8>(__VA_ARGS__); break;               \
  }
static_assert(LdltFactor::kMaxPanelWidth == 8, "the panel switch has a case per width");

// Built for AVX2 too (avx2_clones.h): it takes a third off the forward solve.
LTMC_AVX2_CLONES void solve_in_panels(const LdltFactor& f, double* y) {
  const uint32_t* rows = f.rows();
  const double* values = f.values();
  const uint32_t* first_column = f.panel_first_column.data();
  const uint32_t* value_start = f.panel_value_start.data();
  const uint32_t* row_start = f.panel_row_start.data();
  const double* diagonal = f.diagonal.data();
  const size_t panels = f.panel_first_column.empty() ? 0 : f.panel_first_column.size() - 1;
  for (size_t p = 0; p < panels; ++p) {
    const uint32_t j0 = first_column[p], w = first_column[p + 1] - j0;
    LTMC_PANEL_SWITCH(forward_panel, y, j0, values + value_start[p], rows + row_start[p],
                      row_start[p + 1] - row_start[p], diagonal)
  }
  uintptr_t next_value = reinterpret_cast<uintptr_t>(values + value_start[panels]);
  uintptr_t next_row = reinterpret_cast<uintptr_t>(rows + row_start[panels]);
  for (size_t p = panels; p-- > 0;) {
    prefetch_down(next_value, values, values + value_start[p], kBackwardPrefetchBytes);
    prefetch_down(next_row, rows, rows + row_start[p], kBackwardPrefetchBytes / 2);
    const uint32_t j0 = first_column[p], w = first_column[p + 1] - j0;
    LTMC_PANEL_SWITCH(backward_panel, y, j0, values + value_start[p], rows + row_start[p],
                      row_start[p + 1] - row_start[p])
  }
}

}  // namespace

// Rows of the work vector are padded to four doubles: a row is then one AVX2 vector or two aligned
// SSE2 pairs, and its offset is a plain shift of the row number.
void LdltFactor::solve3(double* b, std::vector<double>& scratch) const {
  // y's rows of 4 on 64-byte boundaries, so that no row straddles a cache line: with the vector's
  // own 16-byte alignment a seek on crane took 7 % longer, or not, by where the allocator happened
  // to put the vector.
  scratch.resize(size_t(n) * 4 + 8);
  const uintptr_t address = reinterpret_cast<uintptr_t>(scratch.data());
  double* y = reinterpret_cast<double*>((address + 63) & ~uintptr_t(63));
  for (uint32_t k = 0; k < n; ++k) {
    const double* from = b + 3 * size_t(permutation[k]);
    y[4 * k] = from[0], y[4 * k + 1] = from[1], y[4 * k + 2] = from[2], y[4 * k + 3] = 0;
  }
  solve_in_panels(*this, y);
  for (uint32_t k = 0; k < n; ++k) {
    double* to = b + 3 * size_t(permutation[k]);
    to[0] = y[4 * k], to[1] = y[4 * k + 1], to[2] = y[4 * k + 2];
  }
}

}  // namespace ltmc
