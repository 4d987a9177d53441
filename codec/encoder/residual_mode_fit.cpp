// The encoder's side of residual modes: the fit of a GOP's residual trajectories and its
// quantisation in the decoder's order.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "codec/common/frame_prediction.h"
#include "codec/encoder/gram_matrix.h"
#include "codec/encoder/parallel_for.h"
#include "codec/encoder/residual_mode_fit.h"

namespace ltmc {

ResidualTrajectories::ResidualTrajectories(uint32_t vertex_count, size_t frames, std::vector<uint32_t> fixed)
    : e_(Eigen::MatrixXd::Zero(vertex_count, Eigen::Index(frames) * 3)),
      fixed_(std::move(fixed)),
      fixed_rows_(Eigen::MatrixXd::Zero(Eigen::Index(fixed_.size()), Eigen::Index(frames) * 3)) {}

void ResidualTrajectories::set_frame(size_t m, const std::vector<double>& residual) {
  const Eigen::Index vertex_count = e_.rows();
  for (int k = 0; k < 3; ++k) {
    double* column = e_.col(Eigen::Index(3 * m + k)).data();
    for (Eigen::Index v = 0; v < vertex_count; ++v) column[v] = residual[3 * size_t(v) + k];
  }
  for (size_t i = 0; i < fixed_.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      fixed_rows_(Eigen::Index(i), Eigen::Index(3 * m + k)) = residual[3 * size_t(fixed_[i]) + k];
      e_(fixed_[i], Eigen::Index(3 * m + k)) = 0;
    }
}

void ResidualTrajectories::frame(size_t m, std::vector<double>& out) const {
  const Eigen::Index vertex_count = e_.rows();
  out.resize(3 * size_t(vertex_count));
  for (int k = 0; k < 3; ++k) {
    const double* column = e_.col(Eigen::Index(3 * m + k)).data();
    for (Eigen::Index v = 0; v < vertex_count; ++v) out[3 * size_t(v) + k] = column[v];
  }
  for (size_t i = 0; i < fixed_.size(); ++i)
    for (int k = 0; k < 3; ++k) out[3 * size_t(fixed_[i]) + k] = fixed_rows_(Eigen::Index(i), Eigen::Index(3 * m + k));
}

bool ResidualModeFit::fit(const std::vector<std::vector<double>>& residuals, const std::vector<uint32_t>& fixed,
                          uint32_t vertex_count, const ModeFitOptions& options) {
  std::vector<uint32_t> sorted = fixed;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  auto trajectories = std::make_shared<ResidualTrajectories>(vertex_count, residuals.size(), std::move(sorted));
  parallel_for(residuals.size(), options.threads, [&](size_t m) { trajectories->set_frame(m, residuals[m]); });
  const bool ok = fit(*trajectories, options);
  owned_ = std::move(trajectories);
  return ok;
}

bool ResidualModeFit::fit(const ResidualTrajectories& residuals, const ModeFitOptions& options) {
  *this = ResidualModeFit{};
  frames_ = residuals.frames();
  fixed_ = residuals.fixed();
  const uint32_t vertex_count = vertex_count_ = residuals.vertex_count();
  const uint32_t modes = options.modes;
  const Eigen::Index columns = Eigen::Index(frames_) * 3;
  if (modes == 0 || columns == 0 || vertex_count == 0) return true;
  e_ = &residuals.matrix();
  // The temporal modes: leading eigenvectors of EᵀE (columns × columns, small beside E itself).
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(gram_matrix(*e_, options.threads));
  if (eigen.info() != Eigen::Success) return true;  // no correction rather than a wrong one
  const Eigen::VectorXd& energy = eigen.eigenvalues();  // ascending
  const double total = std::max(energy.sum(), 0.0);
  uint32_t r = 0;
  // A mode is worth its coefficients while they carry more than min_energy_per_vertex (in
  // squared coefficient steps) per vertex: below that most of them would round to nothing.
  const double floor = std::max(1e-12 * total,
                                options.min_energy_per_vertex * options.coefficient_step * options.coefficient_step *
                                    double(vertex_count));
  while (r < modes && r < columns && energy(columns - 1 - r) > floor && total > 0) ++r;
  modes_.resize(columns, r);
  for (uint32_t i = 0; i < r; ++i) modes_.col(i) = eigen.eigenvectors().col(columns - 1 - i);
  return true;
}

void ResidualModeFit::prepare(const ModeFitOptions& options) {
  if (prepared_step_log2_ == options.mode_step_log2 || !e_) return;
  prepared_step_log2_ = options.mode_step_log2;
  // Quantised basis B (a row per mode), and B·Eᵀ, which every mode count reads the leading rows
  // of. A mode whose values all round to zero carries nothing, and neither do the weaker ones
  // after it.
  const double scale = std::ldexp(1.0, options.mode_step_log2);
  const Eigen::Index columns = e_->cols();
  Eigen::Index r = modes_.cols();
  basis_.resize(r, columns);
  for (Eigen::Index i = 0; i < r; ++i) {
    for (Eigen::Index c = 0; c < columns; ++c) basis_(i, c) = std::round(modes_(c, i) * scale) / scale;
    if (basis_.row(i).isZero(0.0)) {
      r = i;
      break;
    }
  }
  basis_.conservativeResize(r, columns);
  basis_e_.noalias() = basis_ * e_->transpose();
}

bool ResidualModeFit::quantise(uint32_t modes, const CoefficientOrder& order, const ModeFitOptions& options,
                               QuantisedModes& out) {
  out = QuantisedModes{};
  if (modes_.cols() == 0 || modes == 0) return true;
  prepare(options);
  const uint32_t r = std::min<uint32_t>(modes, uint32_t(basis_.rows()));
  if (r == 0) return true;
  const uint32_t vertex_count = vertex_count_;
  const double scale = std::ldexp(1.0, options.mode_step_log2);
  // The coefficients that fit E best with the leading r rows of the basis.
  const auto basis = basis_.topRows(r);
  Eigen::MatrixXd normal = basis * basis.transpose();
  Eigen::LDLT<Eigen::MatrixXd> normal_factor(normal);
  if (normal_factor.info() != Eigen::Success) return true;
  Eigen::MatrixXd coefficients = normal_factor.solve(basis_e_.topRows(r)).transpose();  // V × r
  out.modes = r;
  std::vector<uint8_t> is_fixed(vertex_count, 0);
  for (uint32_t v : fixed_) is_fixed[v] = 1;
  // In the decoder's order, so that each prediction is formed from coefficients already rounded.
  // A mode's predictions read only its own coefficients: the modes are quantised at once, each
  // into a column of its own (position by position in the order), then laid out vertex by vertex.
  std::vector<uint8_t> in_range(r, 1);
  std::vector<std::vector<int64_t>> columns(r);
  parallel_for(r, options.threads, [&](size_t i) {
    std::vector<int64_t>& column = columns[i];
    column.assign(vertex_count, 0);
    for (uint32_t k = 0; k < vertex_count; ++k) {
      const uint32_t v = order.vertex(k);
      if (is_fixed[v]) continue;
      const double scaled = coefficients(v, Eigen::Index(i)) / options.coefficient_step;
      if (!std::isfinite(scaled) || !quantised_in_range(scaled)) {
        in_range[i] = 0;
        return;
      }
      const int64_t predicted = predicted_coefficient(column, 1, order.earlier, k, 0);
      const double offset = scaled - double(predicted);
      const double magnitude = std::floor(std::fabs(offset) + 0.5 - options.dead_zone);
      column[k] = predicted + (magnitude > 0 ? int64_t(std::copysign(magnitude, offset)) : 0);
    }
  });
  coefficients.resize(0, 0);  // not held beside the columns and their layout
  out.coefficients.assign(size_t(vertex_count) * r, 0);
  if (std::find(in_range.begin(), in_range.end(), 0) != in_range.end()) return false;
  for (uint32_t k = 0; k < vertex_count; ++k)
    for (uint32_t i = 0; i < r; ++i) out.coefficients[size_t(order.vertex(k)) * r + i] = columns[i][k];
  out.values.resize(frames_ * r * 3);
  for (size_t m = 0; m < frames_; ++m)
    for (uint32_t i = 0; i < r; ++i)
      for (int k = 0; k < 3; ++k)
        out.values[(m * r + i) * 3 + k] = std::llround(basis(i, Eigen::Index(3 * m + k)) * scale);
  return true;
}

double ResidualModeFit::remaining_energy(const QuantisedModes& modes, double coefficient_step) const {
  const uint32_t r = modes.modes;
  if (r == 0) return energy();
  const Eigen::Index vertex_count = vertex_count_;
  // C, V × r, in position units (the coefficients are laid out vertex by vertex, r each).
  Eigen::MatrixXd c(vertex_count, r);
  for (Eigen::Index v = 0; v < vertex_count; ++v)
    for (uint32_t i = 0; i < r; ++i) c(v, i) = double(modes.coefficients[size_t(v) * r + i]) * coefficient_step;
  const auto basis = basis_.topRows(r);
  const Eigen::MatrixXd gram = basis * basis.transpose();
  const double cross = (c.transpose().cwiseProduct(basis_e_.topRows(r))).sum();
  const double square = ((c * gram).cwiseProduct(c)).sum();
  return std::max(0.0, energy() - 2.0 * cross + square);
}

bool fit_residual_modes(const std::vector<std::vector<double>>& residuals, const CoefficientOrder& order,
                        const std::vector<uint32_t>& fixed, const ModeFitOptions& options, QuantisedModes& out) {
  ResidualModeFit fit;
  return fit.fit(residuals, fixed, order.vertex_count(), options) && fit.quantise(options.modes, order, options, out);
}

bool fit_residual_modes(const ResidualTrajectories& residuals, const CoefficientOrder& order,
                        const ModeFitOptions& options, QuantisedModes& out) {
  ResidualModeFit fit;
  return fit.fit(residuals, options) && fit.quantise(options.modes, order, options, out);
}

}  // namespace ltmc
