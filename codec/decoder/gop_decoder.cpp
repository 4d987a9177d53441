#include "codec/decoder/gop_decoder.h"

#include <Eigen/Dense>
#include <cmath>

namespace ltmc {

bool GopDecoder::start(const format::SequenceHeader& header, const std::vector<uint32_t>& faces, uint32_t key_frame,
                       const std::vector<double>& key_positions, const std::vector<uint32_t>& skipped_faces,
                       std::vector<uint32_t> anchors, std::string& error, ReconstructionSystem* prepared) {
  header_ = &header;
  faces_ = &faces;
  key_frame_ = key_frame;
  if (!vertex_order_) vertex_order_ = std::make_shared<SharedVertexOrder>(faces, header.vertex_count);
  anchors_ = std::move(anchors);
  if (prepared) {
    system_ = std::move(*prepared);
  } else {
    std::vector<uint8_t> face_used(header.face_count, 1);
    for (uint32_t j : skipped_faces) face_used[j] = 0;
    if (!system_.build(key_positions, faces, face_used, anchors_)) return error = system_.error(), false;
  }
  labels_.assign(header.face_count, 0);
  matrix_track_ = {};
  std::vector<int64_t> anchor_q;
  if (!quantise_anchor_positions(key_positions, anchors_, header.anchor_step, anchor_q))
    return error = "an anchor lies out of range for the anchor step", false;
  anchor_track_.start(std::move(anchor_q));
  mode_count_ = mode_frames_ = mode_frame_ = 0;
  return true;
}

bool GopDecoder::start_residual_modes(format::ResidualModeFields modes, ModeLayout layout, std::string& error) {
  const bool depth_first = layout.coefficients_depth_first;
  mode_count_ = mode_frames_ = mode_frame_ = 0;
  CoefficientOrder& order = depth_first ? depth_first_order_ : input_order_;
  if (order.earlier.start.empty())
    order = depth_first ? CoefficientOrder::depth_first(*faces_, header_->vertex_count)
                        : CoefficientOrder::input(*faces_, header_->vertex_count);
  PreparedModes prepared;
  if (!prepare_residual_modes(std::move(modes), layout, header_->anchor_step, order, prepared, error)) return false;
  adopt_residual_modes(std::move(prepared));
  return true;
}

bool GopDecoder::prepare_residual_modes(format::ResidualModeFields modes, ModeLayout layout, double anchor_step,
                                        const CoefficientOrder& order, PreparedModes& out, std::string& error) {
  out.mode_count = modes.mode_count;
  out.mode_frames = modes.mode_frames;
  if (!out.coefficients.reconstruct(modes.coefficient_residuals, out.mode_count, order))
    return error = "a mode coefficient leaves the quantised range", false;
  std::vector<int32_t>().swap(modes.coefficient_residuals);
  std::vector<int64_t> values;
  if (!reconstruct_mode_values(modes.mode_value_residuals, out.mode_count, layout.values_by_mode, values))
    return error = "a mode value leaves the quantised range", false;
  const double scale = std::ldexp(anchor_step, modes.coefficient_step_shift - modes.mode_step_log2);
  out.scaled_values.resize(values.size());
  for (size_t i = 0; i < values.size(); ++i) out.scaled_values[i] = double(values[i]) * scale;
  return true;
}

void GopDecoder::adopt_residual_modes(PreparedModes modes) {
  mode_count_ = modes.mode_count;
  mode_frames_ = modes.mode_frames;
  mode_frame_ = 0;
  mode_coefficients_ = std::move(modes.coefficients);
  scaled_mode_values_ = std::move(modes.scaled_values);
}

bool GopDecoder::decode_intermediate(format::IntermediateFrameChunk frame, std::vector<double>& positions,
                                     std::string& error) {
  const uint32_t k = frame.cluster_count;
  for (size_t i = 0; i < frame.changed_faces.size(); ++i) labels_[frame.changed_faces[i]] = frame.new_labels[i];
  std::vector<uint32_t>().swap(frame.changed_faces);
  std::vector<uint32_t>().swap(frame.new_labels);
  for (uint32_t label : labels_)
    if (label >= k) return error = "a face keeps a label past this frame's cluster count", false;
  const int matrix_step_log2 = header_->matrix_step_log2;
  if (matrix_track_.previous.size() != size_t(k) * 9) matrix_track_.start(quantised_identity(k, matrix_step_log2));
  std::vector<int64_t> matrices(size_t(k) * 9);
  std::vector<Eigen::Matrix3d> clusters(k);
  for (uint32_t c = 0; c < k; ++c) {
    for (int i = 0; i < 9; ++i)
      if (!matrix_track_.reconstruct(9 * c + i, frame.matrix_residuals[9 * c + i], matrices[9 * c + i]))
        return error = "a cluster matrix leaves the quantised range", false;
    clusters[c] = dequantise_matrix(&matrices[9 * c], matrix_step_log2);
  }
  matrix_track_.push(std::move(matrices));
  std::vector<int64_t> anchor_q(frame.anchor_residuals.size());
  std::vector<double> anchor_positions(anchor_q.size());
  for (size_t i = 0; i < anchor_q.size(); ++i) {
    if (!anchor_track_.reconstruct(i, frame.anchor_residuals[i], anchor_q[i]))
      return error = "an anchor leaves the quantised range", false;
    anchor_positions[i] = double(anchor_q[i]) * header_->anchor_step;
    if (!std::isfinite(anchor_positions[i])) return error = "an anchor position is not finite", false;
  }
  anchor_track_.push(std::move(anchor_q));
  // The GOP's first solve factors its system: after the file's first GOP, in the faces' order.
  if (!system_.factored() && key_frame_ > 0) system_.order_by(vertex_order_->get());
  if (!system_.solve(labels_, clusters, anchor_positions, positions)) return error = system_.error(), false;
  if (mode_count_ > 0) {
    mode_coefficients_.add_to(&scaled_mode_values_[size_t(mode_frame_) * mode_count_ * 3], positions, system_.scratch());
    ++mode_frame_;
  }
  return true;
}

}  // namespace ltmc
