#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <utility>

#include "app_common.h"
#include "codec/common/local_frame.h"
#include "codec/common/reconstruction.h"
#include "codec/common/sparse_cholesky.h"
#include "codec/common/vertex_order.h"
#include "codec/encoder/anchors.h"
#include "mesh_file.h"

using namespace ltmc;

namespace {

double mean_edge_length(const std::vector<double>& p, const std::vector<uint32_t>& faces) {
  double sum = 0;
  for (size_t j = 0; j < faces.size(); j += 3)
    for (int r = 0; r < 3; ++r) {
      uint32_t a = faces[j + r], b = faces[j + (r + 1) % 3];
      double d = 0;
      for (int k = 0; k < 3; ++k) d += (p[3 * a + k] - p[3 * b + k]) * (p[3 * a + k] - p[3 * b + k]);
      sum += std::sqrt(d);
    }
  return sum / double(faces.size());
}

// Exact per-face transforms from key to target (Eq. 4), with no clustering.
std::vector<Eigen::Matrix3d> exact_transforms(const std::vector<double>& key, const std::vector<double>& target,
                                              const std::vector<uint32_t>& faces) {
  std::vector<Eigen::Matrix3d> q;
  for (size_t j = 0; j < faces.size(); j += 3) {
    const uint32_t* f = &faces[j];
    q.push_back(local_frame(&target[3 * f[0]], &target[3 * f[1]], &target[3 * f[2]]) *
                local_frame(&key[3 * f[0]], &key[3 * f[1]], &key[3 * f[2]]).inverse());
  }
  return q;
}

// The lower triangle in compressed columns, as the solvers take it, from entries in any order
// (row >= col): counted into columns in the order given, then each column's rows sorted (stably:
// duplicates keep their order) and summed.
LowerTriangle lower_triangle_of(uint32_t n, const std::vector<MatrixEntry>& entries) {
  std::vector<uint32_t> start(size_t(n) + 1, 0);
  for (const MatrixEntry& e : entries) ++start[size_t(e.col) + 1];
  for (uint32_t j = 0; j < n; ++j) start[j + 1] += start[j];
  std::vector<std::pair<uint32_t, double>> by_column(entries.size());
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (const MatrixEntry& e : entries) by_column[fill[e.col]++] = {e.row, e.value};
  LowerTriangle a;
  a.n = n;
  a.column_start.reserve(size_t(n) + 1);
  a.column_start.push_back(0);
  for (uint32_t j = 0; j < n; ++j) {
    auto first = by_column.begin() + start[j], last = by_column.begin() + start[j + 1];
    std::stable_sort(first, last, [](const auto& x, const auto& y) { return x.first < y.first; });
    for (auto it = first; it != last; ++it) {
      if (a.row.size() > a.column_start.back() && a.row.back() == it->first) {
        a.value.back() += it->second;
      } else {
        a.row.push_back(it->first);
        a.value.push_back(it->second);
      }
    }
    a.column_start.push_back(uint32_t(a.row.size()));
  }
  return a;
}

// A fit to solve: the sample's frame 25 from its frame 0, with 8 extra anchors held at the target,
// and clustered-like targets (the exact transforms rounded coarsely, so the solve is a real fit).
struct RoundedFit {
  std::vector<double> key, target;
  std::vector<uint32_t> faces;
  std::vector<uint8_t> used;
  std::vector<uint32_t> anchors;
  std::vector<double> anchor_positions;
  std::vector<Eigen::Matrix3d> q;
};

RoundedFit rounded_fit_of_the_sample() {
  app::MeshSequence sample = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  RoundedFit fit;
  fit.key = meshio::read_mesh(sample.files[0]).positions;
  fit.target = meshio::read_mesh(sample.files[25]).positions;
  fit.faces = sample.faces;
  fit.used.assign(fit.faces.size() / 3, 1);
  fit.anchors = choose_anchors(fit.key, fit.faces, fit.used, 8);
  for (uint32_t a : fit.anchors)
    for (int k = 0; k < 3; ++k) fit.anchor_positions.push_back(fit.target[3 * a + k]);
  fit.q = exact_transforms(fit.key, fit.target, fit.faces);
  for (auto& m : fit.q) m = (m * 8).array().round().matrix() / 8;
  return fit;
}

}  // namespace

TEST_CASE("with exact per-face transforms the reconstruction reproduces the target frame", "[codec]") {
  app::MeshSequence sample = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  std::vector<double> key = meshio::read_mesh(sample.files[0]).positions;
  std::vector<double> target = meshio::read_mesh(sample.files[30]).positions;
  const auto& faces = sample.faces;
  std::vector<uint8_t> used(faces.size() / 3, 1);
  std::vector<uint32_t> anchors = choose_anchors(key, faces, used, 0);
  REQUIRE(anchors.size() == 1);  // pcow is one closed part

  ReconstructionSystem system;
  REQUIRE(system.build(key, faces, used, anchors));
  std::vector<double> anchor_positions;
  for (uint32_t a : anchors)
    for (int k = 0; k < 3; ++k) anchor_positions.push_back(target[3 * a + k]);
  std::vector<double> result;
  REQUIRE(system.solve_per_face(exact_transforms(key, target, faces), anchor_positions, result));

  double worst = 0;
  for (size_t i = 0; i < result.size(); ++i) worst = std::max(worst, std::fabs(result[i] - target[i]));
  REQUIRE(worst < 1e-6 * mean_edge_length(target, faces));
}

TEST_CASE("building the system fails clearly when a part has no anchor", "[codec]") {
  // Two separate triangles, one anchor: the second triangle could float anywhere.
  std::vector<double> p = {0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 0, 0, 6, 0, 0, 5, 1, 0};
  std::vector<uint32_t> faces = {0, 1, 2, 3, 4, 5};
  std::vector<uint8_t> used = {1, 1};
  ReconstructionSystem system;
  REQUIRE_FALSE(system.build(p, faces, used, {0}));
  REQUIRE(system.error().find("no anchor") != std::string::npos);
  REQUIRE(system.build(p, faces, used, {0, 3}));
}

TEST_CASE("anchors cover every part, every isolated vertex and the requested extra ones", "[codec]") {
  std::vector<double> p = {0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 0, 0, 6, 0, 0, 5, 1, 0, 9, 9, 9};
  std::vector<uint32_t> faces = {0, 1, 2, 3, 4, 5};
  std::vector<uint8_t> used = {1, 1};
  std::vector<uint32_t> anchors = choose_anchors(p, faces, used, 0);
  // Two parts plus vertex 6, which no face uses.
  REQUIRE(anchors.size() == 3);
  REQUIRE(std::is_sorted(anchors.begin(), anchors.end()));
  REQUIRE(anchors.back() == 6);
  REQUIRE(choose_anchors(p, faces, used, 2).size() == 5);
  ReconstructionSystem system;
  REQUIRE(system.build(p, faces, used, anchors));
}

TEST_CASE("degenerate key-frame triangles are recognised", "[codec]") {
  double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0}, on_line[3] = {2, 0, 0}, nan[3] = {NAN, 0, 0};
  REQUIRE(frame_is_usable(a, b, c));
  REQUIRE_FALSE(frame_is_usable(a, b, on_line));
  REQUIRE_FALSE(frame_is_usable(a, a, c));
  REQUIRE_FALSE(frame_is_usable(a, b, nan));
}

TEST_CASE("each available factorisation solves a mesh's system as a dense LDLT does", "[codec]") {
  // An independent reference for whichever backends this build has (in an Eigen-only build the
  // comparison below would set Eigen against itself): the sample's graph Laplacian plus a
  // diagonal, a sparse SPD matrix shaped like the decoder's, solved densely.
  app::MeshSequence sample = app::open_mesh_sequence(LTMC_SAMPLE_DIR);
  const auto& faces = sample.faces;
  const uint32_t n = uint32_t(meshio::read_mesh(sample.files[0]).positions.size() / 3);
  std::vector<MatrixEntry> lower;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  auto add = [&](uint32_t r, uint32_t c, double v) {
    if (r < c) std::swap(r, c);
    lower.push_back({r, c, v});
    dense(r, c) += v;
    if (r != c) dense(c, r) += v;
  };
  for (uint32_t v = 0; v < n; ++v) add(v, v, 0.01 * (1 + v % 7));  // positive definite
  for (size_t j = 0; j < faces.size(); j += 3)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = faces[j + e], b = faces[j + (e + 1) % 3];
      add(a, a, 1), add(b, b, 1), add(a, b, -1);  // each edge twice (two faces): duplicates sum
    }
  Eigen::MatrixXd rhs(n, 3);
  for (uint32_t v = 0; v < n; ++v)
    for (int k = 0; k < 3; ++k) rhs(v, k) = std::sin(0.37 * v + k) + 0.1 * k;
  const Eigen::MatrixXd reference = dense.ldlt().solve(rhs);
  int backends_checked = 0;
  for (SolverBackend backend : {SolverBackend::kEigen, SolverBackend::kCholmod}) {
    std::unique_ptr<SparseCholesky> cholesky = make_sparse_cholesky(backend);
    if (!cholesky) continue;  // CHOLMOD, in an Eigen-only build
    LdltFactor factor;
    REQUIRE(cholesky->factor(lower_triangle_of(n, lower), factor));
    std::vector<double> x(size_t(n) * 3), scratch;
    for (uint32_t v = 0; v < n; ++v)
      for (int k = 0; k < 3; ++k) x[3 * v + k] = rhs(v, k);
    factor.solve3(x.data(), scratch);
    double worst = 0;
    for (uint32_t v = 0; v < n; ++v)
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(x[3 * v + k] - reference(v, k)));
    INFO("backend " << int(backend));
    REQUIRE(worst < 1e-9 * reference.cwiseAbs().maxCoeff());
    ++backends_checked;
  }
  REQUIRE(backends_checked >= 1);
}

// Needs CHOLMOD: an Eigen-only build has only the test above, against a dense solve.
TEST_CASE("the Eigen and CHOLMOD backends reconstruct the same frames within 1e-5 of the mean edge", "[codec]") {
  if (!make_sparse_cholesky(SolverBackend::kCholmod)) {
    WARN("no CHOLMOD in this build: nothing to compare Eigen's reconstruction with");
    return;
  }
  const RoundedFit fit = rounded_fit_of_the_sample();
  const auto& [key, target, faces, used, anchors, anchor_positions, q] = fit;
  std::vector<double> results[2];
  SolverBackend backends[2] = {SolverBackend::kEigen, SolverBackend::kCholmod};
  for (int b = 0; b < 2; ++b) {
    ReconstructionSystem system(backends[b]);
    REQUIRE(system.build(key, faces, used, anchors));
    REQUIRE(system.solve_per_face(q, anchor_positions, results[b]));
  }
  double worst = 0;
  for (size_t i = 0; i < results[0].size(); ++i) worst = std::max(worst, std::fabs(results[0][i] - results[1][i]));
  REQUIRE(worst < 1e-5 * mean_edge_length(target, faces));
}

TEST_CASE("a system factored in the faces' nested dissection order solves as one in the library's order",
          "[codec]") {
  const RoundedFit fit = rounded_fit_of_the_sample();
  const auto& [key, target, faces, used, anchors, anchor_positions, q] = fit;
  const uint32_t n = uint32_t(key.size() / 3);
  // Below the size that pays for it, no order: each system is ordered by the library.
  REQUIRE(n < kNestedDissectionVertices);
  REQUIRE(fill_reducing_vertex_order(faces, n).empty());
#if !LTMC_SOLVER_IS_CHOLMOD
  WARN("no CHOLMOD in this build: no nested dissection to check");
#else
  // The order itself, on the sample's faces: a permutation of all the vertices.
  std::vector<uint32_t> order = cholmod_vertex_order(faces, n);
  REQUIRE(order.size() == n);
  std::vector<uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (uint32_t v = 0; v < n; ++v) REQUIRE(sorted[v] == v);
  REQUIRE(cholmod_vertex_order(faces, n) == order);  // the same every time: it depends on the faces alone

  std::vector<double> results[3];
  for (int way = 0; way < 3; ++way) {
    ReconstructionSystem system(SolverBackend::kCholmod);
    REQUIRE(system.build(key, faces, used, anchors));
    if (way == 1) system.order_by(order);
    if (way == 2) system.order_by(std::vector<uint32_t>(n, 0));  // not a permutation: ignored
    REQUIRE(system.solve_per_face(q, anchor_positions, results[way]));
  }
  double worst = 0;
  for (size_t i = 0; i < results[0].size(); ++i) worst = std::max(worst, std::fabs(results[0][i] - results[1][i]));
  REQUIRE(worst < 1e-6 * mean_edge_length(target, faces));  // rounding of the solve alone
  REQUIRE(results[2] == results[0]);
#endif
}
