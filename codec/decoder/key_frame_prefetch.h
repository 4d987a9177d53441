#pragma once
// A decoder with a second thread prepares the next GOP's start while the current GOP plays: the
// next key frame's Draco decode, its reconstruction system and the system's factorisation, which
// is what makes a GOP's first intermediate frame wait (seconds at 677 k vertices). The preparation
// runs the same functions on the same bytes as the decoder would, so the frames are the same bits
// with or without it. It is only ever a shortcut: anything that fails in it is left for the
// decoder to do again in its own order, which then reports the failure as it always does.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "codec/common/reconstruction.h"
#include "codec/decoder/shared_vertex_order.h"
#include "format/decode_error.h"
#include "format/key_frame_chunk.h"
#include "format/sequence_header.h"

namespace ltmc {

// What a KEYF gives a GOP's start, beyond what its own parse gives: everything that takes time.
struct PreparedKeyFrame {
  std::vector<uint32_t> vertex_map;    // in force after the key frame
  std::vector<double> key_positions;   // 3 per vertex, the input's order
  ReconstructionSystem system;         // built on them and factored
};

// The work itself, which the decoder also does in line when nothing was prepared: from a parsed
// KEYF (whose vertex map it takes) and the vertex map in force before it, its positions, and with `system` its system built
// and factored. False with `error` on any failure.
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

  // Starts preparing the KEYF at byte `offset`, whose payload is `payload`, on a thread of its
  // own. `faces` must outlive this object; the header, limits and vertex map are copied, and the
  // vertex order (GopDecoder::vertex_order) is shared: computed here if no one has yet. A
  // preparation still running for another key frame (after a seek) is left to finish and its
  // result dropped.
  void start(uint64_t offset, std::vector<uint8_t> payload, const format::SequenceHeader& bounds,
             const format::DecodeLimits& limits, const std::vector<uint32_t>& faces,
             const std::vector<uint32_t>& vertex_map, std::shared_ptr<SharedVertexOrder> vertex_order);
  // True if a preparation was started for the KEYF at `offset` (and not taken yet).
  bool started_for(uint64_t offset) const { return current_ && current_->offset == offset; }
  // The preparation of the KEYF at `offset` with exactly this payload, once it has finished (this
  // waits for it); null if none was started for it, or it failed.
  std::unique_ptr<PreparedKeyFrame> take(uint64_t offset, const std::vector<uint8_t>& payload);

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
