#pragma once
// One GOP through the method's steps: its key frame, every face's transforms, clustering, the
// cluster matrices, the anchors, the reconstruction the decoder will form, and the residual modes
// fitted to what it misses. Each GOP depends only on its own frames, so GOPs can be coded at once.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "codec/common/residual_modes.h"
#include "codec/encoder/error_measures.h"
#include "codec/encoder/gop_frames.h"
#include "codec/encoder/key_frame_encoding.h"
#include "codec/encoder/search_effort.h"
#include "codec/encoder/sequence_encoder.h"
#include "format/key_frame_chunk.h"

namespace ltmc {

// What is shared by every GOP of a sequence.
struct SequenceContext {
  const EncoderOptions& options;
  const std::vector<uint32_t>& faces;      // the file's face order: every face index refers to it
  const std::vector<uint32_t>& key_faces;  // the input's, which key frames give Draco (same triangles)
  uint32_t vertex_count;
  uint32_t face_count;
  double anchor_step;
  const CoefficientOrder& coefficient_order;  // how the residual modes' coefficients are sent
  bool measure_errors;                      // fill CodedGop::errors
  // Whether the connectivity chunk is written after GOP 0 is coded, from the key frame it chose
  // (a whole-file encode), rather than before (a live one): the first key frame at another qp
  // then only has to keep the file's faces, not CONK's listed points too.
  bool connectivity_from_chosen_key = false;
  // The threads this GOP's coding may use inside it (parallel_for.h): its share of
  // EncoderOptions::threads while other GOPs are coded at once. The bytes do not depend on it.
  uint32_t threads = 1;
  // The same sequence with another thread budget.
  SequenceContext with_threads(uint32_t gop_threads) const {
    SequenceContext copy = *this;
    copy.threads = gop_threads;
    return copy;
  }
  // The modes' coefficient step is anchor_step · 2^this.
  int coefficient_step_shift() const { return options.anchor_step_log2 - options.mode_coefficient_step_log2; }
};

// One GOP's chunks, ready to be written in order. The key frame's vertex map is always filled in:
// whether it is sent or is "the same as before" depends on the GOP before, and is settled when the
// GOPs are written (SequenceWriter).
struct CodedGop {
  format::KeyFrameChunk key_chunk;  // its residual modes included, which are written as RMOD
  // Its intermediate frames: one INTG payload (1.6), or one INTF payload per frame.
  std::vector<std::vector<uint8_t>> intermediate_payloads;
  uint32_t intermediate_chunk_type = 0;
  std::vector<FrameRecord> intermediate_records;  // one per intermediate frame
  GopRecord record;                          // its settings (its bytes and errors are filled later)
  std::optional<ErrorAccumulator> errors;    // its frames as the decoder will give them, if measured
  double target_figure = 0;                  // with a target: the figure it reached (target_figure())
  std::vector<uint32_t> key_point_vertices;  // its key frame's CodedKeyFrame::point_vertices (CONK's for GOP 0)
  std::optional<TargetChoice> target_choice;  // with a target: the settings its search chose
  std::string error;
};

// The most clusters an intermediate frame may have (SEQH's max_clusters): with a target, the
// most its settings can choose.
uint32_t most_clusters(const EncoderOptions& options);

// Encodes the GOP whose key frame is frames[0]; frames[m] is frame key + m. `precoded`, if given,
// is frames[0]'s key frame, already coded (and taken). With a target, it
// tries settings until the GOP meets it, as hard as `plan` says. False with gop.error naming the
// frame.
bool encode_gop(const SequenceContext& sequence, uint32_t key, const GopFrames& frames, CodedKeyFrame* precoded,
                CodedGop& gop, const SearchPlan& plan = {});

// A quality target that a GOP misses even at its finest setting may be met by shorter GOPs, whose
// clusters and modes follow fewer frames: the GOP is then split in two halves, each coded for the
// target and split again if it still misses, down to kShortestSplitGop frames. The split is kept
// if every piece meets the target, or if the farthest piece is nearer to it than the whole GOP.
// Likewise a size target of which even the finest setting spends under kUnspentSize: the split is
// kept if the pieces stay within the size and have the lower KG.
constexpr uint32_t kShortestSplitGop = 8;
constexpr double kUnspentSize = 0.9;

// encode_gop, and with a quality target the split above: one CodedGop per piece, in frame order,
// appended to `pieces`, each piece searched as `plan` says. False with the error in the last piece.
bool encode_gop_pieces(const SequenceContext& sequence, uint32_t key, const GopFrames& frames, CodedKeyFrame* precoded,
                       std::vector<CodedGop>& pieces, const SearchPlan& plan = {});

}  // namespace ltmc
