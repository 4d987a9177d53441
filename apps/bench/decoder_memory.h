#pragma once
// Decoder peak memory, measured in a process that does nothing but decode.
//
// A forked child's ru_maxrss starts from its parent's resident set (Linux copies the counters at
// fork and keeps the high-water mark across exec), so a child of the bench, which holds every
// frame, would report the bench's memory. The probe therefore forks a helper at start-up, while
// the bench is still small; each measurement forks a child of that helper, which reads the coded
// bytes from a pipe, decodes them and exits, and the helper reports the child's wait4 ru_maxrss.
#include <sys/types.h>

#include <cstdint>
#include <vector>

namespace ltmc::bench {

// Decodes `coded` completely and keeps nothing; false if the bytes do not decode.
using DecodeOnly = bool (*)(const std::vector<uint8_t>& coded);

class DecoderMemoryProbe {
 public:
  // Forks the helper now: create the probe before loading any frames. The decoders are chosen
  // by their index in this list.
  explicit DecoderMemoryProbe(std::vector<DecodeOnly> decoders);
  ~DecoderMemoryProbe();
  DecoderMemoryProbe(const DecoderMemoryProbe&) = delete;
  DecoderMemoryProbe& operator=(const DecoderMemoryProbe&) = delete;

  // Peak resident set in KiB of a child that ran decoders[decoder] on `coded` (index -1: a child
  // that only receives the bytes, the floor every measurement includes). Throws
  // std::runtime_error if the child fails or the helper is gone.
  long peak_kib(int decoder, const std::vector<uint8_t>& coded);

 private:
  void serve(int request_fd, int reply_fd);
  std::vector<DecodeOnly> decoders_;
  pid_t helper_ = -1;
  int request_fd_ = -1, reply_fd_ = -1;
};

}  // namespace ltmc::bench
