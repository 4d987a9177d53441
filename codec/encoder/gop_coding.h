#pragma once
// A GOP's coding, step by step, as the fixed settings (gop_encoder.cpp) and the target search
// (target_search.cpp) both use it: the key frame and what the solver needs from it (step 1),
// every face's transforms (2), the labels (3), the cluster matrices (4), the anchors (5), the
// decoder's reconstruction (6) and the residual modes (7). Internal to the encoder.
#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "codec/common/reconstruction.h"
#include "codec/encoder/error_measures.h"
#include "codec/encoder/gop_encoder.h"
#include "codec/encoder/key_frame_encoding.h"
#include "codec/encoder/residual_mode_fit.h"
#include "format/intermediate_frame_chunk.h"
#include "format/key_frame_chunk.h"
#include "format/residual_modes_chunk.h"

namespace ltmc {

// Everything the encoder keeps about the GOP's key frame, as the decoder will see it.
struct KeyFrameState {
  std::vector<double> decoded;
  std::vector<uint32_t> point_vertices;  // the coded key frame's, which CONK lists for the first
  std::vector<uint8_t> face_used;
  std::vector<uint32_t> used;                  // the used faces, ascending
  std::vector<Eigen::Matrix3d> frame;          // V per face (identity for the unused)
  std::vector<Eigen::Matrix3d> frame_inverse;  // V⁻¹ per face (identity for the unused)
  std::vector<uint32_t> anchors;
  ReconstructionSystem system;
};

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

// What a GOP's coding needs whatever its cluster count: its key frame (step 1) and with labels
// per GOP the faces' trajectories (step 2), projected. The transforms themselves are formed from
// the frames where they are read (face_transforms), not held: 9 floats per face and frame would
// be three times the frames in double.
struct GopBasis {
  KeyFrameState state;
  format::KeyFrameChunk key_chunk;
  Trajectories trajectories;
};

// Step 2, the transforms (the paper's Eq. 4) of one frame: 9 floats per used face of the key
// frame `state`, row by row, its local frame in `frame` times its inverse one in the decoded key
// frame. The same floats wherever and however often they are formed. On `threads` threads.
std::vector<float> face_transforms(const std::vector<uint32_t>& faces, const KeyFrameState& state,
                                   const HeldFrame& frame, uint32_t threads);
// One used face's (u, in state.used), into out[0..8].
void face_transform(const std::vector<uint32_t>& faces, const KeyFrameState& state, const HeldFrame& frame, size_t u,
                    float* out);

// A GOP coded at one setting up to its residual modes (steps 3 to 6).
struct GopDraft {
  std::vector<Labelling> labellings;  // per intermediate frame, or one for the GOP (labels_per_gop)
  std::vector<format::IntermediateFrameChunk> intermediates;
  // The intermediates serialised, and a record per frame: one INTG (1.6), or one INTF per frame.
  std::vector<std::vector<uint8_t>> payloads;
  uint32_t intermediate_chunk_type = 0;
  std::vector<FrameRecord> records;
  ResidualTrajectories residuals;  // when reconstructed: per intermediate frame, the anchors apart
};

// Steps 1 and 2, and the trajectories with labels per GOP. Without trajectories, its drafts must
// take their labels from another's (code_gop_frames). False with `error` naming the frame.
bool prepare_gop(const SequenceContext& sequence, uint32_t key, const GopFrames& frames, CodedKeyFrame* precoded,
                 GopBasis& basis, std::string& error, bool with_trajectories = true);

// Steps 3 to 6 at the sequence's options: the intermediate frames' chunks, serialised, and with
// `reconstruct` what the decoder's solves miss in each frame. `labels_from`, if given, is a draft
// of the same GOP whose labels are taken instead of clustering again (when its key frame used the
// same faces): a key frame at another qp moves the transforms too little to change which faces
// move alike. `release`, if given, is `basis` itself, coded on once (the fixed settings): what the
// solves do not read (its trajectories and local frames, the draft's labellings) is dropped
// before them, and the first run of solves takes its system instead of a copy.
bool code_gop_frames(const SequenceContext& sequence, uint32_t key, const GopFrames& frames, const GopBasis& basis,
                     bool reconstruct, GopDraft& draft, std::string& error, const GopDraft* labels_from = nullptr,
                     GopBasis* release = nullptr);

// The labels of `from` (drafted on a key frame whose used faces were `from_used`), carried to the
// used faces of `basis`, whose key frame is the same frame at another qp: a face used by both keeps
// its label, and one that only `basis` uses (a sliver at the other qp) takes the cluster whose
// mean transform, over the frames the labelling covers, is nearest its own. A face `basis` skips
// drops out. For a draft's labels_from.
std::vector<Labelling> carry_labels(const std::vector<Labelling>& from, const std::vector<uint32_t>& from_used,
                                    const GopBasis& basis, const std::vector<uint32_t>& faces, const GopFrames& frames,
                                    uint32_t threads);

// Step 7, the residual modes: fitted to the GOP's residuals (what the decoder's solves miss) and
// coded into its key frame. Anchors keep their sent positions. The modes only refine the frames,
// so a GOP whose modes cannot be coded (a value out of range) goes without them. Their count is
// held to what a decoder with the default limits accepts: the fit's options for `wanted` modes.
ModeFitOptions mode_fit_options(const SequenceContext& sequence, size_t intermediate_frames, uint32_t wanted);

// The fields of quantised modes; false (and no fields) if there are none or a value is out of range.
bool code_modes(const SequenceContext& sequence, const QuantisedModes& modes, size_t intermediate_frames,
                format::ResidualModeFields& fields);

// The errors of the GOP's frames as the decoder will output them: the decoded key frame, and each
// intermediate frame's reconstruction (the original minus `residuals`) plus its residual modes, if
// coded, the sum formed as the decoder forms it, then rounded to float32.
ErrorAccumulator measure_gop(const SequenceContext& sequence, const GopFrames& frames,
                             const std::vector<double>& decoded_key, const ResidualTrajectories& residuals,
                             const QuantisedModes* modes, const format::ResidualModeFields& fields,
                             bool with_normals = true);

// The bytes of the GOP's KEYF chunk in the file, header included, without modes. The vertex map
// is counted for the first GOP only: the later ones' is nearly always the same map, which the
// file then does not repeat.
uint64_t key_chunk_bytes(const GopBasis& basis);
// The bytes of its intermediate frames' chunks (its INTG, or INTFs), headers included.
uint64_t intermediate_chunk_bytes(const GopDraft& draft);
// The bytes of its RMOD chunk, if it has modes.
// Encoders of 1.6 send every GOP's mode coefficients as a significance mask and the nonzero ones
// (KEYF flag bit 3): on the shared sequences 7-18 % smaller than one svarint block at the SSDR
// KGs, 5 % on horse-gallop at the defaults.
constexpr bool kSplitModeCoefficients = true;
uint64_t modes_chunk_bytes(uint32_t key, const format::ResidualModeFields& fields);

// The GOP's chunks and record from a draft and its modes.
void finish_gop(const SequenceContext& sequence, uint32_t key, const GopFrames& frames, GopBasis& basis,
                GopDraft& draft, const format::ResidualModeFields& fields, std::optional<ErrorAccumulator> errors,
                CodedGop& gop);

}  // namespace ltmc
