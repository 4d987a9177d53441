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
#include <Eigen/Dense>
#include <cstdint>
#include <vector>

namespace ltmc {

// For each vertex, its neighbours (vertices sharing a face with it) of lower index, which the
// decoder has decoded before it: a coefficient is predicted from theirs (spec §3.3).
struct LowerNeighbours {
  std::vector<uint32_t> start;  // vertex_count + 1 offsets into index
  std::vector<uint32_t> index;  // ascending within each vertex
  static LowerNeighbours of(const std::vector<uint32_t>& faces, uint32_t vertex_count);
};

// A coefficient's prediction (spec §3.3): the mean of its lower neighbours' quantised coefficients
// of mode i (q vertex by vertex, `modes` each), rounded half away from zero, in integers.
int64_t predicted_coefficient(const std::vector<int64_t>& q, uint32_t modes, const LowerNeighbours& n, uint32_t v,
                              uint32_t i);

// Decoder side: coefficient residuals (as sent: mode by mode, vertex by vertex) to quantised
// coefficients (vertex by vertex, `modes` each). False if a coefficient leaves ±2^40.
bool reconstruct_coefficients(const std::vector<int32_t>& residuals, uint32_t modes, const LowerNeighbours& neighbours,
                              std::vector<int64_t>& coefficients);
// Encoder side, the inverse. False if a residual leaves the signed 32-bit range.
bool coefficient_residuals(const std::vector<int64_t>& coefficients, uint32_t modes,
                           const LowerNeighbours& neighbours, std::vector<int32_t>& residuals);

// Mode values, 3 per mode per frame, are predicted by constant velocity from the two frames before
// (zero before the first). Decoder side: residuals to values (same layout, frame by frame); false
// if a value leaves ±2^40. Encoder side: the inverse; false if a residual leaves 32 bits.
bool reconstruct_mode_values(const std::vector<int32_t>& residuals, uint32_t modes, std::vector<int64_t>& values);
bool mode_value_residuals(const std::vector<int64_t>& values, uint32_t modes, std::vector<int32_t>& residuals);

struct QuantisedModes {
  uint32_t modes = 0;                        // 0: the residuals are (numerically) zero
  std::vector<int64_t> coefficients;         // vertex by vertex, `modes` each, in coefficient steps
  std::vector<int64_t> values;               // frame by frame, 3 per mode (x y z), in 2^-mode_step_log2
};

struct ModeFitOptions {
  uint32_t modes = 16;          // at most this many
  double coefficient_step = 0;  // absolute
  int mode_step_log2 = 7;
  // Coefficients within 0.5 + dead_zone steps of their prediction (the lower neighbours' mean)
  // take the prediction: fewer bits, and the quantisation error is smooth over the surface
  // instead of white, which the normals notice less.
  double dead_zone = 0;
  // Modes whose energy (the eigenvalue: the sum of squared coefficients over the vertices) is
  // below this many squared coefficient steps per vertex are left out.
  double min_energy_per_vertex = 0;
};

// Encoder side (residual_mode_fit.cpp). Fits the modes to `residuals` (per intermediate frame, 3 per vertex: original minus
// reconstruction). The `fixed` vertices (ascending; the anchors, which are sent exactly) get zero
// coefficients and stay where the solve put them. Deterministic. Fewer modes (out.modes, maybe 0)
// when the residuals hold fewer. False if a quantised value would leave ±2^40.
bool fit_residual_modes(const std::vector<std::vector<double>>& residuals, const LowerNeighbours& neighbours,
                        const std::vector<uint32_t>& fixed, const ModeFitOptions& options, QuantisedModes& out);

// The same in two steps, for an encoder that tries several mode counts on one GOP: fit() finds up
// to options.modes modes (the eigen decomposition, the costly part), then quantise() codes the
// leading `modes` of them as fit_residual_modes would with that count. The quantised basis and its
// product with the residuals are formed at the first quantise() and shared by the counts after it
// (the same mode step each time).
class ResidualModeFit {
 public:
  bool fit(const std::vector<std::vector<double>>& residuals, const std::vector<uint32_t>& fixed,
           uint32_t vertex_count, const ModeFitOptions& options);
  uint32_t modes() const { return uint32_t(modes_.cols()); }  // found: at most options.modes
  bool quantise(uint32_t modes, const LowerNeighbours& neighbours, const ModeFitOptions& options,
                QuantisedModes& out);
  // The squared residual left over the fitted (not fixed) vertices once `modes`, from quantise()
  // with this coefficient step, are added: ‖E − C·B‖² = ‖E‖² − 2⟨C, B·Eᵀ⟩ + Σᵥ cᵥ·(B·Bᵀ)·cᵥᵀ, in
  // O(V·r²) instead of a pass over every frame. Without the decoder's rounding to float32.
  double remaining_energy(const QuantisedModes& modes, double coefficient_step) const;
  double energy() const { return e_.squaredNorm(); }  // the same without modes

 private:
  // The quantised basis and its product with Eᵀ, for every mode count at once.
  void prepare(const ModeFitOptions& options);

  Eigen::MatrixXd e_;      // the residual trajectories, a row per vertex (fixed ones zero)
  Eigen::MatrixXd modes_;  // the leading unit eigenvectors of EᵀE, strongest first, a column each
  std::vector<uint32_t> fixed_;
  size_t frames_ = 0;
  int prepared_step_log2_ = -1;  // the mode step basis_ was quantised on; -1: not yet
  Eigen::MatrixXd basis_;        // a row per mode, up to the first that rounds to zero
  Eigen::MatrixXd basis_e_;      // basis_ · Eᵀ
};

// The quantised coefficients as the decoder keeps them for a GOP: mode by mode, so that applying
// one mode is one pass over the vertices, and in the narrowest integer type that holds them all
// (int16, else int32, else double, exact since they lie within ±2^40): a frame reads every
// coefficient once, so their size sets the speed.
class ModeCoefficients {
 public:
  // vertex_major: vertex by vertex, `modes` each (reconstruct_coefficients' output).
  void assign(const std::vector<int64_t>& vertex_major, uint32_t modes);
  uint32_t modes() const { return modes_; }
  // positions[3v + k] += Σᵢ coefficient(v, i) · scaled_values[3i + k], summed in mode order, where a
  // scaled value is the mode value times the coefficient step. `scratch` is reused memory.
  void add_to(const double* scaled_values, std::vector<double>& positions, std::vector<double>& scratch) const;

 private:
  uint32_t modes_ = 0;
  size_t vertex_count_ = 0;
  std::vector<int16_t> narrow_;
  std::vector<int32_t> medium_;
  std::vector<double> wide_;
};

}  // namespace ltmc
