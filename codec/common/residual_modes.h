#pragma once
// Residual modes: a low-rank correction of a GOP's reconstructions. What K cluster matrices cannot
// follow (the motion inside a cluster, and the low-frequency drift it integrates into) is strongly
// correlated over a GOP, so a few temporal modes recover most of it: vertex v of intermediate
// frame t gets Σᵢ cᵢ(v) · bᵢ(t) added, with the coefficients cᵢ(v) and the mode values bᵢ(t),
// x y z per frame, both sent once per GOP. The modes are the leading right singular vectors of the
// GOP's residual trajectories (a vertex's residuals over all its intermediate frames form one row),
// so they are the best rank-r fit in the least-squares sense. Both sets travel in the RMOD chunk
// after the GOP's KEYF (spec §3.3a; inside the KEYF in format 1.2): the encoder has the whole GOP
// before it writes it.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "codec/common/coefficient_order.h"

namespace ltmc {

// Decoder side: coefficient residuals (as sent: mode by mode, position by position in `order`) to
// quantised coefficients (vertex by vertex, `modes` each). False if a coefficient leaves ±2^40.
bool reconstruct_coefficients(const std::vector<int32_t>& residuals, uint32_t modes, const CoefficientOrder& order,
                              std::vector<int64_t>& coefficients);
// Encoder side, the inverse. False if a residual leaves the signed 32-bit range.
bool coefficient_residuals(const std::vector<int64_t>& coefficients, uint32_t modes, const CoefficientOrder& order,
                           std::vector<int32_t>& residuals);

// How a GOP's KEYF says its residual modes are sent (flag bits 5 and 6, since 1.7; both clear
// before): the coefficients along the depth-first order (coefficient_order.h), the values mode by
// mode (below).
struct ModeLayout {
  bool coefficients_depth_first = false;
  bool values_by_mode = false;
};

// Mode values, 3 per mode per frame (values frame by frame). Formats 1.2–1.6: the residuals frame
// by frame too, each value predicted by constant velocity from the two frames before (zero before
// the first). `by_mode` (1.7, KEYF flag bit 6): the residuals mode by mode, x y z, frame by frame,
// each value predicted by the one of the frame before (zero before the first): a GOP's temporal
// modes oscillate, which constant velocity overshoots, and one mode's values follow each other in
// the block (at the defaults the values take 5–22 % fewer bytes). Decoder side: residuals to
// values; false if a value leaves ±2^40. Encoder side: the inverse; false if a residual leaves 32
// bits.
bool reconstruct_mode_values(const std::vector<int32_t>& residuals, uint32_t modes, bool by_mode,
                             std::vector<int64_t>& values);
bool mode_value_residuals(const std::vector<int64_t>& values, uint32_t modes, bool by_mode,
                          std::vector<int32_t>& residuals);

// The quantised coefficients as the decoder keeps them for a GOP: mode by mode, so that applying
// one mode is one pass over the vertices, and each mode in the narrowest type that holds its
// coefficients (int16, int32, else double, exact since they lie within ±2^40): a frame reads every
// coefficient once, so their size sets the speed. (Not int8, which would halve them: its pass
// converted more slowly, and crane decoded 2 % slower with its higher modes in bytes.)
class ModeCoefficients {
 public:
  // vertex_major: vertex by vertex, `modes` each (reconstruct_coefficients' output).
  void assign(const std::vector<int64_t>& vertex_major, uint32_t modes);
  // The decoder's way: reconstruct_coefficients and assign in one, holding no 64-bit copy of them
  // all. False, leaving no coefficients, if a coefficient leaves ±2^40.
  bool reconstruct(const std::vector<int32_t>& residuals, uint32_t modes, const CoefficientOrder& order);
  uint32_t modes() const { return uint32_t(columns_.size()); }
  // positions[3v + k] += Σᵢ coefficient(v, i) · scaled_values[3i + k], summed in mode order, where a
  // scaled value is the mode value times the coefficient step. `scratch` is reused memory.
  void add_to(const double* scaled_values, std::vector<double>& positions, std::vector<double>& scratch) const;

 private:
  // One mode's coefficients, vertex by vertex, in one of the three (the others empty).
  struct Column {
    std::vector<int16_t> narrow;
    std::vector<int32_t> medium;
    std::vector<double> wide;
  };
  static Column column_of(const std::vector<int64_t>& mode);
  std::vector<Column> columns_;
};

}  // namespace ltmc
