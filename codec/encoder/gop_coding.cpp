#include "codec/encoder/gop_coding.h"

#include <algorithm>
#include <cmath>

#include "codec/common/frame_prediction.h"
#include "codec/common/local_frame.h"
#include "codec/encoder/anchors.h"
#include "codec/encoder/cluster_matrices.h"
#include "codec/encoder/kmeans.h"
#include "codec/encoder/parallel_for.h"
#include "codec/encoder/principal_components.h"
#include "format/container.h"
#include "format/intermediate_gop_chunk.h"
#include "format/label_changes.h"

namespace ltmc {
namespace {

constexpr uint64_t kKMeansSeed = 0x4C544D43u;  // "LTMC"

std::string at_frame(uint32_t t, const std::string& what) { return "frame " + std::to_string(t) + ": " + what; }

// A key-frame face whose local frame's condition number is above this is skipped, though the
// decoder could use it: coarse quantisation (a low Draco qp) makes slivers whose frames reach 10⁷,
// and one such face makes the solve so ill-conditioned that two correct decoders (CHOLMOD's and
// Eigen's factorisations, say) part by more than the spec's tolerance (§4). Faces of real meshes
// stay far below it (the sample's largest is 280).
constexpr double kMaxFrameCondition = 1e4;

bool well_conditioned(const Eigen::Matrix3d& frame) {
  const Eigen::Vector3d sigma = Eigen::JacobiSVD<Eigen::Matrix3d>(frame).singularValues();  // descending
  return sigma(2) > 0 && sigma(0) <= kMaxFrameCondition * sigma(2);
}

// Step 1, the key frame: Draco, then what the solver needs from the decoded positions: which
// faces it can use (a degenerate or ill-conditioned one is skipped), the anchors, every face's
// local frame, and the system itself, whose building here checks that the decoder will be able to
// build it.
bool code_key_frame(const SequenceContext& sequence, uint32_t key, const std::vector<double>& positions,
                    CodedKeyFrame* precoded, KeyFrameState& state, format::KeyFrameChunk& chunk, std::string& error) {
  const std::vector<uint32_t>& faces = sequence.faces;
  CodedKeyFrame coded;
  if (precoded)
    coded = std::move(*precoded);
  else if (!encode_key_frame(positions, sequence.key_faces, key_frame_qp_of(sequence.options), coded, error))
    return error = at_frame(key, error), false;
  state.decoded = std::move(coded.decoded);
  state.point_vertices = std::move(coded.point_vertices);
  const double* p = state.decoded.data();
  chunk.frame_index = key;
  state.face_used.assign(sequence.face_count, 0);
  for (uint32_t j = 0; j < sequence.face_count; ++j) {
    const uint32_t* f = &faces[3 * size_t(j)];
    if (frame_is_usable(p + 3 * f[0], p + 3 * f[1], p + 3 * f[2]) &&
        well_conditioned(local_frame(p + 3 * f[0], p + 3 * f[1], p + 3 * f[2]))) {
      state.face_used[j] = 1;
      state.used.push_back(j);
    } else {
      chunk.skipped_faces.push_back(j);
    }
  }
  state.anchors = choose_anchors(state.decoded, faces, state.face_used, sequence.options.extra_anchors);
  for (uint32_t j = 0; j < sequence.face_count; ++j) {
    const uint32_t* f = &faces[3 * size_t(j)];
    Eigen::Matrix3d v = Eigen::Matrix3d::Identity();
    if (state.face_used[j]) v = local_frame(p + 3 * f[0], p + 3 * f[1], p + 3 * f[2]);
    state.frame.push_back(v);
    state.frame_inverse.push_back(state.face_used[j] ? Eigen::Matrix3d(v.inverse()) : v);
  }
  // Factored here, not at its first solve: the GOP's candidates solve with it.
  if (!state.system.build(state.decoded, faces, state.face_used, state.anchors) || !state.system.factor())
    return error = at_frame(key, state.system.error()), false;
  chunk.draco_mesh = std::move(coded.draco_mesh);
  chunk.has_vertex_map = true;
  chunk.vertex_map = std::move(coded.vertex_map);
  // Format 1.6: the map by neighbours where that is the smaller of the two (SequenceWriter falls
  // back to deltas in a file whose header has already left as 1.4 or 1.5).
  chunk.vertex_map_by_neighbours = vertex_map_smaller_by_neighbours(chunk.vertex_map, coded.vertex_map_code);
  chunk.vertex_map_code = std::move(coded.vertex_map_code);
  chunk.loose_positions = std::move(coded.loose_positions);
  chunk.anchors = state.anchors;
  return true;
}

// The used faces' trajectories over the GOP's intermediate frames (frames[1..]), projected on
// their leading principal components, or whole if those would be as many.
Trajectories face_trajectories(const SequenceContext& sequence, const KeyFrameState& state, const GopFrames& frames) {
  const EncoderOptions& options = sequence.options;
  const size_t intermediate_frames = frames.size() - 1, used_faces = state.used.size();
  const uint32_t threads = sequence.threads;
  auto transform_of = [&](size_t u, size_t m, float* out) {
    face_transform(sequence.faces, state, frames[m + 1], u, out);
  };
  Trajectories t;
  t.dim = 9 * intermediate_frames;
  if (options.trajectory_components > 0 && options.trajectory_components < t.dim) {
    t.points = project_trajectories_on_principal_components(intermediate_frames, transform_of, used_faces,
                                                            options.trajectory_components, threads);
    t.dim = options.trajectory_components;
    return t;
  }
  t.points.resize(used_faces * t.dim);
  constexpr size_t kFacesPerRun = 1024;
  parallel_for((used_faces + kFacesPerRun - 1) / kFacesPerRun, threads, [&](size_t run) {
    for (size_t u = run * kFacesPerRun; u < std::min(used_faces, (run + 1) * kFacesPerRun); ++u)
      for (size_t m = 0; m < intermediate_frames; ++m) transform_of(u, m, &t.points[u * t.dim + 9 * m]);
  });
  return t;
}

Labelling cluster_trajectories(const EncoderOptions& options, const Trajectories& trajectories, uint32_t key,
                               uint32_t threads) {
  KMeansResult clusters = kmeans(trajectories.points, trajectories.dim, options.clusters, nullptr,
                                 options.kmeans_iterations, kKMeansSeed + key, threads);
  return {std::move(clusters.labels), std::max<uint32_t>(clusters.k, 1)};
}

// Labels for frame t alone (the paper's setting), the clustering started from the previous
// frame's centroids, which it then replaces.
Labelling cluster_frame(const EncoderOptions& options, const std::vector<float>& transforms, uint32_t t,
                        std::vector<float>& centroids, uint32_t threads) {
  KMeansResult clusters = kmeans(transforms, 9, options.clusters, centroids.empty() ? nullptr : &centroids,
                                 options.kmeans_iterations, kKMeansSeed + t, threads);
  centroids = std::move(clusters.centroids);
  return {std::move(clusters.labels), std::max<uint32_t>(clusters.k, 1)};
}

// The labels as sent: the faces whose label differs from the one they hold (`labels`, per face,
// all 0 at the key frame), which then take it.
void code_label_changes(const std::vector<uint32_t>& used, const std::vector<uint32_t>& frame_labels,
                        std::vector<uint32_t>& labels, format::IntermediateFrameChunk& intermediate) {
  for (size_t u = 0; u < used.size(); ++u) {
    const uint32_t j = used[u];
    if (frame_labels[u] != labels[j]) {
      intermediate.changed_faces.push_back(j);
      intermediate.new_labels.push_back(frame_labels[u]);
      labels[j] = frame_labels[u];
    }
  }
  intermediate.has_label_changes = !intermediate.changed_faces.empty();
}

// Step 5, the anchors: their positions on the anchor step, frame after frame, sent as residuals
// against the constant-velocity prediction from the two frames before (the key frame's at first).
class AnchorCoder {
 public:
  AnchorCoder(const std::vector<uint32_t>& anchors, double step) : anchors_(anchors), step_(step) {}
  bool start(const std::vector<double>& key_positions) {
    std::vector<int64_t> q;
    if (!quantise_anchor_positions(key_positions, anchors_, step_, q)) return false;
    track_.start(std::move(q));
    return true;
  }
  // Appends 3 residuals per anchor, and gives the positions the decoder will form.
  bool code(const std::vector<double>& target, std::vector<int32_t>& residuals, std::vector<double>& positions,
            std::string& error) {
    std::vector<int64_t> q;
    if (!quantise_anchor_positions(target, anchors_, step_, q))
      return error = "an anchor lies too far from the origin", false;
    positions.resize(q.size());
    for (size_t i = 0; i < q.size(); ++i) {
      const int64_t residual = q[i] - track_.predict(i);
      if (residual < INT32_MIN || residual > INT32_MAX) return error = "an anchor moved too far to code", false;
      residuals.push_back(int32_t(residual));
      positions[i] = double(q[i]) * step_;
    }
    track_.push(std::move(q));
    return true;
  }

 private:
  const std::vector<uint32_t>& anchors_;
  double step_;
  ConstantVelocityTrack track_;
};

// The intermediate frames as INTFs, one chunk each, and their bytes per part for reports: frame
// by frame on `threads` threads.
void serialize_intermediate_frames(const std::vector<format::IntermediateFrameChunk>& intermediates,
                                   uint32_t face_count, std::vector<std::vector<uint8_t>>& payloads,
                                   std::vector<FrameRecord>& records, uint32_t threads) {
  payloads.resize(intermediates.size());
  records.resize(intermediates.size());
  parallel_for(intermediates.size(), threads, [&](size_t m) {
    const format::IntermediateFrameChunk& intermediate = intermediates[m];
    format::IntermediateFrameLayout layout;
    payloads[m] = format::serialize(intermediate, face_count, &layout);
    FrameRecord& record = records[m];
    record.frame = intermediate.frame_index;
    record.clusters = intermediate.cluster_count;
    record.bytes.labels = layout.label_bytes;
    record.bytes.matrices = layout.matrix_bytes;
    record.bytes.anchors = layout.anchor_bytes;
    record.bytes.container = layout.header_bytes + format::kChunkOverhead;
  });
}

// `total` bytes shared out in proportion to `weights` (equally if they are all 0), each share the
// difference of the rounded-down running totals, so that the shares sum to `total` exactly.
std::vector<uint64_t> apportion(uint64_t total, const std::vector<size_t>& weights) {
  uint64_t sum = 0;
  for (size_t w : weights) sum += w;
  std::vector<uint64_t> shares(weights.size());
  uint64_t running = 0, given = 0;
  for (size_t m = 0; m < weights.size(); ++m) {
    running += sum > 0 ? weights[m] : 1;
    const uint64_t upto = uint64_t((unsigned __int128)total * running / (sum > 0 ? sum : weights.size()));
    shares[m] = upto - given;
    given = upto;
  }
  return shares;
}

// The intermediate frames as one INTG (format 1.6). A frame's bytes for reports are the GOP's bytes
// of each block shared out by the frame's part of that block's content before compression, and the
// chunk's own fields and overhead shared out equally.
void serialize_intermediate_gop(const std::vector<format::IntermediateFrameChunk>& intermediates, uint32_t face_count,
                                std::vector<uint8_t>& payload, std::vector<FrameRecord>& records) {
  format::IntermediateGopChunk chunk{intermediates.front().frame_index, intermediates};
  format::IntermediateGopLayout layout;
  payload = format::serialize(chunk, face_count, &layout);
  const size_t n = intermediates.size();
  const std::vector<uint64_t> labels = apportion(layout.label_bytes, layout.label_content);
  const std::vector<uint64_t> matrices = apportion(layout.matrix_bytes, layout.matrix_content);
  const std::vector<uint64_t> anchors = apportion(layout.anchor_bytes, layout.anchor_content);
  const std::vector<uint64_t> container =
      apportion(layout.header_bytes + format::kChunkOverhead, std::vector<size_t>(n, 0));
  records.resize(n);
  for (size_t m = 0; m < n; ++m) {
    FrameRecord& record = records[m];
    record.frame = intermediates[m].frame_index;
    record.clusters = intermediates[m].cluster_count;
    record.bytes.labels = labels[m];
    record.bytes.matrices = matrices[m];
    record.bytes.anchors = anchors[m];
    record.bytes.container = container[m];
  }
}

// A decoder holds an INTG's frame headers, label changes and residuals while it hands out its
// frames (spec §5): whether one with the default limits has the memory for this GOP's, beside its
// estimate, counted as it counts them.
bool intermediate_gop_fits(const SequenceContext& sequence, const std::vector<format::IntermediateFrameChunk>& frames) {
  const format::DecodeLimits limits;
  uint64_t held = 11 * uint64_t(frames.size());
  for (const format::IntermediateFrameChunk& frame : frames) {
    if (frame.has_label_changes) held += format::label_changes_bound(sequence.face_count, frame.cluster_count);
    held += format::kBytesPerIntermediateValue * (frame.matrix_residuals.size() + frame.anchor_residuals.size());
  }
  const uint64_t estimate =
      format::estimated_decoder_memory(sequence.vertex_count, sequence.face_count, most_clusters(sequence.options));
  return estimate + held <= limits.max_memory_bytes;
}

// The intermediate frames' chunks: one INTG (1.6), or one INTF per frame for a GOP whose INTG a
// decoder with the default limits could not hold (a mesh of millions of faces).
void serialize_intermediates(const SequenceContext& sequence, GopDraft& draft) {
  draft.payloads.clear();
  draft.records.clear();
  if (draft.intermediates.empty()) return;
  if (intermediate_gop_fits(sequence, draft.intermediates)) {
    draft.intermediate_chunk_type = format::kIntermediateGopChunk;
    draft.payloads.resize(1);
    serialize_intermediate_gop(draft.intermediates, sequence.face_count, draft.payloads[0], draft.records);
  } else {
    draft.intermediate_chunk_type = format::kIntermediateFrameChunk;
    serialize_intermediate_frames(draft.intermediates, sequence.face_count, draft.payloads, draft.records,
                                  sequence.threads);
  }
}

}  // namespace

void face_transform(const std::vector<uint32_t>& faces, const KeyFrameState& state, const HeldFrame& frame, size_t u,
                    float* out) {
  const uint32_t* f = &faces[3 * size_t(state.used[u])];
  double p[9];
  for (int c = 0; c < 3; ++c) frame.vertex(f[c], p + 3 * c);
  const Eigen::Matrix3d q = local_frame(p, p + 3, p + 6) * state.frame_inverse[state.used[u]];
  for (int i = 0; i < 9; ++i) out[i] = float(q(i / 3, i % 3));
}

std::vector<float> face_transforms(const std::vector<uint32_t>& faces, const KeyFrameState& state,
                                   const HeldFrame& frame, uint32_t threads) {
  const size_t used = state.used.size();
  std::vector<float> transforms(used * 9);
  constexpr size_t kFacesPerRun = 4096;
  parallel_for((used + kFacesPerRun - 1) / kFacesPerRun, threads, [&](size_t run) {
    for (size_t u = run * kFacesPerRun; u < std::min(used, (run + 1) * kFacesPerRun); ++u)
      face_transform(faces, state, frame, u, &transforms[9 * u]);
  });
  return transforms;
}

ModeFitOptions mode_fit_options(const SequenceContext& sequence, size_t intermediate_frames, uint32_t wanted) {
  const EncoderOptions& options = sequence.options;
  const format::DecodeLimits limits;
  const uint64_t frames = intermediate_frames;
  ModeFitOptions fit;
  fit.coefficient_step = std::ldexp(sequence.anchor_step, sequence.coefficient_step_shift());
  fit.mode_step_log2 = options.mode_value_step_log2;
  fit.dead_zone = options.mode_dead_zone;
  fit.min_energy_per_vertex = options.mode_min_energy;
  fit.threads = sequence.threads;
  // A group of one frame is its key frame alone: there is no trajectory to fit modes to (and the
  // bound below would divide by its zero intermediate frames).
  if (frames == 0) {
    fit.modes = 0;
    return fit;
  }
  const uint64_t base = format::estimated_decoder_memory(sequence.vertex_count, sequence.face_count, options.clusters);
  const uint64_t per_mode = (uint64_t(sequence.vertex_count) + 3 * frames) * format::kBytesPerModeNumber;
  uint64_t affordable = base < limits.max_memory_bytes ? (limits.max_memory_bytes - base) / per_mode : 0;
  affordable = std::min(affordable, format::kMaxModeValues / (3 * frames));
  fit.modes = uint32_t(std::min<uint64_t>(wanted, affordable));
  return fit;
}

bool code_modes(const SequenceContext& sequence, const QuantisedModes& modes, size_t intermediate_frames,
                format::ResidualModeFields& fields) {
  fields = format::ResidualModeFields{};
  if (modes.modes == 0) return false;
  fields.mode_count = modes.modes;
  fields.coefficient_step_shift = sequence.coefficient_step_shift();
  fields.mode_step_log2 = sequence.options.mode_value_step_log2;
  fields.mode_frames = uint32_t(intermediate_frames);
  if (!mode_value_residuals(modes.values, modes.modes, /*by_mode=*/true, fields.mode_value_residuals) ||  // 1.7
      !coefficient_residuals(modes.coefficients, modes.modes, sequence.coefficient_order, fields.coefficient_residuals)) {
    fields = format::ResidualModeFields{};
    return false;
  }
  return true;
}

ErrorAccumulator measure_gop(const SequenceContext& sequence, const GopFrames& frames,
                             const std::vector<double>& decoded_key, const ResidualTrajectories& residuals,
                             const QuantisedModes* modes, const format::ResidualModeFields& fields, bool with_normals) {
  ErrorAccumulator errors(sequence.faces, with_normals);
  auto as_output = [](std::vector<double>& positions) {
    for (double& v : positions) v = double(float(v));
  };
  std::vector<double> decoded = decoded_key;
  as_output(decoded);
  std::vector<double> frame;  // a frame held in float, in double
  errors.add_frame(frames[0].positions(frame), decoded);
  ModeCoefficients coefficients;
  std::vector<double> scaled_values, scratch, residual;
  if (modes) {
    coefficients.assign(modes->coefficients, modes->modes);
    const double scale = std::ldexp(sequence.anchor_step, fields.coefficient_step_shift - fields.mode_step_log2);
    for (int64_t value : modes->values) scaled_values.push_back(double(value) * scale);
  }
  for (size_t m = 0; m < residuals.frames(); ++m) {
    const std::vector<double>& target = frames[m + 1].positions(frame);
    residuals.frame(m, residual);
    for (size_t i = 0; i < target.size(); ++i) decoded[i] = target[i] - residual[i];
    if (modes) coefficients.add_to(&scaled_values[m * modes->modes * 3], decoded, scratch);
    as_output(decoded);
    errors.add_frame(target, decoded);
  }
  return errors;
}

bool prepare_gop(const SequenceContext& sequence, uint32_t key, const GopFrames& frames, CodedKeyFrame* precoded,
                 GopBasis& basis, std::string& error, bool with_trajectories) {
  std::vector<double> scratch;
  if (!code_key_frame(sequence, key, frames[0].positions(scratch), precoded, basis.state, basis.key_chunk, error))
    return false;
  if (with_trajectories && sequence.options.labels_per_gop && frames.size() > 1)
    basis.trajectories = face_trajectories(sequence, basis.state, frames);
  return true;
}

bool code_gop_frames(const SequenceContext& sequence, uint32_t key, const GopFrames& frames, const GopBasis& basis,
                     bool reconstruct, GopDraft& draft, std::string& error, const GopDraft* labels_from,
                     GopBasis* release) {
  const EncoderOptions& options = sequence.options;
  const KeyFrameState& state = basis.state;
  AnchorCoder anchor_coder(state.anchors, sequence.anchor_step);
  if (!anchor_coder.start(state.decoded))
    return error = at_frame(key, "the mesh lies too far from the origin for its size"), false;

  const uint32_t intermediate_count = uint32_t(frames.size() - 1);
  const bool reuse = labels_from && !labels_from->labellings.empty() &&
                     labels_from->labellings[0].labels.size() == state.used.size();
  // Step 3: one labelling for the GOP, or one per frame, each clustering started from the
  // previous frame's centroids.
  if (reuse) {
    draft.labellings = labels_from->labellings;
  } else if (options.labels_per_gop && intermediate_count > 0) {
    draft.labellings.push_back(cluster_trajectories(options, basis.trajectories, key, sequence.threads));
  } else {
    std::vector<float> centroids;
    for (uint32_t m = 0; m < intermediate_count; ++m)
      draft.labellings.push_back(cluster_frame(options,
                                               face_transforms(sequence.faces, state, frames[m + 1], sequence.threads),
                                               key + 1 + m, centroids, sequence.threads));
  }
  auto labelling_of = [&](uint32_t m) -> const Labelling& {
    return draft.labellings[draft.labellings.size() == 1 ? 0 : m];
  };
  // Step 4's fits (Eq. 10), each frame's on its own, on the GOP's threads.
  std::vector<std::vector<Eigen::Matrix3d>> matrices(intermediate_count);
  parallel_for(intermediate_count, sequence.threads, [&](size_t m) {
    const Labelling& labelling = labelling_of(uint32_t(m));
    std::vector<double> scratch;
    matrices[m] = fit_cluster_matrices(labelling.clusters, labelling.labels, state.used, sequence.faces, state.frame,
                                       frames[m + 1].positions(scratch));
  });

  // The label changes, the matrices on the matrix step and the anchors, frame after frame: each
  // is predicted from the frames before. What the decoder's solve then takes for each frame is
  // kept for step 6: its labels (per face, as the decoder holds them; a labelling per GOP
  // changes them at the first frame only), its decoded matrices and its anchors' positions.
  ClusterMatrixCoder matrix_coder(options.matrix_step_log2, options.matrix_dead_zone);
  std::vector<uint32_t> labels(sequence.face_count, 0);
  std::vector<std::vector<Eigen::Matrix3d>> decoded_matrices(reconstruct ? intermediate_count : 0);
  std::vector<std::vector<double>> anchor_positions(intermediate_count);
  draft.intermediates.assign(intermediate_count, {});
  uint32_t coded_frames = intermediate_count;  // the frames before the first that failed
  std::string coding_error;
  std::vector<double> frame;  // a frame held in float, in double
  for (uint32_t m = 0; m < intermediate_count && coded_frames == intermediate_count; ++m) {
    const uint32_t t = key + 1 + m;
    format::IntermediateFrameChunk& intermediate = draft.intermediates[m];
    intermediate.frame_index = t;
    const Labelling& frame_labelling = labelling_of(m);
    intermediate.cluster_count = frame_labelling.clusters;
    code_label_changes(state.used, frame_labelling.labels, labels, intermediate);
    if (!matrix_coder.code(matrices[m], intermediate.matrix_residuals, reconstruct ? &decoded_matrices[m] : nullptr,
                           coding_error) ||
        !anchor_coder.code(frames[m + 1].positions(frame), intermediate.anchor_residuals, anchor_positions[m],
                           coding_error)) {
      coding_error = at_frame(t, coding_error);
      coded_frames = m;
    }
  }
  if (release) {  // what the solves do not read
    release->trajectories = Trajectories{};
    release->state.frame = std::vector<Eigen::Matrix3d>();
    release->state.frame_inverse = std::vector<Eigen::Matrix3d>();
    draft.labellings.clear();
    matrices.clear();
  }
  // Step 6, the decoder's reconstruction of each frame, exactly as it will form it: what its
  // solve misses (original minus reconstruction), for the residual modes and for measuring the
  // errors. The frames are shared out in runs, each run solving on a copy of the system (a solve
  // keeps scratch in it; the first run on the system itself if it is `release`'s), and each
  // frame's result is the same whichever copy solves it. A run's labels are the decoder's: the
  // label changes sent, from all 0 at the key frame, up to its frame.
  draft.residuals = reconstruct ? ResidualTrajectories(sequence.vertex_count, intermediate_count, state.anchors)
                                : ResidualTrajectories();
  if (reconstruct && coded_frames > 0) {
    const uint32_t runs = std::min<uint32_t>(std::max<uint32_t>(sequence.threads, 1), coded_frames);
    std::vector<std::string> solve_errors(coded_frames);
    std::vector<ReconstructionSystem> copies(release ? runs - 1 : runs, state.system);  // before any solve
    parallel_for(runs, runs, [&](size_t run) {
      ReconstructionSystem& system = release ? (run == 0 ? release->state.system : copies[run - 1]) : copies[run];
      const uint32_t first = uint32_t(uint64_t(coded_frames) * run / runs);
      const uint32_t last = uint32_t(uint64_t(coded_frames) * (run + 1) / runs);
      std::vector<uint32_t> run_labels(sequence.face_count, 0);
      auto take_changes = [&](const format::IntermediateFrameChunk& intermediate) {
        for (size_t i = 0; i < intermediate.changed_faces.size(); ++i)
          run_labels[intermediate.changed_faces[i]] = intermediate.new_labels[i];
      };
      for (uint32_t m = 0; m < first; ++m) take_changes(draft.intermediates[m]);
      std::vector<double> residual, scratch;
      for (uint32_t m = first; m < last; ++m) {
        take_changes(draft.intermediates[m]);
        if (!system.solve(run_labels, decoded_matrices[m], anchor_positions[m], residual)) {
          solve_errors[m] = at_frame(key + 1 + m, system.error());
          return;
        }
        const std::vector<double>& target = frames[m + 1].positions(scratch);
        for (size_t i = 0; i < residual.size(); ++i) residual[i] = target[i] - residual[i];
        draft.residuals.set_frame(m, residual);
      }
    });
    for (const std::string& e : solve_errors)  // the earliest frame's failure, as frame by frame
      if (!e.empty()) return error = e, false;
  }
  if (coded_frames < intermediate_count) return error = coding_error, false;
  serialize_intermediates(sequence, draft);
  return true;
}

std::vector<Labelling> carry_labels(const std::vector<Labelling>& from, const std::vector<uint32_t>& from_used,
                                    const GopBasis& basis, const std::vector<uint32_t>& faces, const GopFrames& frames,
                                    uint32_t threads) {
  const std::vector<uint32_t>& used = basis.state.used;
  const size_t intermediate_frames = frames.size() - 1;
  std::vector<Labelling> carried(from.size());
  for (size_t l = 0; l < from.size(); ++l) {
    // The frames this labelling covers: all of them, or frame l alone.
    const size_t first_frame = from.size() == 1 ? 0 : l, end_frame = from.size() == 1 ? intermediate_frames : l + 1;
    const uint32_t clusters = from[l].clusters;
    Labelling& out = carried[l];
    out.clusters = clusters;
    out.labels.assign(used.size(), UINT32_MAX);
    for (size_t u = 0, v = 0; u < used.size(); ++u) {  // from_used and used both ascend
      while (v < from_used.size() && from_used[v] < used[u]) ++v;
      if (v < from_used.size() && from_used[v] == used[u]) out.labels[u] = from[l].labels[v];
    }
    auto kept = [&](size_t u) { return out.labels[u] != UINT32_MAX && out.labels[u] < clusters; };
    // Each cluster's mean transform per frame, over the faces that kept their label: frame by
    // frame, each entry summed face after face.
    const size_t dim = 9 * (end_frame - first_frame);
    std::vector<double> mean(size_t(clusters) * dim, 0.0);
    std::vector<uint32_t> members(clusters, 0);
    std::vector<size_t> new_faces;  // the faces without a label kept
    for (size_t u = 0; u < used.size(); ++u)
      if (kept(u))
        ++members[out.labels[u]];
      else
        new_faces.push_back(u);
    for (size_t m = first_frame; m < end_frame; ++m) {
      const std::vector<float> transforms = face_transforms(faces, basis.state, frames[m + 1], threads);
      for (size_t u = 0; u < used.size(); ++u) {
        if (!kept(u)) continue;
        for (int i = 0; i < 9; ++i) mean[out.labels[u] * dim + 9 * (m - first_frame) + i] += transforms[9 * u + i];
      }
    }
    for (uint32_t c = 0; c < clusters; ++c)
      for (size_t d = 0; d < dim && members[c] > 0; ++d) mean[c * dim + d] /= members[c];
    // The new faces' squared distances to each cluster's mean, summed frame by frame.
    std::vector<double> distance2(new_faces.size() * clusters, 0.0);
    for (size_t m = first_frame; m < end_frame && !new_faces.empty(); ++m)
      for (size_t n = 0; n < new_faces.size(); ++n) {
        float transform[9];
        face_transform(faces, basis.state, frames[m + 1], new_faces[n], transform);
        for (uint32_t c = 0; c < clusters; ++c) {
          if (members[c] == 0) continue;
          double& d2 = distance2[n * clusters + c];
          for (int i = 0; i < 9; ++i) {
            const double d = double(transform[i]) - mean[c * dim + 9 * (m - first_frame) + i];
            d2 += d * d;
          }
        }
      }
    for (size_t n = 0; n < new_faces.size(); ++n) {
      double nearest = INFINITY;
      uint32_t& label = out.labels[new_faces[n]];
      label = 0;
      for (uint32_t c = 0; c < clusters; ++c) {
        if (members[c] == 0) continue;
        if (distance2[n * clusters + c] < nearest) nearest = distance2[n * clusters + c], label = c;
      }
    }
  }
  return carried;
}

uint64_t key_chunk_bytes(const GopBasis& basis) {
  format::KeyFrameChunk key = basis.key_chunk;
  if (key.frame_index != 0) {
    key.has_vertex_map = false;
    key.vertex_map.clear();
  }
  return format::serialize(key).size() + format::kChunkOverhead;
}

uint64_t intermediate_chunk_bytes(const GopDraft& draft) {
  uint64_t bytes = 0;
  for (const std::vector<uint8_t>& payload : draft.payloads) bytes += payload.size() + format::kChunkOverhead;
  return bytes;
}

uint64_t modes_chunk_bytes(uint32_t key, const format::ResidualModeFields& fields) {
  if (fields.mode_count == 0) return 0;
  return format::serialize(format::ResidualModesChunk{key, fields, kSplitModeCoefficients}).size() +
         format::kChunkOverhead;
}

void finish_gop(const SequenceContext& sequence, uint32_t key, const GopFrames& frames, GopBasis& basis,
                GopDraft& draft, const format::ResidualModeFields& fields, std::optional<ErrorAccumulator> errors,
                CodedGop& gop) {
  const EncoderOptions& options = sequence.options;
  gop.key_chunk = std::move(basis.key_chunk);
  gop.key_point_vertices = basis.state.point_vertices;
  gop.key_chunk.modes = fields;
  gop.errors = std::move(errors);
  gop.intermediate_payloads = std::move(draft.payloads);
  gop.intermediate_chunk_type = draft.intermediate_chunk_type;
  gop.intermediate_records = std::move(draft.records);
  GopRecord& record = gop.record;
  record.first_frame = key;
  record.frames = uint32_t(frames.size());
  for (const format::IntermediateFrameChunk& intermediate : draft.intermediates)
    record.max_clusters = std::max(record.max_clusters, intermediate.cluster_count);
  record.key_frame_qp = key_frame_qp_of(options);
  record.matrix_step_log2 = options.matrix_step_log2;
  if (fields.mode_count > 0) {
    record.residual_modes = fields.mode_count;
    record.mode_coefficient_step_log2 = options.mode_coefficient_step_log2;
    record.mode_value_step_log2 = fields.mode_step_log2;
  }
}

}  // namespace ltmc
