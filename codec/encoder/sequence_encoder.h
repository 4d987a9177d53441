#pragma once
// The LTMC encoder: a sequence of frames with one connectivity in, one .ltmc byte stream out.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "codec/encoder/error_measures.h"

namespace ltmc {

// A quality or a size for the file to meet (ltmc-enc --target), instead of the fixed settings.
// Each GOP then chooses its cluster count, mode coefficient step and residual mode count so that
// its own measure meets the value: a KG error in percent, an area-weighted mean
// normal error in degrees, a largest vertex error in mean edge lengths, or bits per vertex and
// frame. (Each GOP's KG, normal error or bpvf at the value puts the file's at it too.)
struct EncoderTarget {
  enum class Measure { kNone, kKg, kNormal, kVertex, kBpvf };
  Measure measure = Measure::kNone;
  double value = 0;
};

// The figure a target speaks of, for frames with these errors in `bytes`: KG %, normal error °,
// largest vertex error in mean edges, or bits per vertex and frame.
double target_figure(const EncoderTarget& target, const ErrorSummary& errors, uint64_t bytes, uint32_t vertex_count,
                     uint32_t frames);

struct EncoderOptions {
  // A key frame every gop_length frames, the first frame being one (a last GOP shorter than half
  // of it joins the one before). With key_frames_at_cuts, also at every cut in the input (a frame
  // that jumps to another pose), from which the spacing starts again. With residual modes a long GOP pays: they follow what 32
  // clusters miss, and a GOP's mode coefficients cost the same for 20 frames as for 150.
  uint32_t gop_length = 150;
  bool key_frames_at_cuts = true;
  uint32_t clusters = 32;        // k-means clusters per intermediate frame
  // Draco position quantisation bits for key frames; 0: key_frame_qp_of's choice for the labels.
  int key_frame_qp = 0;
  uint32_t extra_anchors = 16;   // anchors spread by farthest-point sampling beyond the required ones
  int matrix_step_log2 = 5;      // cluster matrices are quantised to steps of 2^-5
  // Matrix residuals are rounded towards zero by this many steps: those within 0.5 + dead zone
  // steps of the prediction are sent as zero (0: plain rounding).
  double matrix_dead_zone = 0.4;
  int anchor_step_log2 = 10;     // anchors to steps of (first frame's bounding-box diagonal) · 2^-10
  // > 0: the anchor step itself, instead of one derived from the first frame encoded. Pieces of one
  // sequence encoded apart (ltmc-enc --frames) pass the whole sequence's, so that they can be joined.
  double anchor_step = 0;
  // Residual modes (format 1.2): each GOP's reconstruction errors are fitted by this many temporal
  // modes (0: none), their per-vertex coefficients quantised to (first frame's bounding-box
  // diagonal) · 2^-mode_coefficient_step_log2 and their per-frame values to 2^-mode_value_step_log2.
  uint32_t residual_modes = 40;
  int mode_coefficient_step_log2 = 10;
  int mode_value_step_log2 = 7;
  // Coefficients within 0.5 + this many steps of their prediction take the prediction (0: rounding).
  double mode_dead_zone = 0.3;
  // A GOP sends only the modes whose coefficients carry more than this many squared steps per
  // vertex (0: all residual_modes of them).
  double mode_min_energy = 0.0;
  int kmeans_iterations = 20;
  // GOP labels: trajectories are clustered in the space of their leading principal components
  // (0: in the full 9-per-frame space, as slow as it is exact).
  uint32_t trajectory_components = 32;
  // True: labels come from clustering each face's transforms over the whole GOP and are sent once
  // per GOP. False: the paper's setting, a new clustering every frame (labels sent as changes).
  bool labels_per_gop = true;
  // True: the file keeps the input's face order (CONN, a zstd-coded face list). False: the faces
  // come out in the first key frame's Draco order (CONK), the same triangles, for the few bytes of
  // CONK's listed points (crane: 2); vertex order is kept either way.
  bool keep_face_order = false;
  // True (encode_segments only): each segment's vertices are renumbered in its first key frame's
  // Draco point order, so that its vertex map is the identity and costs a few bytes; the decoder
  // then gives them in that order, not the input's. For content whose vertex order carries
  // nothing, a remeshed simulation with a new mesh every frame: there the map is most of what a
  // frame costs beyond its Draco mesh.
  bool key_frame_vertex_order = false;
  // Texture coordinates (format 1.5): 2 values (u, v) per corner of the input's faces, sent once
  // in a TEXC chunk; null or empty for none (the file then has no TEXC, as without this field).
  // Each axis is quantised to 2^texture_coordinate_bits − 1 steps over its range.
  std::shared_ptr<const std::vector<double>> texture_coordinates;
  int texture_coordinate_bits = 12;
  float frames_per_second = 30;
  // kNone: the settings above. Otherwise they are chosen per GOP (clusters, mode coefficient
  // step, residual modes, the key frame's qp stepped from key_frame_qp while it pays, and extra_anchors
  // or three times it); the other settings, such as the matrix step, stay.
  EncoderTarget target;
  // GOPs encoded at once. Every GOP depends only on its own frames, so the bytes are the same for
  // any number of threads.
  uint32_t threads = 1;
  // > 0: the most memory a whole-file encode (encode_sequence) may take, in bytes, by the estimate
  // of encoder_memory.h made before any GOP is coded: fewer GOPs are coded at once, or else the
  // GOPs are shortened, to fit; an input that does not fit even in GOPs of one frame is refused.
  // 0: no limit.
  uint64_t memory_limit = 0;
  // Where such a change to fit the memory is said, in one line (none: silently).
  std::function<void(const std::string& note)> notify;
};

// The key frames' Draco qp: the asked one, else by the labels. Labels per GOP: 11, a step of
// about 2^-11 of the box, one bit finer than the mode coefficients' default 2^-10 of its
// diagonal, where the key frame's error stays below what the modes leave (the 14 before: at the
// defaults horse-gallop then took 5.5 % more bits at the same KG, crane 4.5 % (KG -1 %), pcow 3.6 %
// (KG +2.6 %); chickenCrossing 3.5 % fewer at a 3 % higher KG). Labels per frame: 14, since a
// coarser key frame makes the transforms of its thin faces noisy, and so every frame's clustering
// (horse-gallop --labels frame at qp 11: 4.267 bpvf against 3.178, crane --mode paper 5.968
// against 5.251).
constexpr int kKeyFrameQpForGopLabels = 11, kKeyFrameQpForFrameLabels = 14;
// The finest key frame qp: 2^-24 of the box is float32's own precision, which the decoded frames
// are given in, and Draco's position coder holds an entropy table of 2^qp entries (at qp 24,
// 160 MB and 1.2 s for a 2904-vertex frame; at 30, 20 GB and 127 s).
constexpr int kMaxKeyFrameQp = 24;
inline int key_frame_qp_of(const EncoderOptions& options) {
  if (options.key_frame_qp > 0) return options.key_frame_qp;
  return options.labels_per_gop ? kKeyFrameQpForGopLabels : kKeyFrameQpForFrameLabels;
}

// The paper's setting (ltmc-enc --mode paper, ltmc-bench --labels frame): a new clustering every
// frame, and none of what LTMC adds to the reconstruction (no residual modes).
inline void use_paper_setting(EncoderOptions& options) {
  options.labels_per_gop = false;
  options.residual_modes = 0;
}

// Bytes of the file taken by each part. Their sum is the file size.
struct PartSizes {
  uint64_t key_frames = 0;    // Draco meshes, vertex maps, skipped-face lists
  uint64_t connectivity = 0;  // CONN's face list, or CONK's flags and listed points (a few bytes)
  uint64_t labels = 0;
  uint64_t matrices = 0;
  uint64_t anchors = 0;       // anchor indices in key frames, anchor positions in intermediate frames
  uint64_t modes = 0;         // residual modes: coefficients and mode values, in each GOP's RMOD
  uint64_t container = 0;     // file header, chunk headers and CRCs, sequence header, frame fields, seek index, final chunk
  uint64_t texture_coordinates = 0;  // TEXC's payload (format 1.5), 0 without texture coordinates
  uint64_t total() const {
    return key_frames + connectivity + labels + matrices + anchors + modes + container + texture_coordinates;
  }
};

// The anchor step the encoder derives from a sequence's first frame: its bounding-box diagonal · 2^-log2.
double default_anchor_step(const std::vector<double>& first_frame, int anchor_step_log2);

// What one frame of the file holds, for reports: its cluster count (0 for a key frame) and bytes per
// part. File-level bytes (file header, sequence header, connectivity, seek index, final chunk) are
// in no frame's record.
struct FrameRecord {
  uint32_t frame = 0;
  bool key_frame = false;
  uint32_t clusters = 0;
  PartSizes bytes;
};

// What one GOP of the file holds, for reports: the settings it was coded with, its bytes per part,
// and the errors of its frames as the decoder gives them (measured by the encoder, with the GOP's
// own mean edge length as the unit of Eq. 12 and the vertex error).
struct GopRecord {
  uint32_t first_frame = 0;
  uint32_t frames = 0;
  uint32_t max_clusters = 0;       // the largest cluster count among its intermediate frames
  int key_frame_qp = 0;
  int matrix_step_log2 = 0;
  uint32_t residual_modes = 0;     // 0: none
  int mode_coefficient_step_log2 = 0;  // when residual_modes > 0: steps of bounding-box diagonal · 2^-this
  int mode_value_step_log2 = 0;
  PartSizes bytes;                 // its KEYF, RMOD and INTF chunks
  ErrorSummary errors;
  bool target_met = true;          // with a target: false if even its finest setting missed it
};

// Fills `positions` (3 per vertex, input order) with frame `index`; false with `error` on failure.
// Called from several threads at once when EncoderOptions::threads > 1.
using FrameSource = std::function<bool(uint32_t index, std::vector<double>& positions, std::string& error)>;
using ProgressCallback = std::function<void(uint32_t frames_done)>;

// Encodes frames 0..frame_count-1 read from `source`, each GOP's frames in turn; with several threads
// `source` is called from all of them, possibly at once, so it must be safe for that. Deterministic: the same frames and options give
// the same bytes. False with `error` naming the frame at fault (the earliest GOP's, if several fail).
// `progress` is called, one call at a time, with the number of frames done so far. `gop_records`,
// if given, gets one record per GOP; measuring its errors costs about a decode.
bool encode_sequence(const EncoderOptions& options, const std::vector<uint32_t>& faces, uint32_t vertex_count,
                     uint32_t frame_count, const FrameSource& source, std::vector<uint8_t>& out, PartSizes& sizes,
                     std::string& error, const ProgressCallback& progress = {},
                     std::vector<FrameRecord>* frame_records = nullptr,
                     std::vector<GopRecord>* gop_records = nullptr);

}  // namespace ltmc
