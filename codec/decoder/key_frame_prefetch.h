#pragma once
// A decoder with a second thread prepares the next GOP's start while the current GOP plays: the
// next key frame's Draco decode, its reconstruction system and the system's factorisation, which
// is what makes a GOP's first intermediate frame wait (seconds at 677 k vertices); and, from the
// chunks after the KEYF, the GOP's residual modes (RMOD) and its first labelling's grouping. The
// preparation runs the same functions on the same bytes as the decoder would, so the frames are
// the same bits with or without it. It is only ever a shortcut: anything that fails in it is left
// for the decoder to do again in its own order, which then reports the failure as it always does.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "codec/common/reconstruction.h"
#include "codec/decoder/gop_decoder.h"
#include "codec/decoder/shared_vertex_order.h"
#include "format/decode_error.h"
#include "format/key_frame_chunk.h"
#include "format/sequence_header.h"

namespace ltmc {

// What a KEYF gives a GOP's start, beyond what its own parse gives: everything that takes time.
struct PreparedKeyFrame {
  std::vector<uint32_t> vertex_map;   // in force after the key frame
  std::vector<double> key_positions;  // 3 per vertex, the input's order
  ReconstructionSystem system;        // built on them and factored; grouped by the first labels if read
  // The RMOD after the KEYF, if it was read and its modes formed: for the decoder to take at that
  // chunk, if it is the same bytes.
  std::unique_ptr<PreparedModes> modes;
  uint64_t modes_offset = 0;
  std::vector<uint8_t> modes_payload;
  uint32_t modes_frame_index = 0;  // the RMOD's, which the decoder checks
};

// The chunks read ahead for one GOP's start: its KEYF, and the RMOD and first INTF or INTG after
// it where they come (an empty payload where not).
struct GopStartChunks {
  uint64_t key_offset = 0;
  std::vector<uint8_t> key_payload;
  uint64_t modes_offset = 0;
  std::vector<uint8_t> modes_payload;
  uint32_t first_frame_type = 0;  // INTF or INTG
  std::vector<uint8_t> first_frame_payload;
};

// The work itself, which the decoder also does in line when nothing was prepared: from a parsed
// KEYF (whose vertex map it takes) and the vertex map in force before it, its positions, and with
// `system` its system built and factored. False with `error` on any failure.
bool prepare_key_frame(format::KeyFrameChunk& key, const format::SequenceHeader& header,
                       const std::vector<uint32_t>& faces, std::vector<uint32_t>& vertex_map,
                       std::vector<double>& key_positions, ReconstructionSystem* system, std::string& error,
                       SharedVertexOrder* vertex_order = nullptr);

class KeyFramePrefetch {
 public:
  KeyFramePrefetch() = default;
  ~KeyFramePrefetch();  // waits for the threads still running
  KeyFramePrefetch(const KeyFramePrefetch&) = delete;
  KeyFramePrefetch& operator=(const KeyFramePrefetch&) = delete;

  // Starts preparing a GOP's start from its chunks, on a thread of its own. `faces`, and the
  // coefficient orders that `gop` has built by now (never written again), must outlive this
  // object; the header, limits and vertex map are copied, and the vertex order
  // (GopDecoder::vertex_order) is shared: computed here if no one has yet. A preparation still
  // running for another key frame (after a seek) is left to finish and its result dropped.
  void start(GopStartChunks chunks, const format::SequenceHeader& bounds, const format::DecodeLimits& limits,
             const std::vector<uint32_t>& faces, const std::vector<uint32_t>& vertex_map, const GopDecoder& gop);
  // True if a preparation was started for the KEYF at `offset` (and not taken yet).
  bool started_for(uint64_t offset) const { return current_ && current_->offset == offset; }
  // The preparation of the KEYF at `offset` with exactly this payload, once it has finished (this
  // waits for it); null if none was started for it, or it failed.
  std::unique_ptr<PreparedKeyFrame> take(uint64_t offset, const std::vector<uint8_t>& payload);
  // Waits for every preparation still running and drops them all: before the faces or the GOP
  // decoder they read change (a new segment, format 1.8).
  void drop_all();

 private:
  struct Task {
    uint64_t offset = 0;
    std::vector<uint8_t> payload;
    bool ok = false;
    std::unique_ptr<PreparedKeyFrame> result;
    std::atomic<bool> done{false};  // set by the thread as its last step
    std::thread thread;
  };
  void retire_current();
  std::unique_ptr<Task> current_;
  std::vector<std::unique_ptr<Task>> retired_;  // started for a key frame the decoder left
};

}  // namespace ltmc
