#pragma once
// Frames as raw float32 little-endian x y z per vertex, back to back (what ltmc-dec --stream
// writes, and what ltmc-enc - reads from a live producer).
#include <cstdint>
#include <cstdio>
#include <vector>

namespace ltmc::app {

class RawFrameReader {
 public:
  enum class Result { kFrame, kEnd, kPartial, kError };
  RawFrameReader(std::FILE* file, uint32_t vertex_count) : file_(file), buffer_(size_t(vertex_count) * 12) {}
  // Blocks until a whole frame has arrived (kFrame). kEnd: the input ended after the last whole
  // frame; kPartial: it ended inside a frame, after partial_bytes() of frame_bytes(); kError: a
  // read error.
  Result next(std::vector<double>& xyz);
  size_t partial_bytes() const { return partial_; }
  size_t frame_bytes() const { return buffer_.size(); }

 private:
  std::FILE* file_;
  std::vector<uint8_t> buffer_;
  size_t partial_ = 0;
};

}  // namespace ltmc::app
