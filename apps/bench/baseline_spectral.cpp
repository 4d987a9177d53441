#include "baseline_spectral.h"

#include <Spectra/SymEigsShiftSolver.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "run_timer.h"

namespace ltmc::bench {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// The cotangent Laplacian L (positive semi-definite, L·1 = 0) and the lumped (barycentric) mass
// of each vertex, from one frame. Faces of (nearly) zero area add nothing.
void cotangent_laplacian(const std::vector<double>& p, const std::vector<uint32_t>& faces, uint32_t n,
                         SparseMatrix& laplacian, Eigen::VectorXd& mass) {
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(faces.size() * 4);
  mass = Eigen::VectorXd::Zero(n);
  for (size_t j = 0; j + 2 < faces.size(); j += 3) {
    const uint32_t v[3] = {faces[j], faces[j + 1], faces[j + 2]};
    Eigen::Vector3d x[3];
    for (int c = 0; c < 3; ++c) x[c] = Eigen::Vector3d(p[3 * v[c]], p[3 * v[c] + 1], p[3 * v[c] + 2]);
    const double twice_area = (x[1] - x[0]).cross(x[2] - x[0]).norm();
    const double longest =
        std::max({(x[1] - x[0]).squaredNorm(), (x[2] - x[1]).squaredNorm(), (x[0] - x[2]).squaredNorm()});
    if (!(twice_area > 1e-12 * longest)) continue;
    for (int c = 0; c < 3; ++c) {
      // The angle at corner c faces the edge (a, b).
      const int a = (c + 1) % 3, b = (c + 2) % 3;
      const double cot = (x[a] - x[c]).dot(x[b] - x[c]) / twice_area;
      const double w = 0.5 * cot;
      entries.emplace_back(v[a], v[b], -w);
      entries.emplace_back(v[b], v[a], -w);
      entries.emplace_back(v[a], v[a], w);
      entries.emplace_back(v[b], v[b], w);
      mass[v[c]] += twice_area / 6.0;
    }
  }
  laplacian.resize(n, n);
  laplacian.setFromTriplets(entries.begin(), entries.end());
  // A vertex on no surface has no mass; any positive value keeps the problem well posed.
  const double mean_mass = mass.sum() / std::max<double>(1, n);
  for (uint32_t i = 0; i < n; ++i)
    if (!(mass[i] > 0)) mass[i] = mean_mass > 0 ? mean_mass : 1.0;
}

// Spectra's shift-and-invert operator y = (A − σI)⁻¹x, factored once with a sparse Cholesky: A − σI
// is positive definite for σ < 0 since A is positive semi-definite.
class ShiftInvertCholesky {
 public:
  using Scalar = double;
  explicit ShiftInvertCholesky(const SparseMatrix& a) : a_(a) {}
  Eigen::Index rows() const { return a_.rows(); }
  Eigen::Index cols() const { return a_.cols(); }
  void set_shift(double sigma) {
    SparseMatrix identity(a_.rows(), a_.cols());
    identity.setIdentity();
    solver_.compute(a_ - sigma * identity);
    if (solver_.info() != Eigen::Success)
      throw std::runtime_error("spectral baseline: the shifted Laplacian does not factor");
  }
  void perform_op(const double* x, double* y) const {
    Eigen::Map<Eigen::VectorXd>(y, a_.rows()) = solver_.solve(Eigen::Map<const Eigen::VectorXd>(x, a_.rows()));
  }

 private:
  const SparseMatrix& a_;
  Eigen::SimplicialLLT<SparseMatrix> solver_;
};

}  // namespace

MethodResult run_spectral_baseline(const BenchSequence& sequence, uint32_t coefficients) {
  const uint32_t n = sequence.vertex_count, frames = sequence.frame_count();
  const uint32_t k = std::max<uint32_t>(1, std::min(coefficients, n / 2));
  MethodResult result;
  result.key = "spectral-" + std::to_string(k);
  result.label = "spectral, " + std::to_string(k) + " coeff.";
  result.rate_from_accounting = true;

  Stopwatch basis_watch;
  SparseMatrix laplacian;
  Eigen::VectorXd mass;
  cotangent_laplacian(sequence.frames[0], sequence.faces, n, laplacian, mass);
  // The generalised problem L φ = λ M φ with a diagonal M is the standard symmetric problem
  // A ψ = λ ψ with A = M^-1/2 L M^-1/2 and φ = M^-1/2 ψ, whose ψ are orthonormal. The smallest
  // eigenvalues come from shift-and-invert Lanczos (Spectra's SymEigsShiftSolver) at a small
  // negative shift: the largest eigenvalues of (A − σI)⁻¹ are the smallest of A and converge in a
  // few restarts, where the regular mode would need thousands. The shift is negative so that the
  // zero eigenvalues (one per connected component) still factor.
  const Eigen::VectorXd inv_sqrt_mass = mass.cwiseSqrt().cwiseInverse();
  SparseMatrix a = inv_sqrt_mass.asDiagonal() * laplacian * inv_sqrt_mass.asDiagonal();
  const double sigma = -1e-8 * std::max(1e-300, a.diagonal().maxCoeff());
  ShiftInvertCholesky op(a);
  // 1.5 k Lanczos vectors: the run time is the full reorthogonalisation, which reads the n × ncv
  // basis at every step; with 2 k it took longer on crane (10002 vertices, k = 1000: about 80 s
  // against 100 s, 4 restarts against 2), with 1.2 k the restarts grow to 10.
  const Eigen::Index ncv = std::min<Eigen::Index>(n, std::max<Eigen::Index>(k + k / 2 + 1, k + 32));
  Spectra::SymEigsShiftSolver<ShiftInvertCholesky> eigs(op, k, ncv, sigma);
  eigs.init();
  // Loose tolerance: the projection needs an orthonormal basis of (nearly) the wanted space, which
  // the Ritz vectors are at any tolerance.
  eigs.compute(Spectra::SortRule::LargestMagn, 100, 1e-6, Spectra::SortRule::SmallestAlge);
  if (eigs.info() != Spectra::CompInfo::Successful)
    throw std::runtime_error("spectral baseline: the eigensolver did not converge for " + std::to_string(k) +
                             " functions");
  const Eigen::MatrixXd psi = eigs.eigenvectors();  // n × k, orthonormal columns
  const double basis_seconds = basis_watch.seconds();

  // Coefficients c = Ψᵀ M^1/2 x (the M-orthogonal projection of each coordinate), and back x̂ = M^-1/2 Ψ c.
  const Eigen::VectorXd sqrt_mass = mass.cwiseSqrt();
  ErrorAccumulator errors(sequence.faces);
  std::vector<double> rebuilt(3 * size_t(n));
  double project_seconds = 0, rebuild_seconds = 0;
  for (uint32_t t = 0; t < frames; ++t) {
    Stopwatch project_watch;
    Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> x(sequence.frames[t].data(), n, 3);
    const Eigen::MatrixXd c = psi.transpose() * (sqrt_mass.asDiagonal() * x);  // k × 3: what is sent
    project_seconds += project_watch.seconds();
    Stopwatch rebuild_watch;
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> y(rebuilt.data(), n, 3);
    y = inv_sqrt_mass.asDiagonal() * (psi * c);
    rebuild_seconds += rebuild_watch.seconds();
    errors.add_frame(sequence.frames[t], rebuilt);
  }
  result.errors = errors.summary();
  result.bpvf = 3.0 * k * 64.0 / n;
  result.encode_fps = frames / (basis_seconds + project_seconds);
  result.decode_fps = frames / (basis_seconds + rebuild_seconds);
  result.figures = {{"coefficients", k},
                    {"coefficient_bits", 64},
                    {"eigensolve_seconds", basis_seconds},
                    {"lanczos_vectors", double(ncv)},
                    {"lanczos_restarts", double(eigs.num_iterations())},
                    {"smallest_eigenvalue", eigs.eigenvalues()(0)},
                    {"largest_eigenvalue_kept", eigs.eigenvalues()(k - 1)}};
  return result;
}

}  // namespace ltmc::bench
