#include "codec/encoder/live_encoder.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "codec/encoder/gop_encoder.h"
#include "codec/encoder/gop_placement.h"
#include "codec/encoder/realtime_pace.h"
#include "codec/encoder/sequence_start.h"
#include "codec/encoder/sequence_writer.h"
#include "codec/encoder/texture_coordinate_coding.h"

namespace ltmc {

using Clock = std::chrono::steady_clock;

struct LiveEncoder::State {
  State(const EncoderOptions& o, std::vector<uint32_t> f, uint32_t v, uint32_t max_delay, Sink s, double realtime_fps)
      : options(o),
        input_faces(std::move(f)),
        vertex_count(v),
        hold_limit(std::max<uint32_t>(1, max_delay)),
        gop_limit(std::max<uint32_t>(1, std::min(o.gop_length, max_delay))),
        sink(std::move(s)),
        writer(sizes, nullptr) {
    if (realtime_fps > 0) pace.emplace(realtime_fps, std::max<uint32_t>(1, o.threads));
  }

  const EncoderOptions options;
  const std::vector<uint32_t> input_faces;
  const uint32_t vertex_count;
  const uint32_t hold_limit;  // max_delay: the most frames held before some must be coded
  const uint32_t gop_limit;   // the GOP spacing: gop_length, or max_delay if that is shorter
  const Sink sink;

  // Texture coordinates (set_texture_coordinates), coded with frame 0's header.
  std::vector<double> texture_coordinates;
  int texture_coordinate_bits = 12;

  // Decided by frame 0.
  SequenceStart start;
  std::optional<SequenceContext> context;  // refers to options, start and input_faces
  double mean_edge = 0;                    // frame 0's, for the cuts
  RunningMedian displacements;             // of every frame so far from the one before
  std::vector<double> previous;            // the last frame added
  double previous_displacement = 0;        // its displacement from the one before it (0 for frame 0)
  bool previous_jumped = false;            // it is a jump (is_jump): a cut if the next frame moves less

  // The frames held, not yet given to a GOP (main thread only): held[0] is frame held_key.
  uint32_t held_key = 0;
  GopFrames held;
  uint32_t frames_added = 0;
  bool stopped = false;  // add_frame refuses frames
  std::vector<Clock::time_point> arrivals;  // with a pace: when each frame was added

  // Shared with the coding threads, under `mutex`.
  struct Job {
    uint32_t gop;  // its place in the file
    uint32_t key;
    GopFrames frames;
    Clock::time_point last_arrival;  // with a pace: when its last frame was added
  };
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<Job> queue;
  // Coded GOPs waiting for the ones before them (a GOP missing a quality target may be split in
  // pieces; a failed one keeps its error in its last).
  std::map<uint32_t, std::vector<CodedGop>> coded;
  std::map<uint32_t, bool> coded_ok;
  uint32_t gops_submitted = 0, gops_sent = 0;
  uint32_t threads_in_use = 0;  // by the GOPs being coded, out of options.threads
  bool finishing = false;
  bool failed = false;       // a GOP or the sink failed: nothing more is sent
  bool sink_failed = false;
  std::string error;
  PartSizes sizes;
  SequenceWriter writer;
  std::vector<GopRecord> records;
  // With realtime_fps: the search effort's controller, the coded GOPs' paces waiting to be sent
  // (their lag not yet known) and with the time their last frame came, and the paces of those sent.
  std::optional<RealtimePace> pace;
  std::map<uint32_t, std::pair<GopPace, Clock::time_point>> pending_paces;
  std::vector<GopPace> paces;
  uint32_t frames_sent = 0;
  std::vector<std::thread> workers;

  // The first failure's message. Both the caller's thread and the coding threads fail, so it has
  // a lock of its own (fail is also called under `mutex`).
  mutable std::mutex error_mutex;
  bool fail(const std::string& message) {
    std::lock_guard<std::mutex> lock(error_mutex);
    if (error.empty()) error = message;
    return false;
  }
  std::string first_error() const {
    std::lock_guard<std::mutex> lock(error_mutex);
    return error;
  }
  bool send_written() {  // under mutex
    const std::vector<uint8_t> bytes = writer.take_written();
    if (bytes.empty() || sink(bytes.data(), bytes.size())) return true;
    failed = sink_failed = true;
    return fail("the output failed (a write error)");
  }
  void send_ready();  // under mutex
  void work();
  bool begin(const std::vector<double>& first_frame);
  bool submit(uint32_t frames);
  bool submit_held();
};

// Sends the coded GOPs that are next in the file, in order. A GOP that failed ends the file's
// frames there: later ones cannot follow it, since frame indices must run on without a gap.
void LiveEncoder::State::send_ready() {
  while (!failed) {
    auto next = coded.find(gops_sent);
    if (next == coded.end()) return;
    std::vector<CodedGop>& pieces = next->second;
    if (!coded_ok[gops_sent]) {
      failed = true;
      const std::string message = pieces.empty() ? std::string() : pieces.back().error;
      fail(message.empty() ? "the GOP after frame " + std::to_string(frames_sent) + " could not be coded" : message);
      return;
    }
    uint32_t frames = 0;
    for (CodedGop& gop : pieces) {
      frames += uint32_t(gop.intermediate_records.size() + 1);
      records.push_back(writer.add_gop(gop));
    }
    coded.erase(next);
    coded_ok.erase(gops_sent);
    const auto pending = pending_paces.find(gops_sent);
    ++gops_sent;
    if (!send_written()) return;
    frames_sent += frames;
    if (pending != pending_paces.end()) {
      GopPace gop_pace = pending->second.first;
      gop_pace.lag_seconds = std::chrono::duration<double>(Clock::now() - pending->second.second).count();
      paces.push_back(gop_pace);
      pending_paces.erase(pending);
    }
  }
}

void LiveEncoder::State::work() {
  std::unique_lock<std::mutex> lock(mutex);
  for (;;) {
    changed.wait(lock, [&] { return !queue.empty() || finishing; });
    if (queue.empty()) return;
    Job job = std::move(queue.front());
    queue.pop_front();
    std::vector<CodedGop> pieces;
    bool ok = false;
    if (!failed) {  // after a failure, GOPs still queued are dropped uncoded
      // The threads no other GOP is using, for this one's work inside it (a GOP coded alone, as
      // the first is, takes them all); the bytes do not depend on them.
      const uint32_t threads = std::max<uint32_t>(1, options.threads);
      const uint32_t gop_threads = std::max<uint32_t>(1, threads - std::min(threads, threads_in_use));
      threads_in_use += gop_threads;
      const SearchPlan plan = pace ? pace->next_plan() : SearchPlan{};
      const Clock::time_point began = Clock::now();
      lock.unlock();
      ok = encode_gop_pieces(context->with_threads(gop_threads), job.key, job.frames,
                             job.key == 0 ? &start.first_key : nullptr, pieces, plan);
      lock.lock();
      threads_in_use -= gop_threads;
      if (pace && ok) {
        const uint32_t frames = uint32_t(job.frames.size());
        const double seconds = std::chrono::duration<double>(Clock::now() - began).count();
        pace->record(frames, seconds * gop_threads, plan.effort, pieces.back().target_choice);
        const GopPace gop_pace{job.key, frames, plan.effort, seconds, pace->budget_seconds(frames), 0};
        pending_paces.emplace(job.gop, std::make_pair(gop_pace, job.last_arrival));
      }
    }
    coded.emplace(job.gop, std::move(pieces));
    coded_ok[job.gop] = ok;
    send_ready();
    changed.notify_all();
  }
}

bool LiveEncoder::State::begin(const std::vector<double>& first_frame) {
  std::string message;
  if (!start_sequence(options, input_faces, vertex_count, 0, first_frame, start, message)) return fail(message);
  start.header.gop_length = gop_limit;
  context.emplace(SequenceContext{options, start.faces, input_faces, vertex_count, start.header.face_count,
                                  start.header.anchor_step, start.coefficient_order,
                                  options.target.measure != EncoderTarget::Measure::kNone});
  mean_edge = mean_edge_length(first_frame, input_faces);
  std::vector<uint8_t> texture_payload;
  if (!texture_coordinates.empty()) {
    format::TextureCoordinatesChunk chunk;
    if (!code_texture_coordinates(input_faces, texture_coordinates, start.faces, texture_coordinate_bits, chunk,
                                  message))
      return fail(message);
    texture_payload = format::serialize(chunk, start.faces);
  }
  std::lock_guard<std::mutex> lock(mutex);
  // The header leaves now, before GOP 0 is coded.
  writer.begin(start.header, start.connectivity_type, start.connectivity, texture_payload);
  if (!send_written()) return false;
  const uint32_t threads = std::max<uint32_t>(1, options.threads);
  for (uint32_t i = 0; i < threads; ++i) workers.emplace_back([this] { work(); });
  return true;
}

// Hands the first `frames` held frames to the coding threads as the next GOP. Waits while two GOPs
// per thread are queued, being coded or coded and waiting for an earlier one, so that the frames
// in memory stay bounded (the producer then waits on its pipe).
bool LiveEncoder::State::submit(uint32_t frames) {
  std::unique_lock<std::mutex> lock(mutex);
  changed.wait(lock, [&] { return gops_submitted - gops_sent < 2 * workers.size() || failed; });
  if (failed) return false;
  GopFrames gop(std::make_move_iterator(held.begin()), std::make_move_iterator(held.begin() + frames));
  held.erase(held.begin(), held.begin() + frames);
  const Clock::time_point last_arrival = pace ? arrivals[held_key + frames - 1] : Clock::time_point{};
  queue.push_back(Job{gops_submitted++, held_key, std::move(gop), last_arrival});
  held_key += frames;
  changed.notify_all();
  return true;
}

// Every frame held, as the whole-file encoder would place GOPs over them (at a cut or the end): a
// short last GOP joins the one before if that one is still held.
bool LiveEncoder::State::submit_held() {
  const std::vector<uint32_t> boundaries = gop_boundaries(uint32_t(held.size()), gop_limit, {});
  for (size_t g = 0; g + 1 < boundaries.size(); ++g)
    if (!submit(boundaries[g + 1] - boundaries[g])) return false;
  return true;
}

LiveEncoder::LiveEncoder(const EncoderOptions& options, std::vector<uint32_t> faces, uint32_t vertex_count,
                         uint32_t max_delay, Sink sink, double realtime_fps)
    : state_(std::make_unique<State>(options, std::move(faces), vertex_count, max_delay, std::move(sink),
                                     realtime_fps)) {
  State& s = *state_;
  std::string message;
  if (!(realtime_fps >= 0 && realtime_fps <= 1e6)) s.fail("the realtime frame rate must be in 0 to 1e6");
  if (vertex_count == 0 || s.input_faces.size() < 3) s.fail("nothing to encode: no vertices or no faces");
  if (!check_options(options, message)) s.fail(message);
  if (max_delay == 0) s.fail("the delay must allow at least one frame");
  s.stopped = !s.error.empty();
}

LiveEncoder::~LiveEncoder() {
  State& s = *state_;
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    s.finishing = true;
    s.failed = true;  // an encoder dropped without finish(): stop at once
  }
  s.changed.notify_all();
  for (std::thread& worker : s.workers) worker.join();
}

bool LiveEncoder::set_texture_coordinates(std::vector<double> corner_uvs, int bits) {
  State& s = *state_;
  if (s.frames_added > 0) {
    std::lock_guard<std::mutex> lock(s.error_mutex);
    s.error = "texture coordinates must come before the first frame";
    return false;
  }
  s.texture_coordinates = std::move(corner_uvs);
  s.texture_coordinate_bits = bits;
  return true;
}

bool LiveEncoder::add_frame(std::vector<double> frame) {
  State& s = *state_;
  if (s.stopped) return s.fail("the encoder has stopped");
  if (s.pace) s.arrivals.push_back(Clock::now());
  std::string message;
  const uint32_t t = s.frames_added;
  if (!check_frame(t, frame, s.vertex_count, message)) {
    s.stopped = true;
    return s.fail(message);
  }
  if (t == 0) {
    if (!s.begin(frame)) return s.stopped = true, false;
  } else {
    const double displacement = mean_displacement(s.previous, frame);
    s.displacements.add(displacement);
    // The frame before, a jump, is a cut if this one moves less (is_cut): it ends the GOP gathered
    // before it, and the spacing starts again from it, the last frame held.
    const bool cut = s.previous_jumped && s.previous_displacement > kCutJump * displacement;
    if (s.options.key_frames_at_cuts && cut) {
      HeldFrame cut_frame = std::move(s.held.back());
      s.held.pop_back();
      if (!s.submit_held()) return s.stopped = true, false;
      s.held.push_back(std::move(cut_frame));
    }
    s.previous_jumped = is_jump(displacement, s.previous_displacement, s.displacements.median(), s.mean_edge);
    s.previous_displacement = displacement;
  }
  s.previous = frame;
  s.held.push_back(HeldFrame(std::move(frame)));
  ++s.frames_added;
  // Held frames are coded as late as max_delay allows: with max_delay at least 1.5 gop_length, a
  // short last GOP can still join the one before, as in a whole-file encode.
  if (s.held.size() == s.hold_limit && !s.submit(s.gop_limit)) return s.stopped = true, false;
  std::lock_guard<std::mutex> lock(s.mutex);
  if (s.failed) {
    s.stopped = true;
    return false;
  }
  return true;
}

bool LiveEncoder::finish() {
  State& s = *state_;
  if (s.frames_added == 0) return s.fail(s.error.empty() ? "no frames to encode" : s.error);
  s.stopped = true;
  s.submit_held();
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    s.finishing = true;
  }
  s.changed.notify_all();
  for (std::thread& worker : s.workers) worker.join();
  s.workers.clear();
  std::lock_guard<std::mutex> lock(s.mutex);
  if (s.sink_failed) return false;
  if (s.frames_sent == 0) return s.fail(s.error.empty() ? "no GOP could be coded" : s.error);
  // The seek index and FEND end the file after the GOPs sent, even when a later one failed.
  const std::vector<uint8_t> end = s.writer.finish(s.frames_sent);
  if (!s.sink(end.data(), end.size())) return s.fail("the output failed (a write error)");
  return !s.failed;
}

uint32_t LiveEncoder::frames_added() const { return state_->frames_added; }
uint32_t LiveEncoder::frames_sent() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->frames_sent;
}
PartSizes LiveEncoder::sizes() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->sizes;
}
std::vector<GopRecord> LiveEncoder::gop_records() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->records;
}
std::vector<GopPace> LiveEncoder::gop_paces() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->paces;
}
std::string LiveEncoder::error() const { return state_->first_error(); }

}  // namespace ltmc
