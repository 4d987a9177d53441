#include "codec/common/reconstruction.h"

#include <algorithm>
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

// A used face's 3×3 Schur complement (its fourth vertex eliminated) and rhs map, from its key-frame
// corners. One function for the system's build and for the maps formed again later, so that both
// are the same bits. False if the face is degenerate.
bool face_terms(const double* key, const uint32_t* f, Eigen::Matrix3d& schur, Eigen::Matrix3d& rhs_map) {
  const Eigen::Matrix<double, 4, 3> c = corner_to_edge();
  Eigen::Matrix3d v = local_frame(&key[3 * f[0]], &key[3 * f[1]], &key[3 * f[2]]);
  Eigen::Matrix<double, 4, 3> d = c * v.inverse();
  Eigen::Matrix4d m = d * d.transpose();
  double pivot = m(3, 3);
  if (!d.allFinite() || !(pivot > 0)) return false;
  Eigen::Vector3d b = m.block<3, 1>(0, 3);
  schur = m.block<3, 3>(0, 0) - b * b.transpose() / pivot;
  rhs_map = d.topRows<3>() - b * d.row(3) / pivot;
  return true;
}

}  // namespace

bool ReconstructionSystem::build(const std::vector<double>& key, const std::vector<uint32_t>& faces,
                                 const std::vector<uint8_t>& face_used, const std::vector<uint32_t>& anchors) {
  vertex_count_ = uint32_t(key.size() / 3);
  factor_ = LdltFactor{};  // the previous key frame's, freed before this one's system is assembled
  faces_ = faces.data();
  // The key frame as floats when that is exact (Draco's positions always are): half the room.
  key_as_float_.clear();
  key_positions_.clear();
  bool floats_hold_it = true;
  for (double x : key) floats_hold_it = floats_hold_it && double(float(x)) == x;
  if (floats_hold_it)
    key_as_float_.assign(key.begin(), key.end());
  else
    key_positions_ = key;
  key_as_float_.shrink_to_fit();
  key_positions_.shrink_to_fit();
  anchors_ = anchors;
  used_faces_.clear();
  std::vector<Eigen::Matrix3d>().swap(rhs_maps_);
  std::vector<uint32_t>().swap(row_corner_start_);
  std::vector<uint32_t>().swap(row_corners_);
  labellings_ = 0;
  const size_t face_count = faces.size() / 3;

  free_index_.assign(vertex_count_, 0);
  for (uint32_t a : anchors) free_index_[a] = -1;
  free_count_ = 0;
  for (auto& index : free_index_)
    if (index == 0) index = int32_t(free_count_++);

  // Coverage and components, to fail clearly instead of handing CHOLMOD a singular matrix.
  std::vector<uint8_t> covered(vertex_count_, 0);
  DisjointSets parts(vertex_count_);
  used_faces_.reserve(face_count);  // exactly, for a mesh with no degenerate face
  for (size_t j = 0; j < face_count; ++j) {
    if (!face_used[j]) continue;
    used_faces_.push_back(uint32_t(j));
    for (int r = 0; r < 3; ++r) {
      covered[faces[3 * j + r]] = 1;
      parts.unite(faces[3 * j + r], faces[3 * j]);
    }
  }
  // The lower triangle's pattern: column c holds the rows r >= c that share a used face with it.
  lower_ = LowerTriangle{};
  lower_.n = free_count_;
  {
    std::vector<uint32_t> start, corners;
    corners_by_row(start, corners);
    std::vector<uint32_t> seen(free_count_, UINT32_MAX);  // the column that last took the row
    auto for_each_row_of = [&](uint32_t c, auto&& take) {
      for (uint32_t k = start[c]; k < start[c + 1]; ++k)
        for (int s = 0; s < 3; ++s) {
          const int32_t r = free_index_[faces[3 * size_t(used_faces_[corners[k] / 3]) + s]];
          if (r >= int32_t(c) && seen[size_t(r)] != c) seen[size_t(r)] = c, take(uint32_t(r));
        }
    };
    lower_.column_start.assign(size_t(free_count_) + 1, 0);
    for (uint32_t c = 0; c < free_count_; ++c)
      for_each_row_of(c, [&](uint32_t) { ++lower_.column_start[c + 1]; });
    for (uint32_t c = 0; c < free_count_; ++c) lower_.column_start[c + 1] += lower_.column_start[c];
    lower_.row.resize(lower_.column_start.back());
    std::fill(seen.begin(), seen.end(), UINT32_MAX);
    for (uint32_t c = 0; c < free_count_; ++c) {
      uint32_t* column = lower_.row.data() + lower_.column_start[c];  // no rows at all: no [] on an empty vector
      uint32_t filled = 0;
      for_each_row_of(c, [&](uint32_t r) { column[filled++] = r; });
      std::sort(column, column + filled);
    }
  }
  // Each face's Schur complement added into it, face after face: every entry is summed in face
  // order, as CHOLMOD and Eigen summed the same entries given as triplets.
  lower_.value.assign(lower_.row.size(), 0.0);
  std::vector<MatrixEntry> coupling;
  for (uint32_t j : used_faces_) {
    const uint32_t* f = &faces[3 * size_t(j)];
    Eigen::Matrix3d schur, map;
    if (!face_terms(key.data(), f, schur, map))
      return fail("face " + std::to_string(j) + " is degenerate in the key frame");
    for (int r = 0; r < 3; ++r) {
      int32_t row = free_index_[f[r]];
      if (row < 0) continue;
      for (int s = 0; s < 3; ++s) {
        int32_t col = free_index_[f[s]];
        if (col >= 0 && col <= row) {
          uint32_t k = lower_.column_start[size_t(col)];
          while (lower_.row[k] != uint32_t(row)) ++k;
          lower_.value[k] += schur(r, s);
        }
        if (col < 0) coupling.push_back({f[r], f[s], schur(r, s)});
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
  row_order_.clear();
  factored_ = false;
  return true;
}

void ReconstructionSystem::order_by(const std::vector<uint32_t>& vertex_order) {
  row_order_.clear();
  if (factored_ || vertex_order.size() != vertex_count_) return;
  row_order_.reserve(free_count_);
  std::vector<uint8_t> seen(vertex_count_, 0);
  for (uint32_t v : vertex_order) {
    if (v >= vertex_count_ || seen[v]) {
      row_order_.clear();  // not a permutation: the library orders the system
      return;
    }
    seen[v] = 1;
    if (free_index_[v] >= 0) row_order_.push_back(uint32_t(free_index_[v]));
  }
}

bool ReconstructionSystem::factor() {
  if (factored_) return true;
  std::unique_ptr<SparseCholesky> solver = make_sparse_cholesky(backend_);
  if (!solver) return fail("this build has no such solver backend");
  if (!row_order_.empty()) solver->set_ordering(std::move(row_order_));
  row_order_ = {};
  if (free_count_ > 0 && !solver->factor(std::move(lower_), factor_)) return fail(solver->error());
  lower_ = {};
  // The solve then reads and writes the rows in the positions themselves, vertex by vertex.
  std::vector<uint32_t> vertex_of_row(free_count_);
  for (uint32_t v = 0; v < vertex_count_; ++v)
    if (free_index_[v] >= 0) vertex_of_row[size_t(free_index_[v])] = v;
  for (uint32_t& p : factor_.permutation) p = vertex_of_row[p];
  factored_ = true;
  return true;
}

void ReconstructionSystem::corners_by_row(std::vector<uint32_t>& start, std::vector<uint32_t>& corners) const {
  start.assign(size_t(free_count_) + 1, 0);
  for (uint32_t j : used_faces_)
    for (int r = 0; r < 3; ++r)
      if (free_index_[faces_[3 * j + r]] >= 0) ++start[size_t(free_index_[faces_[3 * j + r]]) + 1];
  for (size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
  corners.resize(start.back());
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (size_t u = 0; u < used_faces_.size(); ++u)
    for (int r = 0; r < 3; ++r) {
      const int32_t row = free_index_[faces_[3 * used_faces_[u] + r]];
      if (row >= 0) corners[fill[size_t(row)]++] = uint32_t(3 * u + r);
    }
}

Eigen::Matrix3d ReconstructionSystem::rhs_map(size_t u) const {
  if (!rhs_maps_.empty()) return rhs_maps_[u];
  const uint32_t* f = &faces_[3 * size_t(used_faces_[u])];
  double corners[9];
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k)
      corners[3 * r + k] = key_as_float_.empty() ? key_positions_[3 * size_t(f[r]) + k] : key_as_float_[3 * size_t(f[r]) + k];
  static const uint32_t kCorners[3] = {0, 1, 2};
  Eigen::Matrix3d schur, map;
  face_terms(corners, kCorners, schur, map);  // usable: build() checked
  return map;
}

void ReconstructionSystem::group_by_label(const std::vector<uint32_t>& labels) {
  if (row_corner_start_.empty()) corners_by_row(row_corner_start_, row_corners_);
  auto label_of = [&](uint32_t corner) { return labels[used_faces_[corner / 3]]; };
  if (++labellings_ >= 2) {
    // Labels that change within the GOP: the maps are kept from now on, and each row's terms are
    // summed in one pass over its corners (a term starts as its first face's).
    if (rhs_maps_.empty()) {
      std::vector<Eigen::Matrix3d> maps(used_faces_.size());
      for (size_t u = 0; u < used_faces_.size(); ++u) maps[u] = rhs_map(u);
      rhs_maps_ = std::move(maps);
    }
    row_term_start_.assign(1, 0);
    label_terms_.clear();
    for (uint32_t row = 0; row < free_count_; ++row) {
      const size_t first = label_terms_.size();
      for (uint32_t k = row_corner_start_[row]; k < row_corner_start_[row + 1]; ++k) {
        const uint32_t corner = row_corners_[k], label = label_of(corner);
        const Eigen::Matrix3d& map = rhs_maps_[corner / 3];
        const int r = int(corner % 3);
        size_t same = first;
        while (same < label_terms_.size() && label_terms_[same].label != label) ++same;
        if (same == label_terms_.size()) {
          label_terms_.push_back({label, {map(r, 0), map(r, 1), map(r, 2)}});
        } else {
          for (int i = 0; i < 3; ++i) label_terms_[same].a[i] += map(r, i);
        }
      }
      row_term_start_.push_back(uint32_t(label_terms_.size()));
    }
    grouped_labels_ = labels;
    return;
  }
  // The GOP's first labelling, with the maps formed again face by face. Each row's distinct labels,
  // in the order of their first face: counted, then stored, so that the terms take exactly their
  // room; then the terms summed face after face, so that each sum is formed in face order as above.
  const std::vector<uint32_t>& start = row_corner_start_;
  const std::vector<uint32_t>& corners = row_corners_;
  auto for_each_distinct = [&](uint32_t row, auto&& take) {
    for (uint32_t k = start[row]; k < start[row + 1]; ++k) {
      uint32_t e = start[row];
      while (e < k && label_of(corners[e]) != label_of(corners[k])) ++e;
      if (e == k) take(label_of(corners[k]));
    }
  };
  size_t term_count = 0;
  for (uint32_t row = 0; row < free_count_; ++row) for_each_distinct(row, [&](uint32_t) { ++term_count; });
  std::vector<LabelTerm>().swap(label_terms_);
  label_terms_.reserve(term_count);
  row_term_start_.assign(1, 0);
  row_term_start_.reserve(size_t(free_count_) + 1);
  for (uint32_t row = 0; row < free_count_; ++row) {
    for_each_distinct(row, [&](uint32_t label) { label_terms_.push_back({label, {0, 0, 0}}); });
    row_term_start_.push_back(uint32_t(label_terms_.size()));
  }
  std::vector<uint8_t> started(label_terms_.size(), 0);
  for (size_t u = 0; u < used_faces_.size(); ++u) {
    const uint32_t j = used_faces_[u];
    const Eigen::Matrix3d map = rhs_map(u);
    for (int r = 0; r < 3; ++r) {
      const int32_t row = free_index_[faces_[3 * j + r]];
      if (row < 0) continue;
      uint32_t k = row_term_start_[size_t(row)];
      while (label_terms_[k].label != labels[j]) ++k;
      if (started[k]) {
        for (int i = 0; i < 3; ++i) label_terms_[k].a[i] += map(r, i);
      } else {
        for (int i = 0; i < 3; ++i) label_terms_[k].a[i] = map(r, i);
        started[k] = 1;
      }
    }
  }
  // Formed again if a second labelling comes: a GOP with labels per GOP needs them no more.
  std::vector<uint32_t>().swap(row_corner_start_);
  std::vector<uint32_t>().swap(row_corners_);
  grouped_labels_ = labels;
}

bool ReconstructionSystem::solve(const std::vector<uint32_t>& labels, const std::vector<Eigen::Matrix3d>& clusters,
                                 const std::vector<double>& anchor_positions, std::vector<double>& positions) {
  for (uint32_t j : used_faces_)
    if (labels[j] >= clusters.size()) return fail("label past the cluster count");
  // Factored before the terms are grouped and the right-hand side is formed: neither is held
  // beside the factorisation, the most memory the decoder needs at any time.
  if (!factor()) return false;
  if (labels != grouped_labels_) group_by_label(labels);
  positions.resize(size_t(vertex_count_) * 3);
  for (uint32_t v = 0; v < vertex_count_; ++v) {
    const int32_t row = free_index_[v];
    if (row < 0) continue;
    double x = 0, y = 0, z = 0;
    for (uint32_t k = row_term_start_[row]; k < row_term_start_[row + 1]; ++k) {
      const LabelTerm& t = label_terms_[k];
      const Eigen::Matrix3d& m = clusters[t.label];
      x += m(0, 0) * t.a[0] + m(0, 1) * t.a[1] + m(0, 2) * t.a[2];
      y += m(1, 0) * t.a[0] + m(1, 1) * t.a[1] + m(1, 2) * t.a[2];
      z += m(2, 0) * t.a[0] + m(2, 1) * t.a[1] + m(2, 2) * t.a[2];
    }
    positions[3 * v] = x, positions[3 * v + 1] = y, positions[3 * v + 2] = z;
  }
  return finish_solve(anchor_positions, positions);
}

bool ReconstructionSystem::solve_per_face(const std::vector<Eigen::Matrix3d>& face_matrices,
                                          const std::vector<double>& anchor_positions, std::vector<double>& positions) {
  if (!factor()) return false;
  positions.assign(size_t(vertex_count_) * 3, 0.0);
  for (size_t u = 0; u < used_faces_.size(); ++u) {
    const uint32_t j = used_faces_[u];
    Eigen::Matrix3d local = rhs_map(u) * face_matrices[j].transpose();  // row: corner, column: coordinate
    for (int r = 0; r < 3; ++r) {
      const uint32_t v = faces_[3 * j + r];
      if (free_index_[v] < 0) continue;
      for (int k = 0; k < 3; ++k) positions[3 * size_t(v) + k] += local(r, k);
    }
  }
  return finish_solve(anchor_positions, positions);
}

bool ReconstructionSystem::finish_solve(const std::vector<double>& anchor_positions, std::vector<double>& positions) {
  // positions holds each free vertex's right-hand side; the factor's permutation indexes vertices.
  for (const auto& e : anchor_coupling_)
    for (int k = 0; k < 3; ++k) positions[3 * size_t(e.row) + k] -= e.value * anchor_positions[3 * e.col + k];
  if (free_count_ > 0) factor_.solve3(positions.data(), scratch_);
  bool finite = true;
  for (uint32_t v = 0; v < vertex_count_; ++v) {
    if (free_index_[v] < 0) continue;
    for (int k = 0; k < 3; ++k) finite = finite && std::isfinite(positions[3 * v + k]);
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
