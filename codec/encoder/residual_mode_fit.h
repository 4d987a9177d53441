#pragma once
// The encoder's side of residual modes (residual_mode_fit.cpp; what they are: common/residual_modes.h):
// the fit of a GOP's residual trajectories and its quantisation in the decoder's order.
#include <Eigen/Dense>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "codec/common/residual_modes.h"

namespace ltmc {

// A GOP's residuals (per intermediate frame, 3 per vertex: original minus reconstruction) as the
// fit reads them: a row per vertex, its residual trajectory (frame by frame, x y z), in which the
// `fixed` vertices' rows are zero. Their residuals are kept apart. The fit then reads this matrix
// itself, instead of a copy of it beside the residuals (8 bytes per coordinate and frame each).
class ResidualTrajectories {
 public:
  ResidualTrajectories() = default;
  // Zero residuals for `frames` frames; `fixed` ascending.
  ResidualTrajectories(uint32_t vertex_count, size_t frames, std::vector<uint32_t> fixed);
  // Sets frame m's residuals (3 per vertex). Different frames may be set from different threads.
  void set_frame(size_t m, const std::vector<double>& residual);
  // Frame m's residuals, 3 per vertex, the fixed vertices' included.
  void frame(size_t m, std::vector<double>& out) const;
  size_t frames() const { return size_t(e_.cols() / 3); }
  uint32_t vertex_count() const { return uint32_t(e_.rows()); }
  const std::vector<uint32_t>& fixed() const { return fixed_; }
  const Eigen::MatrixXd& matrix() const { return e_; }  // the fixed vertices' rows zero

 private:
  Eigen::MatrixXd e_;
  std::vector<uint32_t> fixed_;
  Eigen::MatrixXd fixed_rows_;  // a row per fixed vertex: its residual trajectory
};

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
// The same for residuals held as trajectories, with their fixed vertices.
bool fit_residual_modes(const ResidualTrajectories& residuals, const CoefficientOrder& order,
                        const ModeFitOptions& options, QuantisedModes& out);

// The same in two steps, for an encoder that tries several mode counts on one GOP: fit() finds up
// to options.modes modes (the eigen decomposition, the costly part), then quantise() codes the
// leading `modes` of them as fit_residual_modes would with that count. The quantised basis and its
// product with the residuals are formed at the first quantise() and shared by the counts after it
// (the same mode step each time).
class ResidualModeFit {
 public:
  bool fit(const std::vector<std::vector<double>>& residuals, const std::vector<uint32_t>& fixed,
           uint32_t vertex_count, const ModeFitOptions& options);
  // The same on trajectories, which the fit reads in place: they must outlive it (its quantise(),
  // prepare(), energy() and remaining_energy()).
  bool fit(const ResidualTrajectories& residuals, const ModeFitOptions& options);
  uint32_t modes() const { return uint32_t(modes_.cols()); }  // found: at most options.modes
  bool quantise(uint32_t modes, const CoefficientOrder& order, const ModeFitOptions& options, QuantisedModes& out);
  // The squared residual left over the fitted (not fixed) vertices once `modes`, from quantise()
  // with this coefficient step, are added: ‖E − C·B‖² = ‖E‖² − 2⟨C, B·Eᵀ⟩ + Σᵥ cᵥ·(B·Bᵀ)·cᵥᵀ, in
  // O(V·r²) instead of a pass over every frame. Without the decoder's rounding to float32.
  double remaining_energy(const QuantisedModes& modes, double coefficient_step) const;
  double energy() const { return e_ ? e_->squaredNorm() : 0.0; }  // the same without modes
  // The quantised basis and its product with Eᵀ, for every mode count at once: what the first
  // quantise() forms. Called first, quantise() at the same mode step changes nothing in the fit,
  // so that several threads may quantise at once, and reads the trajectories no more: they may go
  // before it (energy() and remaining_energy() still read them).
  void prepare(const ModeFitOptions& options);

 private:
  // The residual trajectories, a row per vertex (fixed ones zero): the caller's, or owned_.
  const Eigen::MatrixXd* e_ = nullptr;
  std::shared_ptr<const ResidualTrajectories> owned_;
  Eigen::MatrixXd modes_;  // the leading unit eigenvectors of EᵀE, strongest first, a column each
  std::vector<uint32_t> fixed_;
  uint32_t vertex_count_ = 0;
  size_t frames_ = 0;
  int prepared_step_log2_ = -1;  // the mode step basis_ was quantised on; -1: not yet
  Eigen::MatrixXd basis_;        // a row per mode, up to the first that rounds to zero
  Eigen::MatrixXd basis_e_;      // basis_ · Eᵀ
};

}  // namespace ltmc
