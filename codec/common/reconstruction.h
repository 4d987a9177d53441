#pragma once
// The decoder's least-squares reconstruction (paper Eq. 5–9). Given a key frame, find positions x
// minimising Σⱼ ‖Tⱼ(x) − Sⱼ‖²_F, where Tⱼ(x) is face j's transform from the key frame to x and Sⱼ
// the matrix it should have. Tⱼ(x) = Xⱼ C Vⱼ⁻¹ with Xⱼ the face's three corners and its fourth
// vertex. Each fourth vertex appears in one face only, so it is eliminated exactly (a 4×4 Schur
// complement per face). What remains is an n×n symmetric matrix that depends on the key frame only:
// it is factored once, and every frame of the GOP costs one right-hand side and a solve. The
// factorisation waits for the first solve, so that a decoder hands out a GOP's key frame without
// it: a player's first frame (and a seek to a key frame) does not wait for work it does not need.
// Its null space is one translation per connected component; anchors, held at given positions,
// remove it.
#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "codec/common/sparse_cholesky.h"

namespace ltmc {

class ReconstructionSystem {
 public:
  explicit ReconstructionSystem(SolverBackend backend = SolverBackend::kDefault) : backend_(backend) {}

  // key_positions: 3 per vertex. face_used[j] == 0 leaves face j out (degenerate in the key frame).
  // anchors: ascending vertex indices. Every vertex that no used face touches must be an anchor, and
  // every connected component of the used faces must hold one; otherwise this fails. Assembles the
  // system; factor() (or the first solve) factors it. `faces` must outlive the solves (the system
  // reads them, rather than holding a copy of the sequence's faces).
  bool build(const std::vector<double>& key_positions, const std::vector<uint32_t>& faces,
             const std::vector<uint8_t>& face_used, const std::vector<uint32_t>& anchors);
  // Between build() and the factorisation: a fill-reducing order of all the vertices
  // (fill_reducing_vertex_order), in which the system's free vertices are then factored instead of
  // one the library chooses. An empty order, or one that is not a permutation, changes nothing.
  void order_by(const std::vector<uint32_t>& vertex_order);
  bool factored() const { return factored_; }
  // Groups the faces' right-hand-side terms by these labels (one per face) now, as the first solve
  // with them would: a decoder preparing a GOP on another thread does its first labelling's work.
  void group_labels(const std::vector<uint32_t>& labels) {
    if (labels != grouped_labels_) group_by_label(labels);
  }
  // Factors the system built, once; false (with error()) when it is not numerically positive
  // definite. Callers that share the system between threads call it before they solve.
  bool factor();

  // One target frame: face j should have the transform cluster_matrices[labels[j]]. anchor_positions
  // holds x y z per anchor. Writes 3 positions per vertex. Never produces NaN: a non-finite result fails.
  bool solve(const std::vector<uint32_t>& labels, const std::vector<Eigen::Matrix3d>& cluster_matrices,
             const std::vector<double>& anchor_positions, std::vector<double>& positions);
  // The same with a matrix per face (used to check the exact reconstruction).
  bool solve_per_face(const std::vector<Eigen::Matrix3d>& face_matrices, const std::vector<double>& anchor_positions,
                      std::vector<double>& positions);

  const std::string& error() const { return error_; }
  // The solve's work memory (4 doubles per free vertex), idle between solves: a caller may use it
  // for its own work on the frame (the decoder sums the residual modes in it) instead of holding
  // as much again.
  std::vector<double>& scratch() { return scratch_; }

 private:
  // Each free row's right-hand side is Σ over its faces of S_label · aᵀ, with a the face's
  // rhs-map row for that corner. Faces of one row that share a label share S, so their a are
  // summed once per labelling: the frame then costs one 3×3 product per (row, distinct label).
  struct LabelTerm {
    uint32_t label;
    double a[3];
  };
  // Used face u's rhs map, stored or formed again from the key frame (the same bits either way).
  Eigen::Matrix3d rhs_map(size_t u) const;
  // Each free row's corners (used face · 3 + corner), in face order: start has free_count_ + 1 offsets.
  void corners_by_row(std::vector<uint32_t>& start, std::vector<uint32_t>& corners) const;
  void group_by_label(const std::vector<uint32_t>& labels);
  bool finish_solve(const std::vector<double>& anchor_positions, std::vector<double>& positions);
  bool fail(const std::string& message) {
    error_ = message;
    return false;
  }

  uint32_t vertex_count_ = 0;
  const uint32_t* faces_ = nullptr;  // build()'s, which must outlive the solves
  std::vector<uint32_t> used_faces_;        // indices of the faces in the system
  // Per used face, its corners' right-hand side is E Sᵀ with E its rhs map. The maps are formed
  // again from the key frame for a GOP's first labelling, which is all a GOP with labels per GOP
  // has (elephant-gallop: 6 MB less, 72 bytes per face against the key frame's 24 per vertex),
  // and kept from its second on, as labels per frame need them every frame.
  std::vector<float> key_as_float_;   // the key frame, if floats hold it exactly
  std::vector<double> key_positions_;  // else
  std::vector<Eigen::Matrix3d> rhs_maps_;
  uint32_t labellings_ = 0;  // grouped since build()
  std::vector<int32_t> free_index_;         // vertex -> row in the system, or -1 for an anchor
  std::vector<uint32_t> anchors_;
  std::vector<MatrixEntry> anchor_coupling_;  // (free vertex, anchor slot, value): moves anchors to the rhs
  LowerTriangle lower_;                       // the system, until it is factored
  std::vector<uint32_t> row_order_;           // build()'s vertex order as free rows, until then
  bool factored_ = false;
  LdltFactor factor_;
  SolverBackend backend_;
  std::vector<uint32_t> row_corner_start_;     // per free row, into row_corners_
  std::vector<uint32_t> row_corners_;          // each row's corners, used face · 3 + corner, in face order
  std::vector<uint32_t> grouped_labels_;       // the labelling the terms below were summed for
  std::vector<uint32_t> row_term_start_;       // per free row, into label_terms_
  std::vector<LabelTerm> label_terms_;
  std::vector<double> scratch_;                // the solve's, reused from frame to frame
  uint32_t free_count_ = 0;
  std::string error_;
};

}  // namespace ltmc
