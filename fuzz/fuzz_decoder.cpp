// Fuzz target: the whole SequenceDecoder, fed the way a pipe or a socket would feed it.
// Input: 8 bytes seeding the piece sizes (fewer if the input is shorter; then the stream is
// empty), then the .ltmc stream. Every read of the source returns a pseudo-random 1..4096 bytes
// (never more than asked or left), so chunks arrive split at arbitrary points. The stream runs as
// it is and, if that changes it, once more with every chunk's CRC recomputed (chunk_crc_repair.h),
// so that mutated payloads get past the CRC check.
// Checks: errors come with a message, frames have 3 finite floats per vertex, kEnd comes after
// exactly frame_count frames, and the decoder stays finished or failed.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "bitstream/byte_source.h"
#include "codec/decoder.h"
#include "fuzz/chunk_crc_repair.h"
#include "format/sequence_header.h"

namespace {

using namespace ltmc;

void check(bool condition) {
  if (!condition) __builtin_trap();
}

// A stream delivered in pieces whose sizes come from splitmix64.
class PieceSource : public ByteSource {
 public:
  PieceSource(const uint8_t* data, size_t size, uint64_t seed) : data_(data), size_(size), state_(seed) {}

  size_t read(uint8_t* dst, size_t size) override {
    size_t left = size_ - pos_;
    if (size == 0 || left == 0) return 0;
    size_t piece = 1 + size_t(next() % 4096);
    size_t n = std::min({size, left, piece});
    std::memcpy(dst, data_ + pos_, n);
    pos_ += n;
    return n;
  }

 private:
  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  uint64_t state_;
};

// Tight limits: a hostile header must not make the decoder allocate gigabytes.
format::DecodeLimits fuzz_limits() {
  format::DecodeLimits limits;
  limits.max_vertices = 1u << 16;
  limits.max_faces = 1u << 17;
  limits.max_frames = 1u << 16;
  limits.max_clusters = 1024;
  limits.max_anchors = 1u << 16;
  limits.max_chunk_size = 1u << 20;
  return limits;
}

void decode_all(const uint8_t* data, size_t size, uint64_t seed) {
  PieceSource source(data, size, seed);

  SequenceDecoder decoder(source, fuzz_limits());
  if (!decoder.open()) {
    check(!decoder.error().empty());
    std::vector<float> xyz;
    check(decoder.next_frame(xyz) == SequenceDecoder::Status::kError);
    return;
  }
  const format::SequenceHeader& header = decoder.header();
  check(decoder.faces().size() == size_t(header.face_count) * 3);
  for (uint32_t v : decoder.faces()) check(v < header.vertex_count);

  std::vector<float> xyz;
  uint32_t frames = 0;
  SequenceDecoder::Status status;
  while ((status = decoder.next_frame(xyz)) == SequenceDecoder::Status::kFrame) {
    ++frames;
    check(frames <= header.frame_count);
    check(decoder.frames_decoded() == frames);
    check(xyz.size() == size_t(header.vertex_count) * 3);
    for (float v : xyz) check(std::isfinite(v));  // spec R14: a non-finite reconstruction is rejected
  }
  if (status == SequenceDecoder::Status::kEnd) {
    check(frames == header.frame_count);
    check(decoder.error().empty());
  } else {
    check(!decoder.error().empty());
  }
  // Once finished or failed, the decoder stays so.
  check(decoder.next_frame(xyz) == status);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const size_t seed_size = std::min<size_t>(size, 8);
  uint64_t seed = 0;
  for (size_t i = 0; i < seed_size; ++i) seed |= uint64_t(data[i]) << (8 * i);
  decode_all(data + seed_size, size - seed_size, seed);
  std::vector<uint8_t> repaired(data + seed_size, data + size);
  if (fuzz::repair_chunk_crcs(repaired)) decode_all(repaired.data(), repaired.size(), seed);
  return 0;
}
