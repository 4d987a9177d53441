#include "codec/encoder.h"

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "bitstream/byte_writer.h"
#include "codec/anchors.h"
#include "codec/bounding_box.h"
#include "codec/frame_prediction.h"
#include "codec/key_frame_coding.h"
#include "codec/kmeans.h"
#include "codec/local_frame.h"
#include "codec/principal_components.h"
#include "codec/reconstruction.h"
#include "codec/residual_modes.h"
#include "format/connectivity_chunk.h"
#include "format/container.h"
#include "format/intermediate_frame_chunk.h"
#include "format/key_frame_chunk.h"
#include "format/residual_modes_chunk.h"
#include "format/seek_index_chunk.h"
#include "format/sequence_header.h"

namespace ltmc {
namespace {

constexpr uint64_t kKMeansSeed = 0x4C544D43u;  // "LTMC"

std::vector<int64_t> quantise_anchors(const std::vector<double>& positions, const std::vector<uint32_t>& anchors,
                                      double step) {
  std::vector<int64_t> q;
  q.reserve(anchors.size() * 3);
  for (uint32_t a : anchors)
    for (int k = 0; k < 3; ++k) {
      double scaled = positions[3 * a + k] / step;
      if (!quantised_in_range(scaled)) return {};  // the caller reports it
      q.push_back(std::llround(scaled));
    }
  return q;
}

bool fits_int32(int64_t v) { return v >= INT32_MIN && v <= INT32_MAX; }

// Everything the encoder keeps about the GOP's key frame.
struct KeyFrameState {
  std::vector<double> decoded;
  std::vector<uint8_t> face_used;
  std::vector<Eigen::Matrix3d> frame;          // V per used face (identity for the others)
  std::vector<Eigen::Matrix3d> frame_inverse;  // V⁻¹ per used face
  std::vector<uint32_t> anchors;
};

// What is shared by every GOP of a sequence.
struct SequenceContext {
  const EncoderOptions& options;
  const std::vector<uint32_t>& faces;      // the file's face order: every face index refers to it
  const std::vector<uint32_t>& key_faces;  // the input's, which key frames give Draco (same triangles)
  uint32_t vertex_count;
  uint32_t face_count;
  double anchor_step;
  const LowerNeighbours& lower_neighbours;  // for the residual modes' coefficients
  int coefficient_step_shift;               // their step is anchor_step · 2^this
};

// One GOP's chunks, ready to be written in order. The key frame's vertex map is always filled in:
// whether it is sent or is "the same as before" depends on the GOP before, and is settled when the
// GOPs are joined.
struct CodedGop {
  format::KeyFrameChunk key_chunk;
  std::vector<std::vector<uint8_t>> intermediate_payloads;
  std::vector<FrameRecord> intermediate_records;
  std::string error;
};

// Fits the GOP's residual modes and codes them into its key frame. Anchors keep their sent positions.
// The modes only refine the frames, so a GOP whose modes cannot be coded (a value out of range)
// goes without them. Their count is held to what a decoder with the default limits accepts.
void code_residual_modes(const SequenceContext& sequence, const std::vector<std::vector<double>>& residuals,
                         format::KeyFrameChunk& key_chunk) {
  const EncoderOptions& options = sequence.options;
  const format::DecodeLimits limits;
  const uint64_t frames = residuals.size();
  const uint64_t base = format::estimated_decoder_memory(sequence.vertex_count, sequence.face_count, options.clusters);
  const uint64_t per_mode = (uint64_t(sequence.vertex_count) + 3 * frames) * format::kBytesPerModeNumber;
  uint64_t affordable = base < limits.max_memory_bytes ? (limits.max_memory_bytes - base) / per_mode : 0;
  affordable = std::min(affordable, format::kMaxModeValues / (3 * frames));
  ModeFitOptions fit;
  fit.modes = uint32_t(std::min<uint64_t>(options.residual_modes, affordable));
  fit.coefficient_step = std::ldexp(sequence.anchor_step, sequence.coefficient_step_shift);
  fit.mode_step_log2 = options.mode_value_step_log2;
  fit.dead_zone = options.mode_dead_zone;
  fit.min_energy_per_vertex = options.mode_min_energy;
  QuantisedModes modes;
  if (fit.modes == 0 || !fit_residual_modes(residuals, sequence.lower_neighbours, key_chunk.anchors, fit, modes) ||
      modes.modes == 0)
    return;
  key_chunk.modes.mode_count = modes.modes;
  key_chunk.modes.coefficient_step_shift = sequence.coefficient_step_shift;
  key_chunk.modes.mode_step_log2 = options.mode_value_step_log2;
  key_chunk.modes.mode_frames = uint32_t(frames);
  if (!mode_value_residuals(modes.values, modes.modes, key_chunk.modes.mode_value_residuals) ||
      !coefficient_residuals(modes.coefficients, modes.modes, sequence.lower_neighbours,
                             key_chunk.modes.coefficient_residuals)) {
    key_chunk.modes.mode_count = key_chunk.modes.mode_frames = 0;
    key_chunk.modes.mode_value_residuals.clear();
    key_chunk.modes.coefficient_residuals.clear();
  }
}

// Encodes the GOP whose key frame is frames[0]; frames[m] is frame key + m.
// `precoded`, if given, is frames[0]'s key frame, already coded.
bool encode_gop(const SequenceContext& sequence, uint32_t key, const std::vector<std::vector<double>>& frames,
                CodedKeyFrame* precoded, CodedGop& gop) {
  const EncoderOptions& options = sequence.options;
  const std::vector<uint32_t>& faces = sequence.faces;
  const uint32_t face_count = sequence.face_count;
  std::string& error = gop.error;
  // Key frame: Draco, then everything the solver needs from what the decoder will see.
  CodedKeyFrame coded;
  if (precoded)
    coded = std::move(*precoded);
  else if (!encode_key_frame(frames[0], sequence.key_faces, options.key_frame_qp, coded, error))
    return error = "frame " + std::to_string(key) + ": " + error, false;
  KeyFrameState state;
  state.decoded = std::move(coded.decoded);
  state.face_used.assign(face_count, 0);
  format::KeyFrameChunk& chunk = gop.key_chunk;
  chunk.frame_index = key;
  for (uint32_t j = 0; j < face_count; ++j) {
    const uint32_t* f = &faces[3 * j];
    const double* p = state.decoded.data();
    if (frame_is_usable(p + 3 * f[0], p + 3 * f[1], p + 3 * f[2])) {
      state.face_used[j] = 1;
    } else {
      chunk.skipped_faces.push_back(j);
    }
  }
  state.anchors = choose_anchors(state.decoded, faces, state.face_used, options.extra_anchors);
  for (uint32_t j = 0; j < face_count; ++j) {
    const uint32_t* f = &faces[3 * j];
    const double* p = state.decoded.data();
    Eigen::Matrix3d v = Eigen::Matrix3d::Identity();
    if (state.face_used[j]) v = local_frame(p + 3 * f[0], p + 3 * f[1], p + 3 * f[2]);
    state.frame.push_back(v);
    state.frame_inverse.push_back(state.face_used[j] ? Eigen::Matrix3d(v.inverse()) : v);
  }
  // The decoder must be able to build its system from this key frame; check it here.
  ReconstructionSystem system;
  if (!system.build(state.decoded, faces, state.face_used, state.anchors))
    return error = "frame " + std::to_string(key) + ": " + system.error(), false;
  chunk.draco_mesh = std::move(coded.draco_mesh);
  chunk.has_vertex_map = true;
  chunk.vertex_map = std::move(coded.vertex_map);
  chunk.loose_positions = std::move(coded.loose_positions);
  chunk.anchors = state.anchors;

  // Intermediate frames: each used face's transform from the decoded key frame to every frame
  // (Eq. 4), then labels (per GOP or per frame) and one matrix per cluster.
  const uint32_t intermediate_count = uint32_t(frames.size() - 1);
  std::vector<uint32_t> used;
  for (uint32_t j = 0; j < face_count; ++j)
    if (state.face_used[j]) used.push_back(j);
  // transforms[m]: 9 floats per used face for intermediate frame m.
  std::vector<std::vector<float>> transforms(intermediate_count);
  for (uint32_t m = 0; m < intermediate_count; ++m) {
    const std::vector<double>& frame = frames[m + 1];
    transforms[m].resize(used.size() * 9);
    for (size_t u = 0; u < used.size(); ++u) {
      const uint32_t* f = &faces[3 * used[u]];
      Eigen::Matrix3d q =
          local_frame(&frame[3 * f[0]], &frame[3 * f[1]], &frame[3 * f[2]]) * state.frame_inverse[used[u]];
      for (int i = 0; i < 9; ++i) transforms[m][9 * u + i] = float(q(i / 3, i % 3));
    }
  }
  std::vector<uint32_t> gop_labels;  // per used face, when labels are fixed for the GOP
  uint32_t gop_k = 0;
  if (options.labels_per_gop && intermediate_count > 0) {
    // A face's whole trajectory of transforms is one point: faces that move alike share a label.
    const size_t dim = size_t(9) * intermediate_count;
    std::vector<float> trajectories(used.size() * dim);
    for (size_t u = 0; u < used.size(); ++u)
      for (uint32_t m = 0; m < intermediate_count; ++m)
        std::copy_n(&transforms[m][9 * u], 9, &trajectories[u * dim + 9 * m]);
    size_t cluster_dim = dim;
    if (options.trajectory_components > 0 && options.trajectory_components < dim) {
      trajectories = project_on_principal_components(trajectories, dim, options.trajectory_components);
      cluster_dim = options.trajectory_components;
    }
    KMeansResult clusters = kmeans(trajectories, cluster_dim, options.clusters, nullptr, options.kmeans_iterations,
                                   kKMeansSeed + key);
    gop_labels = std::move(clusters.labels);
    gop_k = clusters.k;
  }

  const int matrix_bits = options.matrix_step_log2;
  const double step = sequence.anchor_step;
  std::vector<uint32_t> labels(face_count, 0);
  std::vector<float> centroids;
  ConstantVelocityTrack matrix_track;
  ConstantVelocityTrack track;
  track.start(quantise_anchors(state.decoded, state.anchors, step));
  if (track.previous.size() != state.anchors.size() * 3)
    return error = "frame " + std::to_string(key) + ": the mesh lies too far from the origin for its size", false;
  std::vector<format::IntermediateFrameChunk> intermediates(intermediate_count);
  // With residual modes: what the decoder's solve misses in each frame (original minus reconstruction).
  const bool with_modes = options.residual_modes > 0 && intermediate_count > 0;
  std::vector<std::vector<double>> residuals(with_modes ? intermediate_count : 0);
  for (uint32_t m = 0; m < intermediate_count; ++m) {
    const uint32_t t = key + 1 + m;
    const std::vector<double>& target = frames[m + 1];
    std::vector<uint32_t> frame_labels;
    uint32_t k;
    if (options.labels_per_gop) {
      frame_labels = gop_labels;
      k = gop_k;
    } else {
      KMeansResult clusters = kmeans(transforms[m], 9, options.clusters, centroids.empty() ? nullptr : &centroids,
                                     options.kmeans_iterations, kKMeansSeed + t);
      centroids = clusters.centroids;
      frame_labels = std::move(clusters.labels);
      k = clusters.k;
    }
    k = std::max<uint32_t>(k, 1);
    if (matrix_track.previous.size() != size_t(k) * 9) matrix_track.start(quantised_identity(k, matrix_bits));

    // One matrix per cluster, the least-squares fit over its faces (Eq. 10).
    std::vector<Eigen::Matrix3d> cross(k, Eigen::Matrix3d::Zero()), gram(k, Eigen::Matrix3d::Zero());
    for (size_t u = 0; u < used.size(); ++u) {
      uint32_t c = frame_labels[u];
      const uint32_t* f = &faces[3 * used[u]];
      const Eigen::Matrix3d& v = state.frame[used[u]];
      cross[c] += local_frame(&target[3 * f[0]], &target[3 * f[1]], &target[3 * f[2]]) * v.transpose();
      gram[c] += v * v.transpose();
    }
    format::IntermediateFrameChunk& intermediate = intermediates[m];
    intermediate.frame_index = t;
    intermediate.cluster_count = k;
    std::vector<int64_t> quantised(size_t(k) * 9);
    for (uint32_t c = 0; c < k; ++c) {
      Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();
      Eigen::FullPivLU<Eigen::Matrix3d> lu(gram[c]);
      if (lu.isInvertible()) matrix = cross[c] * lu.inverse();
      for (int i = 0; i < 9; ++i) {
        double scaled = std::ldexp(matrix(i / 3, i % 3), matrix_bits);
        if (!std::isfinite(scaled) || !quantised_in_range(scaled) || std::fabs(scaled) > 1e9)
          return error = "frame " + std::to_string(t) + ": a cluster matrix is out of range", false;
        // The residual against the prediction, rounded towards zero by the dead zone: a value
        // within (0.5 + dead zone) steps of the prediction is sent as "as predicted", the
        // commonest and cheapest symbol, and no coded value is off by more than that. The
        // prediction runs on the coded values, so the error does not build up.
        const int64_t predicted = matrix_track.predict(9 * c + i);
        const double offset = scaled - double(predicted);
        const double magnitude = std::floor(std::fabs(offset) + 0.5 - options.matrix_dead_zone);
        int64_t residual = magnitude > 0 ? int64_t(std::copysign(magnitude, offset)) : 0;
        quantised[9 * c + i] = predicted + residual;
        if (!fits_int32(residual))
          return error = "frame " + std::to_string(t) + ": a cluster matrix changed too fast to code", false;
        intermediate.matrix_residuals.push_back(int32_t(residual));
      }
    }
    std::vector<Eigen::Matrix3d> decoded_matrices;
    if (with_modes)
      for (uint32_t c = 0; c < k; ++c) decoded_matrices.push_back(dequantise_matrix(&quantised[9 * c], matrix_bits));
    matrix_track.push(std::move(quantised));

    for (size_t u = 0; u < used.size(); ++u) {
      uint32_t j = used[u];
      if (frame_labels[u] != labels[j]) {
        intermediate.changed_faces.push_back(j);
        intermediate.new_labels.push_back(frame_labels[u]);
        labels[j] = frame_labels[u];
      }
    }
    intermediate.has_label_changes = !intermediate.changed_faces.empty();

    std::vector<int64_t> anchor_q = quantise_anchors(target, state.anchors, step);
    if (anchor_q.size() != state.anchors.size() * 3)
      return error = "frame " + std::to_string(t) + ": an anchor lies too far from the origin", false;
    for (size_t i = 0; i < anchor_q.size(); ++i) {
      int64_t residual = anchor_q[i] - track.predict(i);
      if (!fits_int32(residual)) return error = "frame " + std::to_string(t) + ": an anchor moved too far to code", false;
      intermediate.anchor_residuals.push_back(int32_t(residual));
    }
    if (with_modes) {
      // The decoder's reconstruction of this frame, exactly as it will form it.
      std::vector<double> anchor_positions(anchor_q.size());
      for (size_t i = 0; i < anchor_q.size(); ++i) anchor_positions[i] = double(anchor_q[i]) * step;
      std::vector<double>& residual = residuals[m];
      if (!system.solve(labels, decoded_matrices, anchor_positions, residual))
        return error = "frame " + std::to_string(t) + ": " + system.error(), false;
      for (size_t i = 0; i < residual.size(); ++i) residual[i] = target[i] - residual[i];
    }
    track.push(std::move(anchor_q));
  }

  if (with_modes) code_residual_modes(sequence, residuals, gop.key_chunk);
  for (const format::IntermediateFrameChunk& intermediate : intermediates) {
    format::IntermediateFrameLayout layout;
    gop.intermediate_payloads.push_back(format::serialize(intermediate, face_count, &layout));
    FrameRecord record;
    record.frame = intermediate.frame_index;
    record.clusters = intermediate.cluster_count;
    record.bytes.labels = layout.label_bytes;
    record.bytes.matrices = layout.matrix_bytes;
    record.bytes.anchors = layout.anchor_bytes;
    record.bytes.container = layout.header_bytes + format::kChunkOverhead;
    gop.intermediate_records.push_back(record);
  }
  return true;
}

}  // namespace

double default_anchor_step(const std::vector<double>& first_frame, int anchor_step_log2) {
  return std::ldexp(std::max(BoundingBox::of(first_frame).diagonal(), 1e-9), -anchor_step_log2);
}

bool encode_sequence(const EncoderOptions& options, const std::vector<uint32_t>& input_faces, uint32_t vertex_count,
                     uint32_t frame_count, const FrameSource& source, std::vector<uint8_t>& out, PartSizes& sizes,
                     std::string& error, const ProgressCallback& progress, std::vector<FrameRecord>* frame_records) {
  sizes = PartSizes{};
  if (frame_records) frame_records->clear();
  const uint32_t face_count = uint32_t(input_faces.size() / 3);
  if (frame_count == 0 || vertex_count == 0 || face_count == 0) return error = "nothing to encode", false;
  if (options.gop_length == 0 || options.clusters == 0) return error = "GOP length and clusters must be positive", false;
  if (options.key_frame_qp < 1 || options.key_frame_qp > 30) return error = "key-frame qp must be in 1..30", false;
  if (options.residual_modes > format::kMaxResidualModes)
    return error = "at most " + std::to_string(format::kMaxResidualModes) + " residual modes", false;
  if (std::abs(options.anchor_step_log2 - options.mode_coefficient_step_log2) > format::kMaxCoefficientStepShift ||
      options.mode_value_step_log2 < 1 || options.mode_value_step_log2 > format::kMaxModeStepLog2)
    return error = "residual mode steps out of range", false;

  // Threads read their frames themselves (parsing them is a good part of the work); progress is
  // reported one call at a time.
  std::mutex progress_mutex;
  uint32_t frames_done = 0;
  auto read_frame = [&](uint32_t index, std::vector<double>& frame, std::string& frame_error) {
    if (!source(index, frame, frame_error)) return false;
    if (frame.size() != size_t(vertex_count) * 3) {
      frame_error = "frame " + std::to_string(index) + " has " + std::to_string(frame.size() / 3) +
                    " vertices, not " + std::to_string(vertex_count);
      return false;
    }
    for (double v : frame)
      if (!std::isfinite(v))
        return frame_error = "frame " + std::to_string(index) + " has a coordinate that is not finite", false;
    return true;
  };
  auto frames_finished = [&](uint32_t count) {
    std::lock_guard<std::mutex> lock(progress_mutex);
    frames_done += count;
    if (progress) progress(frames_done);
  };

  std::vector<double> first_frame;
  if (!read_frame(0, first_frame, error)) return false;
  format::SequenceHeader header;
  header.vertex_count = vertex_count;
  header.face_count = face_count;
  header.frame_count = frame_count;
  header.frames_per_second = options.frames_per_second;
  header.gop_length = options.gop_length;
  header.max_clusters = options.clusters;
  header.key_frame_qp = uint8_t(options.key_frame_qp);
  header.matrix_step_log2 = uint8_t(options.matrix_step_log2);
  header.anchor_step =
      options.anchor_step > 0 ? options.anchor_step : default_anchor_step(first_frame, options.anchor_step_log2);

  // GOP 0's key frame is coded here, before the GOPs, because it decides the face order: unless
  // the input's is to be kept, the file's faces are those of its Draco mesh (CONK), which the
  // decoder has anyway, so the connectivity costs nothing. (Draco's order depends on the
  // connectivity alone.) Meshes whose triangles Draco does not give back exactly (faces that
  // repeat a corner, points that no face ties to one vertex) keep CONN.
  CodedKeyFrame first_key;
  if (!encode_key_frame(first_frame, input_faces, options.key_frame_qp, first_key, error))
    return error = "frame 0: " + error, false;
  const bool faces_from_key_frame =
      !options.keep_face_order && !first_key.faces.empty() && same_triangles(first_key.faces, input_faces);
  const std::vector<uint32_t> faces = faces_from_key_frame ? first_key.faces : input_faces;
  const std::vector<uint32_t> point_vertices = faces_from_key_frame ? first_key.point_vertices : std::vector<uint32_t>{};

  // GOPs are handed out in order to the threads; each one's result waits in its slot. A failure
  // stops further GOPs from starting, and every GOP before it still finishes, so the error
  // reported is always the earliest GOP's, as with one thread.
  // A key frame every gop_length frames, except that a last GOP shorter than half of that joins the
  // one before: a key frame and a set of residual modes for a handful of frames cost more than
  // the longer GOP's extra error.
  uint32_t gop_count = uint32_t((uint64_t(frame_count) + options.gop_length - 1) / options.gop_length);
  if (gop_count > 1 && 2 * (uint64_t(frame_count) - uint64_t(gop_count - 1) * options.gop_length) < options.gop_length)
    --gop_count;
  const LowerNeighbours lower_neighbours =
      options.residual_modes > 0 ? LowerNeighbours::of(faces, vertex_count) : LowerNeighbours{};
  const SequenceContext context{options, faces, input_faces, vertex_count, face_count, header.anchor_step, lower_neighbours,
                                options.anchor_step_log2 - options.mode_coefficient_step_log2};
  std::vector<CodedGop> gops(gop_count);
  std::vector<uint8_t> gop_ok(gop_count, 0);
  std::atomic<uint32_t> next_gop{0};
  std::atomic<bool> failed{false};
  auto worker = [&]() {
    for (;;) {
      if (failed.load()) return;
      const uint32_t g = next_gop.fetch_add(1);
      if (g >= gop_count) return;
      const uint32_t key = g * options.gop_length;
      const uint32_t end =
          g + 1 == gop_count ? frame_count : uint32_t(std::min<uint64_t>(uint64_t(key) + options.gop_length, frame_count));
      std::vector<std::vector<double>> frames(end - key);
      bool ok = true;
      // Frame 0 was read (and checked) for the header already; only the thread of GOP 0 takes it.
      if (key == 0) frames[0] = std::move(first_frame);
      for (uint32_t t = key == 0 ? 1 : key; t < end && ok; ++t) ok = read_frame(t, frames[t - key], gops[g].error);
      ok = ok && encode_gop(context, key, frames, key == 0 ? &first_key : nullptr, gops[g]);
      gop_ok[g] = ok;
      if (!ok) {
        failed = true;
        return;
      }
      frames_finished(end - key);
    }
  };
  const uint32_t thread_count = std::max<uint32_t>(1, std::min(options.threads, gop_count));
  std::vector<std::thread> threads;
  for (uint32_t i = 1; i < thread_count; ++i) threads.emplace_back(worker);
  worker();
  for (std::thread& thread : threads) thread.join();
  for (uint32_t g = 0; g < gop_count; ++g)
    if (!gop_ok[g]) return error = gops[g].error.empty() ? "encoding stopped" : gops[g].error, false;

  ByteWriter file;
  format::write_file_header(file);
  auto add_chunk = [&](uint32_t type, const std::vector<uint8_t>& payload) {
    format::write_chunk(file, type, payload);
    sizes.container += format::kChunkOverhead;
  };
  sizes.container += format::kFileHeaderSize;
  std::vector<uint8_t> payload = format::serialize(header);
  sizes.container += payload.size();
  add_chunk(format::kSequenceHeaderChunk, payload);
  payload = faces_from_key_frame ? format::serialize_key_frame_connectivity(point_vertices)
                                 : format::serialize_connectivity(faces);
  sizes.connectivity += payload.size();
  add_chunk(faces_from_key_frame ? format::kKeyFrameConnectivityChunk : format::kConnectivityChunk, payload);

  std::vector<uint32_t> previous_map;
  std::vector<format::SeekEntry> seek_index;
  for (CodedGop& gop : gops) {
    format::KeyFrameChunk& chunk = gop.key_chunk;
    std::vector<uint32_t> map = std::move(chunk.vertex_map);
    chunk.has_vertex_map = map != previous_map;
    if (chunk.has_vertex_map) chunk.vertex_map = map;
    previous_map = std::move(map);
    // Format 1.3: the modes go in an RMOD chunk after the KEYF, so that a player can show the key
    // frame before the modes, most of the GOP's bytes, have arrived.
    format::ResidualModesChunk modes_chunk{chunk.frame_index, std::move(chunk.modes)};
    chunk.modes = {};
    format::KeyFrameLayout key_layout;
    payload = format::serialize(chunk, &key_layout);
    FrameRecord key_record;
    key_record.frame = chunk.frame_index;
    key_record.key_frame = true;
    key_record.bytes.key_frames = key_layout.geometry_bytes;
    key_record.bytes.anchors = key_layout.anchor_bytes;
    key_record.bytes.modes = key_layout.mode_bytes;
    key_record.bytes.container = key_layout.header_bytes + format::kChunkOverhead;
    sizes.key_frames += key_layout.geometry_bytes;
    sizes.anchors += key_layout.anchor_bytes;
    sizes.modes += key_layout.mode_bytes;
    sizes.container += key_layout.header_bytes;
    seek_index.push_back({chunk.frame_index, file.size()});
    add_chunk(format::kKeyFrameChunk, payload);
    if (modes_chunk.modes.mode_count > 0) {
      payload = format::serialize(modes_chunk);
      const size_t frame_index_bytes = 4;
      key_record.bytes.modes += payload.size() - frame_index_bytes;
      key_record.bytes.container += frame_index_bytes + format::kChunkOverhead;
      sizes.modes += payload.size() - frame_index_bytes;
      sizes.container += frame_index_bytes;
      add_chunk(format::kResidualModesChunk, payload);
    }
    if (frame_records) frame_records->push_back(key_record);
    for (size_t m = 0; m < gop.intermediate_payloads.size(); ++m) {
      const FrameRecord& record = gop.intermediate_records[m];
      sizes.labels += record.bytes.labels;
      sizes.matrices += record.bytes.matrices;
      sizes.anchors += record.bytes.anchors;
      sizes.container += record.bytes.container - format::kChunkOverhead;
      add_chunk(format::kIntermediateFrameChunk, gop.intermediate_payloads[m]);
      if (frame_records) frame_records->push_back(record);
    }
    gop = CodedGop{};
  }
  payload = format::serialize_seek_index(seek_index);
  sizes.container += payload.size();
  add_chunk(format::kSeekIndexChunk, payload);
  payload = format::serialize_final(frame_count);
  sizes.container += payload.size();
  add_chunk(format::kFinalChunk, payload);
  out = file.take();
  return true;
}

}  // namespace ltmc
