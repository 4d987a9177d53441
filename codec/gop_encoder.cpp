#include "codec/gop_encoder.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "codec/anchors.h"
#include "codec/cluster_matrices.h"
#include "codec/frame_prediction.h"
#include "codec/kmeans.h"
#include "codec/mode_count_search.h"
#include "codec/local_frame.h"
#include "codec/principal_components.h"
#include "codec/reconstruction.h"
#include "format/container.h"
#include "format/intermediate_frame_chunk.h"
#include "format/residual_modes_chunk.h"

namespace ltmc {
namespace {

constexpr uint64_t kKMeansSeed = 0x4C544D43u;  // "LTMC"

std::string at_frame(uint32_t t, const std::string& what) { return "frame " + std::to_string(t) + ": " + what; }

// Everything the encoder keeps about the GOP's key frame, as the decoder will see it.
struct KeyFrameState {
  std::vector<double> decoded;
  std::vector<uint8_t> face_used;
  std::vector<uint32_t> used;                  // the used faces, ascending
  std::vector<Eigen::Matrix3d> frame;          // V per face (identity for the unused)
  std::vector<Eigen::Matrix3d> frame_inverse;  // V⁻¹ per face (identity for the unused)
  std::vector<uint32_t> anchors;
  ReconstructionSystem system;
};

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
  else if (!encode_key_frame(positions, sequence.key_faces, sequence.options.key_frame_qp, coded, error))
    return error = at_frame(key, error), false;
  state.decoded = std::move(coded.decoded);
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
  if (!state.system.build(state.decoded, faces, state.face_used, state.anchors))
    return error = at_frame(key, state.system.error()), false;
  chunk.draco_mesh = std::move(coded.draco_mesh);
  chunk.has_vertex_map = true;
  chunk.vertex_map = std::move(coded.vertex_map);
  chunk.loose_positions = std::move(coded.loose_positions);
  chunk.anchors = state.anchors;
  return true;
}

// Step 2, the transforms (the paper's Eq. 4): for each intermediate frame m (frames[m + 1]), 9
// floats per used face, its local frame there times its inverse one in the decoded key frame.
std::vector<std::vector<float>> face_transforms(const SequenceContext& sequence, const KeyFrameState& state,
                                                const std::vector<std::vector<double>>& frames) {
  std::vector<std::vector<float>> transforms(frames.size() - 1);
  for (size_t m = 0; m < transforms.size(); ++m) {
    const std::vector<double>& frame = frames[m + 1];
    transforms[m].resize(state.used.size() * 9);
    for (size_t u = 0; u < state.used.size(); ++u) {
      const uint32_t* f = &sequence.faces[3 * size_t(state.used[u])];
      const Eigen::Matrix3d q =
          local_frame(&frame[3 * f[0]], &frame[3 * f[1]], &frame[3 * f[2]]) * state.frame_inverse[state.used[u]];
      for (int i = 0; i < 9; ++i) transforms[m][9 * u + i] = float(q(i / 3, i % 3));
    }
  }
  return transforms;
}

// Step 3, the clustering: a label per used face, and the cluster count (at least 1).
struct Labelling {
  std::vector<uint32_t> labels;
  uint32_t clusters = 1;
};

// Labels for the whole GOP: a face's trajectory of transforms over the GOP is one point, so faces
// that move alike share a label (clustered on its leading principal components, if asked).
struct Trajectories {
  std::vector<float> points;  // dim per used face
  size_t dim = 0;
};

Trajectories face_trajectories(const EncoderOptions& options, const std::vector<std::vector<float>>& transforms,
                               size_t used_faces) {
  const size_t frames = transforms.size();
  Trajectories t;
  t.dim = 9 * frames;
  t.points.resize(used_faces * t.dim);
  for (size_t u = 0; u < used_faces; ++u)
    for (size_t m = 0; m < frames; ++m) std::copy_n(&transforms[m][9 * u], 9, &t.points[u * t.dim + 9 * m]);
  if (options.trajectory_components > 0 && options.trajectory_components < t.dim) {
    t.points = project_on_principal_components(t.points, t.dim, options.trajectory_components);
    t.dim = options.trajectory_components;
  }
  return t;
}

Labelling cluster_trajectories(const EncoderOptions& options, const Trajectories& trajectories, uint32_t key) {
  KMeansResult clusters = kmeans(trajectories.points, trajectories.dim, options.clusters, nullptr,
                                 options.kmeans_iterations, kKMeansSeed + key);
  return {std::move(clusters.labels), std::max<uint32_t>(clusters.k, 1)};
}

// Labels for frame t alone (the paper's setting), the clustering started from the previous
// frame's centroids, which it then replaces.
Labelling cluster_frame(const EncoderOptions& options, const std::vector<float>& transforms, uint32_t t,
                        std::vector<float>& centroids) {
  KMeansResult clusters = kmeans(transforms, 9, options.clusters, centroids.empty() ? nullptr : &centroids,
                                 options.kmeans_iterations, kKMeansSeed + t);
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

// Step 7, the residual modes: fitted to the GOP's residuals (what the decoder's solves miss) and
// coded into its key frame. Anchors keep their sent positions. The modes only refine the frames,
// so a GOP whose modes cannot be coded (a value out of range) goes without them. Their count is
// held to what a decoder with the default limits accepts.
ModeFitOptions mode_fit_options(const SequenceContext& sequence, size_t intermediate_frames, uint32_t wanted) {
  const EncoderOptions& options = sequence.options;
  const format::DecodeLimits limits;
  const uint64_t frames = intermediate_frames;
  const uint64_t base = format::estimated_decoder_memory(sequence.vertex_count, sequence.face_count, options.clusters);
  const uint64_t per_mode = (uint64_t(sequence.vertex_count) + 3 * frames) * format::kBytesPerModeNumber;
  uint64_t affordable = base < limits.max_memory_bytes ? (limits.max_memory_bytes - base) / per_mode : 0;
  affordable = std::min(affordable, format::kMaxModeValues / (3 * frames));
  ModeFitOptions fit;
  fit.modes = uint32_t(std::min<uint64_t>(wanted, affordable));
  fit.coefficient_step = std::ldexp(sequence.anchor_step, sequence.coefficient_step_shift());
  fit.mode_step_log2 = options.mode_value_step_log2;
  fit.dead_zone = options.mode_dead_zone;
  fit.min_energy_per_vertex = options.mode_min_energy;
  return fit;
}

// The fields of quantised modes; false (and no fields) if there are none or a value is out of range.
bool code_modes(const SequenceContext& sequence, const QuantisedModes& modes, size_t intermediate_frames,
                format::ResidualModeFields& fields) {
  fields = format::ResidualModeFields{};
  if (modes.modes == 0) return false;
  fields.mode_count = modes.modes;
  fields.coefficient_step_shift = sequence.coefficient_step_shift();
  fields.mode_step_log2 = sequence.options.mode_value_step_log2;
  fields.mode_frames = uint32_t(intermediate_frames);
  if (!mode_value_residuals(modes.values, modes.modes, fields.mode_value_residuals) ||
      !coefficient_residuals(modes.coefficients, modes.modes, sequence.lower_neighbours, fields.coefficient_residuals)) {
    fields = format::ResidualModeFields{};
    return false;
  }
  return true;
}

// The errors of the GOP's frames as the decoder will output them: the decoded key frame, and each
// intermediate frame's reconstruction (the original minus `residuals`) plus its residual modes, if
// coded, the sum formed as the decoder forms it, then rounded to float32.
ErrorAccumulator measure_gop(const SequenceContext& sequence, const std::vector<std::vector<double>>& frames,
                             const std::vector<double>& decoded_key, const std::vector<std::vector<double>>& residuals,
                             const QuantisedModes* modes, const format::ResidualModeFields& fields,
                             bool with_normals = true) {
  ErrorAccumulator errors(sequence.faces, with_normals);
  auto as_output = [](std::vector<double>& positions) {
    for (double& v : positions) v = double(float(v));
  };
  std::vector<double> decoded = decoded_key;
  as_output(decoded);
  errors.add_frame(frames[0], decoded);
  ModeCoefficients coefficients;
  std::vector<double> scaled_values, scratch;
  if (modes) {
    coefficients.assign(modes->coefficients, modes->modes);
    const double scale = std::ldexp(sequence.anchor_step, fields.coefficient_step_shift - fields.mode_step_log2);
    for (int64_t value : modes->values) scaled_values.push_back(double(value) * scale);
  }
  for (size_t m = 0; m < residuals.size(); ++m) {
    const std::vector<double>& target = frames[m + 1];
    for (size_t i = 0; i < target.size(); ++i) decoded[i] = target[i] - residuals[m][i];
    if (modes) coefficients.add_to(&scaled_values[m * modes->modes * 3], decoded, scratch);
    as_output(decoded);
    errors.add_frame(target, decoded);
  }
  return errors;
}

// The intermediate frames' payloads, and their bytes per part for reports.
void serialize_intermediates(const std::vector<format::IntermediateFrameChunk>& intermediates, uint32_t face_count,
                             std::vector<std::vector<uint8_t>>& payloads, std::vector<FrameRecord>& records) {
  for (const format::IntermediateFrameChunk& intermediate : intermediates) {
    format::IntermediateFrameLayout layout;
    payloads.push_back(format::serialize(intermediate, face_count, &layout));
    FrameRecord record;
    record.frame = intermediate.frame_index;
    record.clusters = intermediate.cluster_count;
    record.bytes.labels = layout.label_bytes;
    record.bytes.matrices = layout.matrix_bytes;
    record.bytes.anchors = layout.anchor_bytes;
    record.bytes.container = layout.header_bytes + format::kChunkOverhead;
    records.push_back(record);
  }
}

// What a GOP's coding needs whatever its cluster count: its key frame (step 1), every face's
// transforms (step 2), and with labels per GOP their trajectories, projected.
struct GopBasis {
  KeyFrameState state;
  format::KeyFrameChunk key_chunk;
  std::vector<std::vector<float>> transforms;
  Trajectories trajectories;
};

// Without trajectories, its drafts must take their labels from another's (code_gop_frames).
bool prepare_gop(const SequenceContext& sequence, uint32_t key, const std::vector<std::vector<double>>& frames,
                 CodedKeyFrame* precoded, GopBasis& basis, std::string& error, bool with_trajectories = true) {
  if (!code_key_frame(sequence, key, frames[0], precoded, basis.state, basis.key_chunk, error)) return false;
  basis.transforms = face_transforms(sequence, basis.state, frames);
  if (with_trajectories && sequence.options.labels_per_gop && frames.size() > 1)
    basis.trajectories = face_trajectories(sequence.options, basis.transforms, basis.state.used.size());
  return true;
}

// A GOP coded at one setting up to its residual modes (steps 3 to 6).
struct GopDraft {
  std::vector<Labelling> labellings;  // per intermediate frame, or one for the GOP (labels_per_gop)
  std::vector<format::IntermediateFrameChunk> intermediates;
  std::vector<std::vector<uint8_t>> payloads;  // the intermediates serialised, and their records
  std::vector<FrameRecord> records;
  std::vector<std::vector<double>> residuals;  // per intermediate frame, when reconstructed
};

// `labels_from`, if given, is a draft of the same GOP whose labels are taken instead of clustering
// again (when its key frame used the same faces): a key frame at another qp moves the transforms
// too little to change which faces move alike.
bool code_gop_frames(const SequenceContext& sequence, uint32_t key, const std::vector<std::vector<double>>& frames,
                     GopBasis& basis, bool reconstruct, GopDraft& draft, std::string& error,
                     const GopDraft* labels_from = nullptr) {
  const EncoderOptions& options = sequence.options;
  KeyFrameState& state = basis.state;
  AnchorCoder anchor_coder(state.anchors, sequence.anchor_step);
  if (!anchor_coder.start(state.decoded))
    return error = at_frame(key, "the mesh lies too far from the origin for its size"), false;

  const uint32_t intermediate_count = uint32_t(frames.size() - 1);
  const bool reuse = labels_from && !labels_from->labellings.empty() &&
                     labels_from->labellings[0].labels.size() == state.used.size();
  if (reuse) {
    draft.labellings = labels_from->labellings;
  } else if (options.labels_per_gop && intermediate_count > 0) {
    draft.labellings.push_back(cluster_trajectories(options, basis.trajectories, key));
  }

  ClusterMatrixCoder matrix_coder(options.matrix_step_log2, options.matrix_dead_zone);
  std::vector<uint32_t> labels(sequence.face_count, 0);  // per face, as the decoder holds them
  std::vector<float> centroids;                          // per-frame clustering: the previous frame's
  // What the decoder's solve misses in each frame (original minus reconstruction): for the
  // residual modes, and for measuring the errors.
  draft.residuals.assign(reconstruct ? intermediate_count : 0, {});
  draft.intermediates.assign(intermediate_count, {});
  for (uint32_t m = 0; m < intermediate_count; ++m) {
    const uint32_t t = key + 1 + m;
    const std::vector<double>& target = frames[m + 1];
    format::IntermediateFrameChunk& intermediate = draft.intermediates[m];
    intermediate.frame_index = t;
    // Step 3.
    if (!reuse && !options.labels_per_gop)
      draft.labellings.push_back(cluster_frame(options, basis.transforms[m], t, centroids));
    const Labelling& frame_labelling = draft.labellings[draft.labellings.size() == 1 ? 0 : m];
    intermediate.cluster_count = frame_labelling.clusters;
    code_label_changes(state.used, frame_labelling.labels, labels, intermediate);
    // Step 4, one matrix per cluster (Eq. 10), coded on the matrix step.
    const std::vector<Eigen::Matrix3d> matrices = fit_cluster_matrices(
        frame_labelling.clusters, frame_labelling.labels, state.used, sequence.faces, state.frame, target);
    std::vector<Eigen::Matrix3d> decoded_matrices;
    if (!matrix_coder.code(matrices, intermediate.matrix_residuals, &decoded_matrices, error))
      return error = at_frame(t, error), false;
    // Step 5.
    std::vector<double> anchor_positions;
    if (!anchor_coder.code(target, intermediate.anchor_residuals, anchor_positions, error))
      return error = at_frame(t, error), false;
    // Step 6, the decoder's reconstruction of this frame, exactly as it will form it.
    if (reconstruct) {
      std::vector<double>& residual = draft.residuals[m];
      if (!state.system.solve(labels, decoded_matrices, anchor_positions, residual))
        return error = at_frame(t, state.system.error()), false;
      for (size_t i = 0; i < residual.size(); ++i) residual[i] = target[i] - residual[i];
    }
  }
  serialize_intermediates(draft.intermediates, sequence.face_count, draft.payloads, draft.records);
  return true;
}

// The bytes of the GOP's KEYF chunk in the file, header included, without modes. The vertex map
// is counted for the first GOP only: the later ones' is nearly always the same map, which the
// file then does not repeat.
uint64_t key_chunk_bytes(const GopBasis& basis) {
  format::KeyFrameChunk key = basis.key_chunk;
  if (key.frame_index != 0) {
    key.has_vertex_map = false;
    key.vertex_map.clear();
  }
  return format::serialize(key).size() + format::kChunkOverhead;
}

// The bytes of its INTF chunks, headers included.
uint64_t intermediate_chunk_bytes(const GopDraft& draft) {
  uint64_t bytes = 0;
  for (const std::vector<uint8_t>& payload : draft.payloads) bytes += payload.size() + format::kChunkOverhead;
  return bytes;
}

// The bytes of its RMOD chunk, if it has modes.
uint64_t modes_chunk_bytes(uint32_t key, const format::ResidualModeFields& fields) {
  if (fields.mode_count == 0) return 0;
  return format::serialize(format::ResidualModesChunk{key, fields}).size() + format::kChunkOverhead;
}

// The GOP's chunks and record from a draft and its modes.
void finish_gop(const SequenceContext& sequence, uint32_t key, const std::vector<std::vector<double>>& frames,
                GopBasis& basis, GopDraft& draft, const format::ResidualModeFields& fields,
                std::optional<ErrorAccumulator> errors, CodedGop& gop) {
  const EncoderOptions& options = sequence.options;
  gop.key_chunk = std::move(basis.key_chunk);
  gop.key_chunk.modes = fields;
  gop.errors = std::move(errors);
  gop.intermediate_payloads = std::move(draft.payloads);
  gop.intermediate_records = std::move(draft.records);
  GopRecord& record = gop.record;
  record.first_frame = key;
  record.frames = uint32_t(frames.size());
  for (const format::IntermediateFrameChunk& intermediate : draft.intermediates)
    record.max_clusters = std::max(record.max_clusters, intermediate.cluster_count);
  record.key_frame_qp = options.key_frame_qp;
  record.matrix_step_log2 = options.matrix_step_log2;
  if (fields.mode_count > 0) {
    record.residual_modes = fields.mode_count;
    record.mode_coefficient_step_log2 = options.mode_coefficient_step_log2;
    record.mode_value_step_log2 = fields.mode_step_log2;
  }
}

// The fixed settings: the options as given.
bool encode_gop_as_set(const SequenceContext& sequence, uint32_t key, const std::vector<std::vector<double>>& frames,
                       CodedKeyFrame* precoded, CodedGop& gop) {
  const size_t intermediate_count = frames.size() - 1;
  const bool with_modes = sequence.options.residual_modes > 0 && intermediate_count > 0;
  auto basis = std::make_unique<GopBasis>();
  auto draft = std::make_unique<GopDraft>();
  if (!prepare_gop(sequence, key, frames, precoded, *basis, gop.error) ||
      !code_gop_frames(sequence, key, frames, *basis, with_modes || sequence.measure_errors, *draft, gop.error))
    return false;
  QuantisedModes modes;
  format::ResidualModeFields fields;
  bool modes_coded = false;
  if (with_modes) {
    const ModeFitOptions fit = mode_fit_options(sequence, intermediate_count, sequence.options.residual_modes);
    modes_coded = fit.modes > 0 &&
                  fit_residual_modes(draft->residuals, sequence.lower_neighbours, basis->key_chunk.anchors, fit, modes) &&
                  code_modes(sequence, modes, intermediate_count, fields);
  }
  std::optional<ErrorAccumulator> errors;
  if (sequence.measure_errors)
    errors = measure_gop(sequence, frames, basis->state.decoded, draft->residuals, modes_coded ? &modes : nullptr,
                         fields);
  finish_gop(sequence, key, frames, *basis, *draft, fields, std::move(errors), gop);
  return true;
}

// With a target (EncoderOptions::target), the settings a GOP steps through, coarse to fine: its
// cluster count, and at each count one or more mode coefficient steps. A count's frames are coded
// and its residual modes fitted once, for all its steps; within each step the residual mode count
// is searched. The matrix step, the key frame's qp and the anchor step are the file's (SEQH holds
// the matrix step for every frame) and stay as given. The steps follow the best fixed settings at
// equal KG on the shared sequences (tests/bench/targets.sh), which pair 2^-8 with 32 to 128
// clusters and finer steps with 128 to 256.
struct TargetLevel {
  uint32_t clusters;
  std::array<int8_t, 3> mode_coefficient_step_log2;  // coarse to fine; 0 ends the list
};
constexpr TargetLevel kTargetLevels[] = {{4, {8}},          {8, {8}},        {16, {8, 9}},   {32, {8, 9, 10}},
                                         {64, {8, 9, 10}}, {128, {8, 10}}, {256, {10, 12}}};
constexpr int kTargetLevelCount = int(sizeof kTargetLevels / sizeof kTargetLevels[0]);
constexpr int kFirstTargetLevel = 3;  // 32 clusters: the defaults' count, at both steps, then 64
// The key frame's qp a target may choose, around the asked one (--key-qp). It tries two (each
// costs about a level), which reach most of the gain (crane at kg=0.5: 0.900 bpvf at qp 14, 0.858
// at 12, 0.853 at 11).
constexpr int kLowestTargetKeyQp = 10, kHighestTargetKeyQp = 18;
// With a target, a GOP also tries kTargetAnchorFactor times the asked anchors.
constexpr uint32_t kTargetAnchorFactor = 3;

// One way to code the GOP: a level and a mode count, with what it gives.
struct TargetCandidate {
  int level = -1;
  uint32_t modes = 0;
  QuantisedModes quantised;  // the modes as fields hold them, if coded
  format::ResidualModeFields fields;
  // Measured only for a normal or vertex target (the normals only for the first); a KG or size
  // target reads the KG from the modes' fit (kg_percent).
  std::optional<ErrorAccumulator> errors;
  double kg_percent = 0;
  uint64_t bytes = 0;  // for a quality target, only once it is a level's choice
  double metric = 0;  // the target's measure: KG %, normal °, vertex error in L̄, or bpvf
  bool met = false;
};

// Which of two candidates to keep: one that meets the target before one that does not; among those
// that meet it, the smaller (or for bpvf, the one with the lower KG); among those that do not,
// the nearer.
bool better(const EncoderTarget& target, const TargetCandidate& a, const TargetCandidate& b) {
  if (b.level < 0) return true;
  if (a.met != b.met) return a.met;
  if (!a.met) return a.metric < b.metric;  // both above the target: the nearer
  if (target.measure == EncoderTarget::Measure::kBpvf) return a.kg_percent < b.kg_percent;
  return a.bytes < b.bytes;
}

// The context of one level's options, which must outlive it.
SequenceContext with_options(const SequenceContext& sequence, const EncoderOptions& options) {
  return SequenceContext{options,
                         sequence.faces,
                         sequence.key_faces,
                         sequence.vertex_count,
                         sequence.face_count,
                         sequence.anchor_step,
                         sequence.lower_neighbours,
                         sequence.measure_errors};
}

bool encode_gop_for_target(const SequenceContext& sequence, uint32_t key, const std::vector<std::vector<double>>& frames,
                           CodedKeyFrame* precoded, CodedGop& gop) {
  const EncoderTarget& target = sequence.options.target;
  const bool size_target = target.measure == EncoderTarget::Measure::kBpvf;
  const size_t intermediate_count = frames.size() - 1;
  // The first key frame fixed the file's connectivity (CONK): at another qp, it must come out of
  // Draco with the same map, points and faces.
  std::optional<CodedKeyFrame> first_key;
  if (precoded) first_key = *precoded;
  // The key frame, the transforms and the trajectories are the same at every level.
  auto basis = std::make_shared<GopBasis>();
  if (!prepare_gop(sequence, key, frames, precoded, *basis, gop.error)) return false;
  // The candidates are measured for what the target needs; the chosen one for everything below.
  const bool measure_normals = target.measure == EncoderTarget::Measure::kNormal;
  const bool measure_positions = measure_normals || target.measure == EncoderTarget::Measure::kVertex;
  TargetCandidate best;
  std::unique_ptr<GopDraft> best_draft;
  std::shared_ptr<GopBasis> best_basis;
  EncoderOptions best_options;
  // Codes the GOP at one level on `basis` (its key frame coded with key_options) and keeps it
  // if it is better than the best so far: whether it was, or nothing on an error (in gop.error).
  // With `only_step`, at that one of the level's steps, with `labels_from`, on its labels, and with
  // a `modes_hint`, searching the mode count from there.
  auto try_level = [&](int level, const EncoderOptions& key_options, const std::shared_ptr<GopBasis>& basis,
                       int only_step = 0, const GopDraft* labels_from = nullptr,
                       std::optional<uint32_t> modes_hint = std::nullopt) -> std::optional<bool> {
    TargetLevel setting = kTargetLevels[level];
    if (only_step != 0) setting.mode_coefficient_step_log2 = {int8_t(only_step)};
    const uint64_t key_bytes = key_chunk_bytes(*basis);
    EncoderOptions options = key_options;
    options.clusters = setting.clusters;
    options.residual_modes = format::kMaxResidualModes;
    // The fit's energy floor (if any) is the finest step's, which finds the most modes: a coarser
    // step's mode count search then takes fewer if that is cheaper.
    for (int8_t step : setting.mode_coefficient_step_log2)
      if (step != 0) options.mode_coefficient_step_log2 = step;
    auto draft = std::make_unique<GopDraft>();
    ResidualModeFit fit;
    {
      const SequenceContext at_finest = with_options(sequence, options);
      if (!code_gop_frames(at_finest, key, frames, *basis, true, *draft, gop.error, labels_from)) return std::nullopt;
      const ModeFitOptions fit_options = mode_fit_options(at_finest, intermediate_count, options.residual_modes);
      if (intermediate_count > 0 && fit_options.modes > 0 &&
          !fit.fit(draft->residuals, basis->key_chunk.anchors, sequence.vertex_count, fit_options))
        fit = ResidualModeFit{};
    }
    const uint64_t fixed_bytes = key_bytes + intermediate_chunk_bytes(*draft);
    // For KG from the fit: the GOP's KG sums without modes, which the fit's remaining energy then
    // corrects (a normal or vertex target measures every candidate instead).
    std::optional<ErrorAccumulator> without_modes;
    double fitted_energy = 0;
    if (!measure_positions) {
      without_modes = measure_gop(sequence, frames, basis->state.decoded, draft->residuals, nullptr, {}, false);
      fitted_energy = fit.energy();
    }
    auto kg_with = [&](double remaining_energy) {
      const double error2 = without_modes->squared_error() - fitted_energy + remaining_energy;
      const double spread2 = without_modes->squared_spread();
      return spread2 > 0 ? 100.0 * std::sqrt(std::max(0.0, error2) / spread2) : 0.0;
    };
    bool improved = false;
    for (int8_t step : setting.mode_coefficient_step_log2) {
      if (step == 0) break;
      options.mode_coefficient_step_log2 = step;
      const SequenceContext at_step = with_options(sequence, options);
      const ModeFitOptions fit_options = mode_fit_options(at_step, intermediate_count, options.residual_modes);
      // The measure at r modes (0 .. fit.modes()), each tried once.
      std::vector<std::optional<TargetCandidate>> tried(fit.modes() + 1);
      // The modes' steps, for measuring before their fields are coded.
      format::ResidualModeFields steps;
      steps.coefficient_step_shift = at_step.coefficient_step_shift();
      steps.mode_step_log2 = options.mode_value_step_log2;
      // A candidate's quality, from its quantised modes.
      auto measure = [&](TargetCandidate& c) {
        if (measure_positions) {
          c.errors = measure_gop(at_step, frames, basis->state.decoded, draft->residuals,
                                 c.modes > 0 ? &c.quantised : nullptr, steps, measure_normals);
          c.kg_percent = c.errors->summary().kg_percent;
        } else {
          c.kg_percent =
              kg_with(c.modes > 0 ? fit.remaining_energy(c.quantised, fit_options.coefficient_step) : fitted_energy);
        }
      };
      // Its fields and bytes, which a quality target needs only for a step's choice.
      auto code = [&](TargetCandidate& c) {
        if (c.modes > 0 && !code_modes(at_step, c.quantised, intermediate_count, c.fields)) {
          c.modes = 0;  // a coefficient too far from its prediction to send: no modes
          c.quantised = QuantisedModes{};
          measure(c);
        }
        c.bytes = fixed_bytes + modes_chunk_bytes(key, c.fields);
      };
      auto judge = [&](TargetCandidate& c) {
        ErrorSummary summary;
        if (c.errors) summary = c.errors->summary(); else summary.kg_percent = c.kg_percent;
        c.metric = target_figure(target, summary, c.bytes, sequence.vertex_count, uint32_t(frames.size()));
        c.met = c.metric <= target.value;
      };
      auto at = [&](uint32_t r) -> TargetCandidate& {
        if (!tried[r]) {
          TargetCandidate c;
          c.level = level;
          const bool quantised = r > 0 && fit.quantise(r, sequence.lower_neighbours, fit_options, c.quantised);
          c.modes = quantised ? c.quantised.modes : 0;
          if (!quantised) c.quantised = QuantisedModes{};
          measure(c);
          if (size_target) code(c);
          judge(c);
          tried[r] = std::move(c);
        }
        return *tried[r];
      };
      auto meets = [&](uint32_t r) { return at(r).met; };
      const uint32_t chosen = modes_hint ? choose_mode_count_near(size_target, fit.modes(), *modes_hint, meets)
                                         : choose_mode_count(size_target, fit.modes(), meets);
      TargetCandidate& candidate = at(chosen);
      if (!size_target) {
        code(candidate);
        judge(candidate);
      }
      if (!better(target, candidate, best)) continue;
      best = std::move(candidate);
      best_options = options;
      improved = true;
    }
    if (improved) {
      best_draft = std::move(draft);
      best_basis = basis;
    }
    return improved;
  };
  // The defaults' cluster count at both steps and the next finer level first, since the cost
  // need not fall steadily either way; then on from the best of them (coarser from the first,
  // finer from the others) while that keeps improving. A quality target not met yet: finer until
  // it is. A size target over budget: coarser until it fits.
  constexpr int kFirstProbes = 2;
  auto at_asked_qp = [&](int level) { return try_level(level, sequence.options, basis); };
  for (int level = kFirstTargetLevel; level < kFirstTargetLevel + kFirstProbes; ++level)
    if (!at_asked_qp(level).has_value()) return false;
  int direction = best.level > kFirstTargetLevel ? +1 : -1;
  if (!best.met) direction = size_target ? -1 : +1;
  for (int level = direction > 0 ? kFirstTargetLevel + kFirstProbes : kFirstTargetLevel - 1;
       level >= 0 && level < kTargetLevelCount; level += direction) {
    const std::optional<bool> improved = at_asked_qp(level);
    if (!improved.has_value()) return false;
    const bool still_missing = !best.met && (size_target ? direction < 0 : direction > 0);
    if (!*improved && !still_missing) break;
  }
  // Then the key frame's settings, at the best level and step and on its labels. Codes the GOP with
  // its key frame at `qp` and with `extra_anchors`: whether that was better. A key frame whose
  // coding fails, or (the first) whose Draco points come out otherwise, is not taken.
  auto try_key_frame = [&](int qp, uint32_t extra_anchors) {
    EncoderOptions key_options = best_options;
    key_options.key_frame_qp = qp;
    key_options.extra_anchors = extra_anchors;
    const SequenceContext at_key = with_options(sequence, key_options);
    std::optional<CodedKeyFrame> coded;
    if (first_key && qp == sequence.options.key_frame_qp) {
      coded = *first_key;  // the first key frame as the file began with it
    } else if (first_key) {
      coded.emplace();
      std::string ignored;
      if (!encode_key_frame(frames[0], sequence.key_faces, qp, *coded, ignored) ||
          coded->vertex_map != first_key->vertex_map || coded->point_vertices != first_key->point_vertices ||
          coded->faces != first_key->faces)
        return false;
    }
    auto key_basis = std::make_shared<GopBasis>();
    const bool prepared = prepare_gop(at_key, key, frames, coded ? &*coded : nullptr, *key_basis, gop.error, false);
    const bool improved =
        prepared && key_basis->state.used == best_basis->state.used &&  // else the labels would not fit
        try_level(best.level, key_options, key_basis, best_options.mode_coefficient_step_log2, best_draft.get(),
                  best.modes)
            .value_or(false);
    gop.error.clear();  // what a failed trial said: the GOP keeps its best so far
    return improved;
  };
  // The qp: a step one way (finer first where more bits are wanted, a quality missed or a size not
  // spent), and a second one on if that improved, else a step the other way.
  const bool want_more = size_target ? best.met : !best.met;
  const int asked_qp = sequence.options.key_frame_qp;
  const uint32_t asked_anchors = sequence.options.extra_anchors;
  const int first_direction = want_more ? +1 : -1;
  auto qp_allowed = [](int qp) { return qp >= kLowestTargetKeyQp && qp <= kHighestTargetKeyQp; };
  if (qp_allowed(asked_qp + first_direction) && try_key_frame(asked_qp + first_direction, asked_anchors)) {
    if (qp_allowed(asked_qp + 2 * first_direction)) try_key_frame(asked_qp + 2 * first_direction, asked_anchors);
  } else if (qp_allowed(asked_qp - first_direction)) {
    try_key_frame(asked_qp - first_direction, asked_anchors);
  }
  // Then more anchors, which tie the solve closer to the original where the clusters follow the
  // motion loosely (horse-gallop at kg=0.184: 3 % fewer bytes with 48 instead of 16).
  if (asked_anchors > 0) try_key_frame(best_options.key_frame_qp, asked_anchors * kTargetAnchorFactor);
  const SequenceContext chosen_context = with_options(sequence, best_options);
  double figure = best.metric;
  if (sequence.measure_errors && !measure_normals) {
    // Measured in full, as the decoder will give it: the figure the GOP is said to reach.
    best.errors = measure_gop(chosen_context, frames, best_basis->state.decoded, best_draft->residuals,
                              best.modes > 0 ? &best.quantised : nullptr, best.fields);
    figure = target_figure(target, best.errors->summary(), best.bytes, sequence.vertex_count, uint32_t(frames.size()));
  }
  finish_gop(chosen_context, key, frames, *best_basis, *best_draft, best.fields,
             sequence.measure_errors ? std::move(best.errors) : std::nullopt, gop);
  gop.record.target_met = figure <= target.value;
  gop.target_figure = figure;
  return true;
}

}  // namespace

double target_figure(const EncoderTarget& target, const ErrorSummary& errors, uint64_t bytes, uint32_t vertex_count,
                     uint32_t frames) {
  switch (target.measure) {
    case EncoderTarget::Measure::kKg:
      return errors.kg_percent;
    case EncoderTarget::Measure::kNormal:
      return errors.normal_error_deg;
    case EncoderTarget::Measure::kVertex:
      return errors.max_vertex_error;
    case EncoderTarget::Measure::kBpvf:
    case EncoderTarget::Measure::kNone:
      break;
  }
  return 8.0 * double(bytes) / (double(vertex_count) * double(frames));
}

uint32_t most_clusters(const EncoderOptions& options) {
  if (options.target.measure == EncoderTarget::Measure::kNone) return options.clusters;
  uint32_t most = 0;
  for (const TargetLevel& level : kTargetLevels) most = std::max(most, level.clusters);
  return most;
}

bool encode_gop(const SequenceContext& sequence, uint32_t key, const std::vector<std::vector<double>>& frames,
                CodedKeyFrame* precoded, CodedGop& gop) {
  if (sequence.options.target.measure != EncoderTarget::Measure::kNone)
    return encode_gop_for_target(sequence, key, frames, precoded, gop);
  return encode_gop_as_set(sequence, key, frames, precoded, gop);
}

bool encode_gop_pieces(const SequenceContext& sequence, uint32_t key, const std::vector<std::vector<double>>& frames,
                       CodedKeyFrame* precoded, std::vector<CodedGop>& pieces) {
  const EncoderTarget& target = sequence.options.target;
  const bool size_target = target.measure == EncoderTarget::Measure::kBpvf;
  const bool may_split = target.measure != EncoderTarget::Measure::kNone && frames.size() >= 2 * kShortestSplitGop;
  std::optional<CodedKeyFrame> precoded_copy;  // the first half's key frame is the same frame
  if (may_split && precoded) precoded_copy = *precoded;
  CodedGop whole;
  if (!encode_gop(sequence, key, frames, precoded, whole)) {
    pieces.push_back(std::move(whole));
    return false;
  }
  // A quality missed, or a size left far from spent, even at the finest setting.
  const bool split = may_split && (size_target ? whole.target_figure < kUnspentSize * target.value && whole.errors
                                               : !whole.record.target_met);
  if (!split) {
    pieces.push_back(std::move(whole));
    return true;
  }
  const size_t half = frames.size() / 2;
  const std::vector<std::vector<double>> first(frames.begin(), frames.begin() + half);
  const std::vector<std::vector<double>> second(frames.begin() + half, frames.end());
  std::vector<CodedGop> halves;
  if (!encode_gop_pieces(sequence, key, first, precoded_copy ? &*precoded_copy : nullptr, halves) ||
      !encode_gop_pieces(sequence, key + uint32_t(half), second, nullptr, halves)) {
    pieces.push_back(std::move(halves.back()));
    return false;
  }
  bool keep = false;
  if (size_target) {
    // Kept if the pieces together stay within the size and come nearer the original.
    double bits = 0;
    bool measured = true;
    ErrorAccumulator errors(sequence.faces);
    for (const CodedGop& piece : halves) {
      bits += piece.target_figure * double(piece.record.frames);
      if (piece.errors) errors.append(*piece.errors); else measured = false;
    }
    keep = measured && bits <= target.value * double(frames.size()) &&
           errors.summary().kg_percent < whole.errors->summary().kg_percent;
  } else {
    // Kept if every piece meets the quality, or the farthest is nearer to it than the whole GOP.
    bool all_met = true;
    double farthest = 0;
    for (const CodedGop& piece : halves) {
      all_met = all_met && piece.record.target_met;
      farthest = std::max(farthest, piece.target_figure);
    }
    keep = all_met || farthest < whole.target_figure;
  }
  if (keep) {
    for (CodedGop& piece : halves) pieces.push_back(std::move(piece));
  } else {
    pieces.push_back(std::move(whole));
  }
  return true;
}

}  // namespace ltmc
