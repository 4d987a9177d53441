#pragma once
// The live encoder (ltmc-enc -): frames arrive one at a time, their number unknown, and each GOP's
// chunks are sent as soon as the GOP is coded, so that a decoder at the other end of a pipe plays
// with a bounded delay. The file is open-ended (format 1.4: SEQH's frame_count is 0), and its
// FEND, after the seek index, gives the count.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "codec/encoder/search_effort.h"
#include "codec/encoder/sequence_encoder.h"

namespace ltmc {

// With realtime_fps: how one GOP kept pace (one per GOP placed, before any split).
struct GopPace {
  uint32_t first_frame = 0;
  uint32_t frames = 0;
  SearchEffort effort = SearchEffort::kFull;
  double coding_seconds = 0;  // its search and coding
  double budget_seconds = 0;  // what it may take to keep up (RealtimePace::budget_seconds)
  double lag_seconds = 0;     // from its last frame's arrival to its chunks going to the sink
  // Out later than its budget allows: the encoder fell behind the input there.
  bool late() const { return lag_seconds > budget_seconds; }
};

class LiveEncoder {
 public:
  // Takes bytes of the file in order; false (a write error) stops the encoder.
  using Sink = std::function<bool(const uint8_t* data, size_t size)>;

  // At most max_delay frames are held before the first of them go to a GOP, so a frame's chunk
  // goes to `sink` at most max_delay − 1 frames after the frame came (plus the time to code its
  // GOP). GOPs are placed as the whole-file encoder places them, every min(gop_length, max_delay)
  // frames and at cuts (options.key_frames_at_cuts, judged against the frames so far), except
  // that a short last GOP can join the one before only while that one is still held: with
  // max_delay at least 1.5 gop_length, always. Up to options.threads GOPs are coded at once while
  // the next frames arrive, and a GOP takes the threads the others leave idle for its own work
  // inside it; the bytes are the same for any number of threads. Frame 0 decides the
  // header, which is sent with it.
  //
  // With realtime_fps > 0 the encoder keeps up with frames arriving at that rate: a target's search
  // tries fewer settings while GOPs take longer than their frames' time (realtime_pace.h). That
  // effort follows the clock, so the bytes then depend on the machine and its load, not only on
  // the frames and options.
  LiveEncoder(const EncoderOptions& options, std::vector<uint32_t> faces, uint32_t vertex_count, uint32_t max_delay,
              Sink sink, double realtime_fps = 0);
  ~LiveEncoder();

  // The next frame, 3 coordinates per vertex in the faces' vertex order. False with error() if the
  // frame is unusable (wrong size, not finite) or the encoder has stopped (a GOP failed, the sink
  // failed); the frames added before a bad frame are kept, and finish() still ends the file.
  bool add_frame(std::vector<double> frame);
  // Texture coordinates (format 1.5), 2 per corner of the faces, sent once with frame 0's header:
  // only before the first frame (false with error() after it; the encoder goes on). They are
  // checked, and quantised to 2^bits − 1 steps, when frame 0 comes (a failure there stops it).
  bool set_texture_coordinates(std::vector<double> corner_uvs, int bits);
  // Codes the frames still held, waits for every GOP, and sends the seek index and FEND. The file
  // then holds every frame added (up to the first GOP that failed to code). False with error() if
  // any GOP or the sink failed, or no frame was added.
  bool finish();

  uint32_t frames_added() const;
  // What has gone to the sink so far (the coding threads add to it, so these are copies).
  uint32_t frames_sent() const;  // frames whose chunks have gone to the sink
  PartSizes sizes() const;
  // One record per GOP sent, in order (with a target, its errors are measured).
  std::vector<GopRecord> gop_records() const;
  // With realtime_fps: one record per GOP sent, in order (empty without).
  std::vector<GopPace> gop_paces() const;
  std::string error() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace ltmc
