#include "codec/encoder.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "codec/bounding_box.h"
#include "codec/gop_encoder.h"
#include "codec/key_frame_coding.h"
#include "codec/residual_modes.h"
#include "codec/sequence_writer.h"
#include "format/connectivity_chunk.h"
#include "format/container.h"
#include "format/residual_modes_chunk.h"  // the modes' limits
#include "format/sequence_header.h"

namespace ltmc {
namespace {

bool check_options(const EncoderOptions& options, std::string& error) {
  if (options.gop_length == 0 || options.clusters == 0) return error = "GOP length and clusters must be positive", false;
  if (options.key_frame_qp < 1 || options.key_frame_qp > 30) return error = "key-frame qp must be in 1..30", false;
  if (options.residual_modes > format::kMaxResidualModes)
    return error = "at most " + std::to_string(format::kMaxResidualModes) + " residual modes", false;
  if (std::abs(options.anchor_step_log2 - options.mode_coefficient_step_log2) > format::kMaxCoefficientStepShift ||
      options.mode_value_step_log2 < 1 || options.mode_value_step_log2 > format::kMaxModeStepLog2)
    return error = "residual mode steps out of range", false;
  return true;
}

// Reads frames from the source, checks them, and reports progress. Threads read their frames
// themselves (parsing them is a good part of the work); progress is reported one call at a time.
class FrameReader {
 public:
  FrameReader(const FrameSource& source, uint32_t vertex_count, const ProgressCallback& progress)
      : source_(source), vertex_count_(vertex_count), progress_(progress) {}

  bool read(uint32_t index, std::vector<double>& frame, std::string& error) const {
    if (!source_(index, frame, error)) return false;
    if (frame.size() != size_t(vertex_count_) * 3)
      return error = "frame " + std::to_string(index) + " has " + std::to_string(frame.size() / 3) +
                     " vertices, not " + std::to_string(vertex_count_),
             false;
    for (double v : frame)
      if (!std::isfinite(v))
        return error = "frame " + std::to_string(index) + " has a coordinate that is not finite", false;
    return true;
  }
  void finished(uint32_t frames) {
    std::lock_guard<std::mutex> lock(mutex_);
    frames_done_ += frames;
    if (progress_) progress_(frames_done_);
  }

 private:
  const FrameSource& source_;
  uint32_t vertex_count_;
  const ProgressCallback& progress_;
  std::mutex mutex_;
  uint32_t frames_done_ = 0;
};

// The first frame of each GOP, and frame_count last. A GOP starts at frame 0, at every cut, and
// every gop_length frames after either, except that a last GOP before a cut or the end that is
// shorter than half of gop_length joins the one before (a key frame and a set of residual modes
// for a handful of frames cost more than the longer GOP's extra error).
std::vector<uint32_t> gop_boundaries(uint32_t frame_count, uint32_t gop_length, const std::vector<uint32_t>& cuts) {
  std::vector<uint32_t> boundaries;
  std::vector<uint32_t> segment_ends = cuts;
  segment_ends.push_back(frame_count);
  uint32_t start = 0;
  for (uint32_t end : segment_ends) {
    const uint64_t length = end - start;
    uint64_t gop_count = (length + gop_length - 1) / gop_length;
    if (gop_count > 1 && 2 * (length - (gop_count - 1) * gop_length) < gop_length) --gop_count;
    for (uint64_t g = 0; g < gop_count; ++g) boundaries.push_back(uint32_t(start + g * gop_length));
    start = end;
  }
  boundaries.push_back(frame_count);
  return boundaries;
}

// A cut: a frame whose mean vertex displacement from the frame before is above kCutFactor times
// the sequence's median displacement, and above the first frame's mean edge length. Natural motion
// stays under 3.2 times the median on the shared sequences; joining two poses makes a jump of 8
// (crane) to 12 (the sample) times it.
constexpr double kCutFactor = 5;

double mean_edge_length(const std::vector<double>& p, const std::vector<uint32_t>& faces) {
  double sum = 0;
  for (size_t j = 0; j < faces.size(); ++j) {
    const uint32_t a = faces[j], b = faces[j - j % 3 + (j % 3 + 1) % 3];
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += (p[3 * size_t(a) + k] - p[3 * size_t(b) + k]) * (p[3 * size_t(a) + k] - p[3 * size_t(b) + k]);
    sum += std::sqrt(d2);
  }
  return faces.empty() ? 0 : sum / double(faces.size());
}

// The cuts of the input, in ascending order, from one pass over its frames (frame t - 1 and t
// read by the same thread, each thread a run of frames).
bool find_cuts(const FrameReader& reader, uint32_t frame_count, const std::vector<uint32_t>& faces,
               const std::vector<double>& first_frame, uint32_t threads, std::vector<uint32_t>& cuts,
               std::string& error) {
  cuts.clear();
  if (frame_count < 3) return true;
  std::vector<double> displacement(frame_count, 0);  // [t]: from frame t - 1
  const uint32_t thread_count = std::max<uint32_t>(1, std::min<uint32_t>(threads, frame_count - 1));
  std::vector<std::string> errors(thread_count);
  auto run = [&](uint32_t i) {
    const uint32_t first = 1 + uint32_t(uint64_t(frame_count - 1) * i / thread_count);
    const uint32_t last = 1 + uint32_t(uint64_t(frame_count - 1) * (i + 1) / thread_count);
    std::vector<double> previous, current;
    if (first == 1)
      previous = first_frame;
    else if (!reader.read(first - 1, previous, errors[i]))
      return;
    for (uint32_t t = first; t < last; ++t) {
      if (!reader.read(t, current, errors[i])) return;
      double sum = 0;
      for (size_t v = 0; v < current.size(); v += 3) {
        double d2 = 0;
        for (int k = 0; k < 3; ++k) d2 += (current[v + k] - previous[v + k]) * (current[v + k] - previous[v + k]);
        sum += std::sqrt(d2);
      }
      displacement[t] = sum / double(current.size() / 3);
      previous.swap(current);
    }
  };
  std::vector<std::thread> pool;
  for (uint32_t i = 1; i < thread_count; ++i) pool.emplace_back(run, i);
  run(0);
  for (std::thread& thread : pool) thread.join();
  for (const std::string& e : errors)
    if (!e.empty()) return error = e, false;
  std::vector<double> sorted(displacement.begin() + 1, displacement.end());
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  const double edge = mean_edge_length(first_frame, faces);
  for (uint32_t t = 1; t < frame_count; ++t)
    if (displacement[t] > kCutFactor * median && displacement[t] > edge) cuts.push_back(t);
  return true;
}

// Codes the GOPs between `boundaries`, handed out in order to `threads` threads; each one's
// result waits in its slot. A failure stops further GOPs from starting, and every GOP before it
// still finishes, so the error reported is always the earliest GOP's, as with one thread.
// Frame 0 (`first_frame`, already read and checked) and its coded key frame go to GOP 0.
bool encode_gops(const SequenceContext& context, const std::vector<uint32_t>& boundaries, FrameReader& reader,
                 std::vector<double>& first_frame, CodedKeyFrame& first_key, uint32_t threads,
                 std::vector<CodedGop>& gops, std::string& error) {
  const uint32_t gop_count = uint32_t(boundaries.size() - 1);
  gops.assign(gop_count, CodedGop{});
  std::vector<uint8_t> gop_ok(gop_count, 0);
  std::atomic<uint32_t> next_gop{0};
  std::atomic<bool> failed{false};
  auto worker = [&]() {
    for (;;) {
      if (failed.load()) return;
      const uint32_t g = next_gop.fetch_add(1);
      if (g >= gop_count) return;
      const uint32_t key = boundaries[g], end = boundaries[g + 1];
      std::vector<std::vector<double>> frames(end - key);
      bool ok = true;
      if (key == 0) frames[0] = std::move(first_frame);
      for (uint32_t t = key == 0 ? 1 : key; t < end && ok; ++t) ok = reader.read(t, frames[t - key], gops[g].error);
      ok = ok && encode_gop(context, key, frames, key == 0 ? &first_key : nullptr, gops[g]);
      gop_ok[g] = ok;
      if (!ok) {
        failed = true;
        return;
      }
      reader.finished(end - key);
    }
  };
  const uint32_t thread_count = std::max<uint32_t>(1, std::min(threads, gop_count));
  std::vector<std::thread> pool;
  for (uint32_t i = 1; i < thread_count; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& thread : pool) thread.join();
  for (uint32_t g = 0; g < gop_count; ++g)
    if (!gop_ok[g]) return error = gops[g].error.empty() ? "encoding stopped" : gops[g].error, false;
  return true;
}

}  // namespace

double default_anchor_step(const std::vector<double>& first_frame, int anchor_step_log2) {
  return std::ldexp(std::max(BoundingBox::of(first_frame).diagonal(), 1e-9), -anchor_step_log2);
}

bool encode_sequence(const EncoderOptions& options, const std::vector<uint32_t>& input_faces, uint32_t vertex_count,
                     uint32_t frame_count, const FrameSource& source, std::vector<uint8_t>& out, PartSizes& sizes,
                     std::string& error, const ProgressCallback& progress, std::vector<FrameRecord>* frame_records,
                     std::vector<GopRecord>* gop_records) {
  if (gop_records) gop_records->clear();
  SequenceWriter writer(sizes, frame_records);
  const uint32_t face_count = uint32_t(input_faces.size() / 3);
  if (frame_count == 0 || vertex_count == 0 || face_count == 0) return error = "nothing to encode", false;
  if (!check_options(options, error)) return false;
  FrameReader reader(source, vertex_count, progress);
  std::vector<double> first_frame;
  if (!reader.read(0, first_frame, error)) return false;

  format::SequenceHeader header;
  header.vertex_count = vertex_count;
  header.face_count = face_count;
  header.frame_count = frame_count;
  header.frames_per_second = options.frames_per_second;
  header.gop_length = options.gop_length;
  header.max_clusters = most_clusters(options);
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
  // CONK's payload now: GOP 0 takes the coded key frame.
  const std::vector<uint8_t> connectivity = faces_from_key_frame
                                                ? format::serialize_key_frame_connectivity(first_key.point_vertices)
                                                : format::serialize_connectivity(faces);

  // A target fits residual modes whatever residual_modes says.
  const bool modes_possible = options.residual_modes > 0 || options.target.measure != EncoderTarget::Measure::kNone;
  const LowerNeighbours lower_neighbours =
      modes_possible ? LowerNeighbours::of(faces, vertex_count) : LowerNeighbours{};
  const SequenceContext context{options,    faces,  input_faces, vertex_count, face_count, header.anchor_step,
                                lower_neighbours, gop_records != nullptr};
  std::vector<uint32_t> cuts;
  if (options.key_frames_at_cuts &&
      !find_cuts(reader, frame_count, input_faces, first_frame, options.threads, cuts, error))
    return false;
  std::vector<CodedGop> gops;
  if (!encode_gops(context, gop_boundaries(frame_count, options.gop_length, cuts), reader, first_frame, first_key,
                   options.threads, gops, error))
    return false;

  writer.begin(header, faces_from_key_frame ? format::kKeyFrameConnectivityChunk : format::kConnectivityChunk,
               connectivity);
  for (CodedGop& gop : gops) {
    GopRecord record = std::move(gop.record);  // bytes and errors still to come
    if (gop.errors) record.errors = gop.errors->summary();
    record.bytes = writer.add_gop(gop);
    if (gop_records) gop_records->push_back(std::move(record));
  }
  out = writer.finish(frame_count);
  return true;
}

}  // namespace ltmc
