#include "codec/encoder/sequence_encoder.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "codec/encoder/bounding_box.h"
#include "codec/encoder/encoder_memory.h"
#include "codec/encoder/gop_encoder.h"
#include "codec/encoder/gop_placement.h"
#include "codec/encoder/parallel_for.h"
#include "codec/encoder/sequence_start.h"
#include "codec/encoder/sequence_writer.h"
#include "codec/encoder/texture_coordinate_coding.h"
#include "format/connectivity_chunk.h"
#include "format/container.h"

namespace ltmc {
namespace {

// Reads frames from the source, checks them, and reports progress. Threads read their frames
// themselves (parsing them is a good part of the work); progress is reported one call at a time.
class FrameReader {
 public:
  FrameReader(const FrameSource& source, uint32_t vertex_count, const ProgressCallback& progress)
      : source_(source), vertex_count_(vertex_count), progress_(progress) {}

  bool read(uint32_t index, std::vector<double>& frame, std::string& error) const {
    return source_(index, frame, error) && check_frame(index, frame, vertex_count_, error);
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
      displacement[t] = mean_displacement(previous, current);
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
  // Frame 1 has no displacement before it to tell a jump from fast motion (against 0, the fast start
  // of a piece cut out with --frames was taken for a jump): it is measured against frame 2's, which
  // a jump at frame 1 stands as far above.
  for (uint32_t t = 1; t + 1 < frame_count; ++t)
    if (is_cut(displacement[t], displacement[t == 1 ? 2 : t - 1], displacement[t + 1], median, edge)) cuts.push_back(t);
  return true;
}

// Codes the GOPs between `boundaries`, handed out in order to `threads` threads; each one's
// result waits in its slot. A failure stops further GOPs from starting, and every GOP before it
// still finishes, so the error reported is always the earliest GOP's, as with one thread.
// Frame 0 (`first_frame`, already read and checked) and its coded key frame go to GOP 0.
// The threads not coding a GOP of their own are shared out inside the GOPs (SequenceContext::
// threads): a GOP starting takes its share of the GOPs still to start, out of what the GOPs
// being coded leave free, so that one GOP alone gets them all and no more than `threads` run.
// At most `most_at_once` GOPs are coded at once (the memory limit's), each with its share of
// the threads.
bool encode_gops(const SequenceContext& context, const std::vector<uint32_t>& boundaries, FrameReader& reader,
                 std::vector<double>& first_frame, CodedKeyFrame& first_key, uint32_t threads, uint32_t most_at_once,
                 std::vector<std::vector<CodedGop>>& gops, std::string& error) {
  const uint32_t gop_count = uint32_t(boundaries.size() - 1);
  gops.assign(gop_count, {});  // a GOP missing a quality target may come back as several
  std::vector<std::string> errors(gop_count);
  std::vector<uint8_t> gop_ok(gop_count, 0);
  threads = std::max<uint32_t>(1, threads);
  const uint32_t thread_count = std::min({threads, gop_count, std::max<uint32_t>(1, most_at_once)});
  std::mutex budget_mutex;
  uint32_t next_gop = 0, threads_in_use = 0;
  bool failed = false;
  auto worker = [&]() {
    for (;;) {
      uint32_t g, gop_threads;
      {
        std::lock_guard<std::mutex> lock(budget_mutex);
        if (failed || next_gop >= gop_count) return;
        g = next_gop++;
        const uint32_t fair = threads_per_task(threads, std::min(thread_count, gop_count - g));
        gop_threads = std::max<uint32_t>(1, std::min(fair, threads - std::min(threads, threads_in_use)));
        threads_in_use += gop_threads;
      }
      const uint32_t key = boundaries[g], end = boundaries[g + 1];
      GopFrames frames(end - key);
      if (key == 0) frames[0] = HeldFrame(std::move(first_frame));
      // The GOP's frames read on its threads; the earliest frame's failure is the one reported.
      std::vector<std::string> read_errors(end - key);
      std::vector<uint8_t> read_ok(end - key, 1);
      parallel_for(end - key, gop_threads, [&](size_t m) {
        if (key + m == 0) return;
        std::vector<double> frame;
        read_ok[m] = reader.read(key + uint32_t(m), frame, read_errors[m]);
        if (read_ok[m]) frames[m] = HeldFrame(std::move(frame));
      });
      bool ok = true;
      for (size_t m = 0; m < read_ok.size() && ok; ++m)
        if (!read_ok[m]) errors[g] = std::move(read_errors[m]), ok = false;
      if (ok && !encode_gop_pieces(context.with_threads(gop_threads), key, frames, key == 0 ? &first_key : nullptr,
                                   gops[g])) {
        errors[g] = gops[g].back().error;
        ok = false;
      }
      gop_ok[g] = ok;
      {
        std::lock_guard<std::mutex> lock(budget_mutex);
        threads_in_use -= gop_threads;
        if (!ok) failed = true;
      }
      if (!ok) return;
      reader.finished(end - key);
    }
  };
  std::vector<std::thread> pool;
  for (uint32_t i = 1; i < thread_count; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& thread : pool) thread.join();
  for (uint32_t g = 0; g < gop_count; ++g)
    if (!gop_ok[g]) return error = errors[g].empty() ? "encoding stopped" : errors[g], false;
  return true;
}

}  // namespace

double default_anchor_step(const std::vector<double>& first_frame, int anchor_step_log2) {
  return std::ldexp(std::max(BoundingBox::of(first_frame).diagonal(), 1e-9), -anchor_step_log2);
}

bool encode_sequence(const EncoderOptions& asked, const std::vector<uint32_t>& input_faces, uint32_t vertex_count,
                     uint32_t frame_count, const FrameSource& source, std::vector<uint8_t>& out, PartSizes& sizes,
                     std::string& error, const ProgressCallback& progress, std::vector<FrameRecord>* frame_records,
                     std::vector<GopRecord>* gop_records) {
  if (gop_records) gop_records->clear();
  SequenceWriter writer(sizes, frame_records);
  const uint32_t face_count = uint32_t(input_faces.size() / 3);
  if (frame_count == 0 || vertex_count == 0 || face_count == 0) return error = "nothing to encode", false;
  if (!check_options(asked, error) ||
      !memory_limit_allows_any_gop(asked, vertex_count, face_count, frame_count, gop_records != nullptr, error))
    return false;
  FrameReader reader(source, vertex_count, progress);
  std::vector<double> first_frame;
  if (!reader.read(0, first_frame, error)) return false;
  std::vector<uint32_t> cuts;
  if (asked.key_frames_at_cuts && !find_cuts(reader, frame_count, input_faces, first_frame, asked.threads, cuts, error))
    return false;
  // Within the memory limit, from the GOPs the cuts give, before any is coded.
  EncoderOptions options = asked;
  uint32_t gops_at_once = std::max<uint32_t>(1, options.threads);
  if (!fit_memory_limit(options, vertex_count, face_count, frame_count, cuts, gop_records != nullptr,
                        HeldFrame(first_frame).narrow(), gops_at_once, error))
    return false;

  SequenceStart start;
  if (!start_sequence(options, input_faces, vertex_count, frame_count, first_frame, start, error)) return false;
  const SequenceContext context{options,
                                start.faces,
                                input_faces,
                                vertex_count,
                                face_count,
                                start.header.anchor_step,
                                start.coefficient_order,
                                gop_records != nullptr,
                                /*connectivity_from_chosen_key=*/true};
  std::vector<uint8_t> texture_coordinates;  // TEXC's payload, empty without them
  if (options.texture_coordinates && !options.texture_coordinates->empty()) {
    format::TextureCoordinatesChunk chunk;
    if (!code_texture_coordinates(input_faces, *options.texture_coordinates, start.faces,
                                  options.texture_coordinate_bits, chunk, error))
      return false;
    texture_coordinates = format::serialize(chunk, start.faces);
  }
  std::vector<std::vector<CodedGop>> gops;
  if (!encode_gops(context, gop_boundaries(frame_count, options.gop_length, cuts), reader, first_frame, start.first_key,
                   options.threads, gops_at_once, gops, error))
    return false;
  // GOP 0 may have chosen its key frame at another qp (a target's search), with the same faces
  // but, where the map does not tell them, other points to list: CONK is the chosen key frame's.
  if (start.connectivity_type == format::kKeyFrameConnectivityChunk)
    start.connectivity = format::serialize_key_frame_connectivity(gops[0].front().key_point_vertices);

  writer.begin(start.header, start.connectivity_type, start.connectivity, texture_coordinates);
  for (std::vector<CodedGop>& pieces : gops)
    for (CodedGop& gop : pieces) {
      GopRecord record = writer.add_gop(gop);
      if (gop_records) gop_records->push_back(std::move(record));
    }
  out = writer.finish(frame_count);
  return true;
}

}  // namespace ltmc
