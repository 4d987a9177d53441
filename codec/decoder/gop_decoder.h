#pragma once
// The decoder's state for the GOP being decoded (spec §3.3 to §3.5): the solver factored on its key
// frame, the anchors and labels in force, the predictions of the cluster matrices and anchor
// positions, and its residual modes. Each call checks what the bytes say against the ranges the
// spec allows and fails with a message (no frame or byte position: the sequence decoder adds it).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "codec/common/frame_prediction.h"
#include "codec/common/reconstruction.h"
#include "codec/common/residual_modes.h"
#include "codec/decoder/shared_vertex_order.h"
#include "format/intermediate_frame_chunk.h"
#include "format/residual_modes_chunk.h"
#include "format/sequence_header.h"

namespace ltmc {

// A GOP's residual modes ready to use, as start_residual_modes forms them from its fields.
struct PreparedModes {
  uint32_t mode_count = 0;
  uint32_t mode_frames = 0;
  ModeCoefficients coefficients;
  std::vector<double> scaled_values;  // frame by frame, 3 per mode: value · coefficient step
};

class GopDecoder {
 public:
  // A new GOP on its decoded key frame (3 per vertex, input order), with the faces its KEYF skips
  // and its anchors (ascending). `faces` are the sequence's, which must outlive the decoder.
  // `key_frame` is its frame index. `prepared`, if given, is the system already built on this key
  // frame and factored (key_frame_prefetch.h), taken in place of building it again.
  bool start(const format::SequenceHeader& header, const std::vector<uint32_t>& faces, uint32_t key_frame,
             const std::vector<double>& key_positions, const std::vector<uint32_t>& skipped_faces,
             std::vector<uint32_t> anchors, std::string& error, ReconstructionSystem* prepared = nullptr);
  // The GOP's residual modes, from its KEYF (1.2) or the RMOD after it (1.3), laid out as its KEYF
  // says (flag bits 5 and 6, since 1.7). Taken by value: the coefficients' residuals are freed as
  // soon as they are spent.
  bool start_residual_modes(format::ResidualModeFields modes, ModeLayout layout, std::string& error);
  // What start_residual_modes does, in two: forming the modes (any thread; `order` is the one
  // the layout names, coefficient_order()), and taking them for the GOP.
  static bool prepare_residual_modes(format::ResidualModeFields modes, ModeLayout layout, double anchor_step,
                                     const CoefficientOrder& order, PreparedModes& out, std::string& error);
  void adopt_residual_modes(PreparedModes modes);
  // The coefficient order of that layout, once a GOP has built it (null before): it depends on the
  // faces alone and is never written again, so another thread may read it.
  const CoefficientOrder* coefficient_order(bool depth_first) const {
    const CoefficientOrder& order = depth_first ? depth_first_order_ : input_order_;
    return order.earlier.start.empty() ? nullptr : &order;
  }
  // The next intermediate frame's positions (3 per vertex), from its parsed INTF. Taken by value:
  // its label changes (a GOP's first frame has one per face) are freed before the solve, whose
  // first factors the system.
  bool decode_intermediate(format::IntermediateFrameChunk frame, std::vector<double>& positions,
                           std::string& error);

  uint32_t anchor_count() const { return uint32_t(anchors_.size()); }
  // The faces' fill-reducing vertex order, for the systems of every GOP but the file's first
  // (whose wait at open it would lengthen: nested dissection costs more than it saves on one
  // factorisation, codec/common/vertex_order.h). Made at the first start(), computed when a
  // system first needs it.
  std::shared_ptr<SharedVertexOrder> vertex_order() const { return vertex_order_; }
  // True while the GOP's residual modes cover frames not decoded yet: it may not end there.
  bool modes_pending() const { return mode_frame_ < mode_frames_; }
  // True when its residual modes cover no further intermediate frame.
  bool modes_used_up() const { return mode_count_ > 0 && mode_frame_ == mode_frames_; }
  // The intermediate frames its residual modes still cover; without modes, any number.
  uint32_t mode_frames_left() const { return mode_count_ > 0 ? mode_frames_ - mode_frame_ : UINT32_MAX; }
  // A seek leaves the GOP: what its modes covered no longer matters.
  void leave() { mode_frames_ = mode_frame_ = 0; }

 private:
  const format::SequenceHeader* header_ = nullptr;
  const std::vector<uint32_t>* faces_ = nullptr;
  std::vector<uint32_t> anchors_;
  ReconstructionSystem system_;
  std::shared_ptr<SharedVertexOrder> vertex_order_;
  uint32_t key_frame_ = 0;
  std::vector<uint32_t> labels_;        // per face, as the INTFs' label changes leave them
  ConstantVelocityTrack matrix_track_;  // quantised cluster matrices, 9 per cluster
  ConstantVelocityTrack anchor_track_;
  // The residual modes (format 1.2); mode_count_ 0 when the GOP has none.
  uint32_t mode_count_ = 0;
  uint32_t mode_frames_ = 0;  // the intermediate frames they cover
  ModeCoefficients mode_coefficients_;
  std::vector<double> scaled_mode_values_;  // frame by frame, 3 per mode: value · coefficient step
  uint32_t mode_frame_ = 0;                 // the next intermediate frame's row in scaled_mode_values_
  // From the faces, each built at the first GOP with modes that needs it.
  CoefficientOrder input_order_, depth_first_order_;
};

}  // namespace ltmc
