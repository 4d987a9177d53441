#pragma once
// The encoder's side of residual modes (residual_mode_fit.cpp; what they are: common/residual_modes.h):
// the fit of a GOP's residual trajectories and its quantisation in the decoder's order.
#include <Eigen/Dense>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "codec/common/residual_modes.h"

namespace ltmc {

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
  // The threads the fit's products may use (the modes do not depend on them).
  uint32_t threads = 1;
};

// Fits the modes to `residuals` (per intermediate frame, 3 per vertex: original minus
// reconstruction). The `fixed` vertices (ascending; the anchors, which are sent exactly) get zero
// coefficients and stay where the solve put them. Deterministic. Fewer modes (out.modes, maybe 0)
// when the residuals hold fewer. False if a quantised value would leave ±2^40.
bool fit_residual_modes(const std::vector<std::vector<double>>& residuals, const CoefficientOrder& order,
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
  bool quantise(uint32_t modes, const CoefficientOrder& order, const ModeFitOptions& options, QuantisedModes& out);
  // The squared residual left over the fitted (not fixed) vertices once `modes`, from quantise()
  // with this coefficient step, are added: ‖E − C·B‖² = ‖E‖² − 2⟨C, B·Eᵀ⟩ + Σᵥ cᵥ·(B·Bᵀ)·cᵥᵀ, in
  // O(V·r²) instead of a pass over every frame. Without the decoder's rounding to float32.
  double remaining_energy(const QuantisedModes& modes, double coefficient_step) const;
  double energy() const { return e_.squaredNorm(); }  // the same without modes
  // The quantised basis and its product with Eᵀ, for every mode count at once: what the first
  // quantise() forms. Called first, quantise() at the same mode step changes nothing in the fit,
  // so that several threads may quantise at once.
  void prepare(const ModeFitOptions& options);

 private:

  Eigen::MatrixXd e_;      // the residual trajectories, a row per vertex (fixed ones zero)
  Eigen::MatrixXd modes_;  // the leading unit eigenvectors of EᵀE, strongest first, a column each
  std::vector<uint32_t> fixed_;
  size_t frames_ = 0;
  int prepared_step_log2_ = -1;  // the mode step basis_ was quantised on; -1: not yet
  Eigen::MatrixXd basis_;        // a row per mode, up to the first that rounds to zero
  Eigen::MatrixXd basis_e_;      // basis_ · Eᵀ
};

}  // namespace ltmc
