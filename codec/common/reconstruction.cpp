#include "codec/common/reconstruction.h"

#include <numeric>

#include "codec/common/disjoint_sets.h"
#include "codec/common/local_frame.h"

namespace ltmc {
namespace {

// Tⱼ = Xⱼ C Vⱼ⁻¹ where Xⱼ = [x1 x2 x3 x4]: C turns corners into the edge vectors of the frame.
Eigen::Matrix<double, 4, 3> corner_to_edge() {
  Eigen::Matrix<double, 4, 3> c;
  c << -1, -1, -1, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  return c;
}

}  // namespace

bool ReconstructionSystem::build(const std::vector<double>& key, const std::vector<uint32_t>& faces,
                                 const std::vector<uint8_t>& face_used, const std::vector<uint32_t>& anchors) {
  vertex_count_ = uint32_t(key.size() / 3);
  faces_ = faces;
  anchors_ = anchors;
  used_faces_.clear();
  rhs_maps_.clear();
  const size_t face_count = faces.size() / 3;

  free_index_.assign(vertex_count_, 0);
  for (uint32_t a : anchors) free_index_[a] = -1;
  free_count_ = 0;
  for (auto& index : free_index_)
    if (index == 0) index = int32_t(free_count_++);

  // Coverage and components, to fail clearly instead of handing CHOLMOD a singular matrix.
  std::vector<uint8_t> covered(vertex_count_, 0);
  DisjointSets parts(vertex_count_);

  const Eigen::Matrix<double, 4, 3> c = corner_to_edge();
  std::vector<MatrixEntry> lower, coupling;
  lower.reserve(face_count * 6);
  rhs_maps_.reserve(face_count);  // exactly, for a mesh with no degenerate face
  used_faces_.reserve(face_count);
  for (size_t j = 0; j < face_count; ++j) {
    if (!face_used[j]) continue;
    const uint32_t* f = &faces[3 * j];
    Eigen::Matrix3d v = local_frame(&key[3 * f[0]], &key[3 * f[1]], &key[3 * f[2]]);
    Eigen::Matrix<double, 4, 3> d = c * v.inverse();
    Eigen::Matrix4d m = d * d.transpose();
    double pivot = m(3, 3);
    if (!d.allFinite() || !(pivot > 0)) return fail("face " + std::to_string(j) + " is degenerate in the key frame");
    Eigen::Vector3d b = m.block<3, 1>(0, 3);
    Eigen::Matrix3d schur = m.block<3, 3>(0, 0) - b * b.transpose() / pivot;
    rhs_maps_.push_back(d.topRows<3>() - b * d.row(3) / pivot);
    used_faces_.push_back(uint32_t(j));
    for (int r = 0; r < 3; ++r) {
      covered[f[r]] = 1;
      parts.unite(f[r], f[0]);
      int32_t row = free_index_[f[r]];
      if (row < 0) continue;
      for (int s = 0; s < 3; ++s) {
        int32_t col = free_index_[f[s]];
        if (col >= 0 && col <= row) lower.push_back({uint32_t(row), uint32_t(col), schur(r, s)});
        if (col < 0) coupling.push_back({uint32_t(row), f[s], schur(r, s)});
      }
    }
  }
  std::vector<uint8_t> anchored(vertex_count_, 0);
  for (uint32_t a : anchors) {
    anchored[parts.find(a)] = 1;
  }
  for (uint32_t v = 0; v < vertex_count_; ++v) {
    if (!covered[v] && free_index_[v] >= 0)
      return fail("vertex " + std::to_string(v) + " is in no usable face and is not an anchor");
    if (!anchored[parts.find(v)])
      return fail("the part holding vertex " + std::to_string(v) + " has no anchor");
  }
  // Anchor couplings refer to anchors by slot so the solve can index anchor_positions directly.
  std::vector<uint32_t> slot(vertex_count_, 0);
  for (size_t k = 0; k < anchors.size(); ++k) slot[anchors[k]] = uint32_t(k);
  for (auto& e : coupling) e.col = slot[e.col];
  anchor_coupling_ = std::move(coupling);

  grouped_labels_.clear();
  row_term_start_.clear();
  label_terms_.clear();
  factor_ = LdltFactor{};
  lower_ = std::move(lower);
  factored_ = false;
  return true;
}

bool ReconstructionSystem::factor() {
  if (factored_) return true;
  std::unique_ptr<SparseCholesky> solver = make_sparse_cholesky(backend_);
  if (!solver) return fail("this build has no such solver backend");
  if (free_count_ > 0 && !solver->factor(free_count_, std::move(lower_), factor_)) return fail(solver->error());
  lower_ = {};
  factored_ = true;
  return true;
}

void ReconstructionSystem::group_by_label(const std::vector<uint32_t>& labels) {
  // Terms per row in face order, then faces of the same label merged: the sums are always formed
  // in the same order, so a labelling gives the same bits whichever frame first used it.
  std::vector<uint32_t> count(size_t(free_count_) + 1, 0);
  for (uint32_t j : used_faces_)
    for (int r = 0; r < 3; ++r)
      if (free_index_[faces_[3 * j + r]] >= 0) ++count[size_t(free_index_[faces_[3 * j + r]]) + 1];
  for (size_t i = 1; i < count.size(); ++i) count[i] += count[i - 1];
  std::vector<LabelTerm> terms(count.back());
  std::vector<uint32_t> fill(count.begin(), count.end() - 1);
  for (size_t u = 0; u < used_faces_.size(); ++u) {
    const uint32_t j = used_faces_[u];
    for (int r = 0; r < 3; ++r) {
      const int32_t row = free_index_[faces_[3 * j + r]];
      if (row < 0) continue;
      LabelTerm& t = terms[fill[size_t(row)]++];
      t.label = labels[j];
      for (int i = 0; i < 3; ++i) t.a[i] = rhs_maps_[u](r, i);
    }
  }
  row_term_start_.assign(1, 0);
  label_terms_.clear();
  for (uint32_t row = 0; row < free_count_; ++row) {
    const size_t first = label_terms_.size();
    for (uint32_t k = count[row]; k < count[row + 1]; ++k) {
      const LabelTerm& t = terms[k];
      size_t same = first;
      while (same < label_terms_.size() && label_terms_[same].label != t.label) ++same;
      if (same == label_terms_.size()) {
        label_terms_.push_back(t);
      } else {
        for (int i = 0; i < 3; ++i) label_terms_[same].a[i] += t.a[i];
      }
    }
    row_term_start_.push_back(uint32_t(label_terms_.size()));
  }
  grouped_labels_ = labels;
}

bool ReconstructionSystem::solve(const std::vector<uint32_t>& labels, const std::vector<Eigen::Matrix3d>& clusters,
                                 const std::vector<double>& anchor_positions, std::vector<double>& positions) {
  for (uint32_t j : used_faces_)
    if (labels[j] >= clusters.size()) return fail("label past the cluster count");
  if (labels != grouped_labels_) group_by_label(labels);
  rhs_.resize(size_t(free_count_) * 3);
  for (uint32_t row = 0; row < free_count_; ++row) {
    double x = 0, y = 0, z = 0;
    for (uint32_t k = row_term_start_[row]; k < row_term_start_[row + 1]; ++k) {
      const LabelTerm& t = label_terms_[k];
      const Eigen::Matrix3d& m = clusters[t.label];
      x += m(0, 0) * t.a[0] + m(0, 1) * t.a[1] + m(0, 2) * t.a[2];
      y += m(1, 0) * t.a[0] + m(1, 1) * t.a[1] + m(1, 2) * t.a[2];
      z += m(2, 0) * t.a[0] + m(2, 1) * t.a[1] + m(2, 2) * t.a[2];
    }
    rhs_[3 * row] = x, rhs_[3 * row + 1] = y, rhs_[3 * row + 2] = z;
  }
  return finish_solve(anchor_positions, positions);
}

bool ReconstructionSystem::solve_per_face(const std::vector<Eigen::Matrix3d>& face_matrices,
                                          const std::vector<double>& anchor_positions, std::vector<double>& positions) {
  rhs_.assign(size_t(free_count_) * 3, 0.0);
  for (size_t u = 0; u < used_faces_.size(); ++u) {
    const uint32_t j = used_faces_[u];
    Eigen::Matrix3d local = rhs_maps_[u] * face_matrices[j].transpose();  // row: corner, column: coordinate
    for (int r = 0; r < 3; ++r) {
      const int32_t row = free_index_[faces_[3 * j + r]];
      if (row < 0) continue;
      for (int k = 0; k < 3; ++k) rhs_[3 * size_t(row) + k] += local(r, k);
    }
  }
  return finish_solve(anchor_positions, positions);
}

bool ReconstructionSystem::finish_solve(const std::vector<double>& anchor_positions, std::vector<double>& positions) {
  if (!factor()) return false;
  for (const auto& e : anchor_coupling_)
    for (int k = 0; k < 3; ++k) rhs_[3 * size_t(e.row) + k] -= e.value * anchor_positions[3 * e.col + k];
  if (free_count_ > 0) factor_.solve3(rhs_.data(), scratch_);

  positions.resize(size_t(vertex_count_) * 3);
  bool finite = true;
  for (uint32_t v = 0; v < vertex_count_; ++v) {
    const int32_t row = free_index_[v];
    if (row < 0) continue;
    for (int k = 0; k < 3; ++k) {
      const double p = rhs_[3 * size_t(row) + k];
      finite = finite && std::isfinite(p);
      positions[3 * v + k] = p;
    }
  }
  for (size_t a = 0; a < anchors_.size(); ++a)
    for (int k = 0; k < 3; ++k) {
      const double p = anchor_positions[3 * a + k];
      finite = finite && std::isfinite(p);
      positions[3 * anchors_[a] + k] = p;
    }
  if (!finite) return fail("the reconstruction is not finite");
  return true;
}

}  // namespace ltmc
