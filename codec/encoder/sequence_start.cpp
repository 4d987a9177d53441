#include "codec/encoder/sequence_start.h"

#include <cmath>
#include <cstdio>

#include "codec/common/key_frame_decoding.h"  // same_triangles
#include "codec/encoder/gop_encoder.h"  // most_clusters
#include "format/connectivity_chunk.h"
#include "format/container.h"
#include "format/residual_modes_chunk.h"  // the modes' limits

namespace ltmc {

bool check_options(const EncoderOptions& options, std::string& error) {
  if (options.gop_length == 0 || options.clusters == 0) return error = "GOP length and clusters must be positive", false;
  if (options.key_frame_qp < 0 || options.key_frame_qp > kMaxKeyFrameQp)
    return error = "key-frame qp must be in 1.." + std::to_string(kMaxKeyFrameQp), false;
  if (options.residual_modes > format::kMaxResidualModes)
    return error = "at most " + std::to_string(format::kMaxResidualModes) + " residual modes", false;
  if (std::abs(options.anchor_step_log2 - options.mode_coefficient_step_log2) > format::kMaxCoefficientStepShift ||
      options.mode_value_step_log2 < 1 || options.mode_value_step_log2 > format::kMaxModeStepLog2)
    return error = "residual mode steps out of range", false;
  return true;
}

bool check_frame(uint32_t index, const std::vector<double>& frame, uint32_t vertex_count, std::string& error) {
  if (frame.size() != size_t(vertex_count) * 3)
    return error = "frame " + std::to_string(index) + " has " + std::to_string(frame.size() / 3) +
                   " vertices, not " + std::to_string(vertex_count),
           false;
  for (size_t i = 0; i < frame.size(); ++i) {
    if (!std::isfinite(frame[i]))
      return error = "frame " + std::to_string(index) + " has a coordinate that is not finite", false;
    if (std::fabs(frame[i]) > kLargestCoordinate) {
      char value[32];
      std::snprintf(value, sizeof value, "%.3g", frame[i]);
      return error = "frame " + std::to_string(index) + " has a coordinate of " + value + ", beyond the largest (1e18)",
             false;
    }
  }
  return true;
}

bool start_sequence(const EncoderOptions& options, const std::vector<uint32_t>& input_faces, uint32_t vertex_count,
                    uint32_t frame_count, const std::vector<double>& first_frame, SequenceStart& start,
                    std::string& error) {
  format::SequenceHeader& header = start.header;
  header.vertex_count = vertex_count;
  header.face_count = uint32_t(input_faces.size() / 3);
  header.frame_count = frame_count;
  header.frames_per_second = options.frames_per_second;
  header.gop_length = options.gop_length;
  header.max_clusters = most_clusters(options);
  header.key_frame_qp = uint8_t(key_frame_qp_of(options));
  header.matrix_step_log2 = uint8_t(options.matrix_step_log2);
  header.anchor_step =
      options.anchor_step > 0 ? options.anchor_step : default_anchor_step(first_frame, options.anchor_step_log2);

  // GOP 0's key frame is coded here, before the GOPs, because it decides the face order: unless
  // the input's is to be kept, the file's faces are those of its Draco mesh (CONK), which the
  // decoder has anyway, so the connectivity costs nothing. (Draco's order depends on the
  // connectivity alone.) Meshes whose triangles Draco does not give back exactly (faces that
  // repeat a corner, points that no face ties to one vertex) keep CONN.
  if (!encode_key_frame(first_frame, input_faces, key_frame_qp_of(options), start.first_key, error))
    return error = "frame 0: " + error, false;
  const bool faces_from_key_frame = !options.keep_face_order && !start.first_key.faces.empty() &&
                                    same_triangles(start.first_key.faces, input_faces);
  start.faces = faces_from_key_frame ? start.first_key.faces : input_faces;
  // CONK's payload now: GOP 0 takes the coded key frame.
  start.connectivity_type = faces_from_key_frame ? format::kKeyFrameConnectivityChunk : format::kConnectivityChunk;
  start.connectivity = faces_from_key_frame ? format::serialize_key_frame_connectivity(start.first_key.point_vertices)
                                            : format::serialize_connectivity(start.faces);
  // A target fits residual modes whatever residual_modes says.
  const bool modes_possible = options.residual_modes > 0 || options.target.measure != EncoderTarget::Measure::kNone;
  start.coefficient_order = modes_possible ? CoefficientOrder::depth_first(start.faces, vertex_count) : CoefficientOrder{};
  return true;
}

}  // namespace ltmc
