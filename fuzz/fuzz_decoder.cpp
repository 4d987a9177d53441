// Fuzz target: the whole SequenceDecoder, fed the way a pipe or a socket would feed it.
// Input: 8 bytes seeding the piece sizes (fewer if the input is shorter; then the stream is
// empty), then the .ltmc stream. Every read of the source returns a pseudo-random 1..4096 bytes
// (never more than asked or left), so chunks arrive split at arbitrary points. The stream runs as
// it is and, if that changes it, once more with every chunk's CRC recomputed (chunk_crc_repair.h),
// so that mutated payloads get past the CRC check.
// Checks (pull mode): errors come with a message and a kind, frames have 3 finite floats per vertex,
// kEnd comes after exactly frame_count frames, and the decoder stays finished or failed. Then the
// same stream in push mode, pushed in pseudo-random pieces (the seed's top bit set: the first
// next_frame() comes before the first push()), must give bit-identical frames and the same outcome; and when the stream decodes to its end, seek() to a frame chosen by the seed must
// give that frame bit-identically; and a list of the segments (list_segments, first_topology_change,
// from a seek index or a walk that the input may make lie) must be in order and leave the decoder
// where it was, its first frame that of the sequential decode.
// libFuzzer builds mutate the stream as chunks and zstd blocks (structure_mutator.h).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "bitstream/byte_source.h"
#include "codec/decoder/sequence_decoder.h"
#include "codec/encoder/splitmix64.h"
#include "format/decode_error.h"
#include "format/sequence_header.h"
#include "fuzz/chunk_crc_repair.h"
#ifdef LTMC_FUZZ_STRUCTURE_MUTATOR
#include "fuzz/structure_mutator.h"
#endif

namespace {

using namespace ltmc;
using Status = SequenceDecoder::Status;

constexpr size_t kSeedBytes = 8;  // before the stream: the piece sizes, push order and seek frame

void check(bool condition) {
  if (!condition) __builtin_trap();
}

struct SplitMix {
  uint64_t state;
  uint64_t next() {
    return splitmix64_next(state);
  }
  size_t piece() { return 1 + size_t(next() % 4096); }
};

// A stream delivered in pieces of pseudo-random size. It cannot seek, like a pipe.
class PieceSource : public ByteSource {
 public:
  PieceSource(const uint8_t* data, size_t size, uint64_t seed) : data_(data), size_(size), random_{seed} {}

  size_t read(uint8_t* dst, size_t size) override {
    size_t left = size_ - pos_;
    if (size == 0 || left == 0) return 0;
    size_t n = std::min({size, left, random_.piece()});
    std::memcpy(dst, data_ + pos_, n);
    pos_ += n;
    return n;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  SplitMix random_;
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
  limits.max_memory_bytes = uint64_t(256) << 20;
  return limits;
}

uint64_t hash_frame(const std::vector<float>& xyz) {
  uint64_t h = 0xCBF29CE484222325ull;
  const auto* bytes = reinterpret_cast<const uint8_t*>(xyz.data());
  for (size_t i = 0; i < xyz.size() * sizeof(float); ++i) h = (h ^ bytes[i]) * 0x100000001B3ull;
  return h;
}

struct Outcome {
  std::vector<uint64_t> frames;  // hash of each frame returned
  Status status = Status::kError;
};

void check_failed(const SequenceDecoder& decoder) {
  check(!decoder.error().empty());
  check(decoder.error_kind() != format::DecodeErrorKind::kNone);
}

Outcome decode_pull(const uint8_t* data, size_t size, uint64_t seed) {
  Outcome outcome;
  PieceSource source(data, size, seed);
  SequenceDecoder decoder(source, fuzz_limits());
  std::vector<float> xyz;
  if (!decoder.open()) {
    check_failed(decoder);
    check(decoder.next_frame(xyz) == Status::kError);
    return outcome;
  }
  const format::SequenceHeader& header = decoder.header();
  check(decoder.faces().size() == size_t(header.face_count) * 3);
  for (uint32_t v : decoder.faces()) check(v < header.vertex_count);

  Status status;
  while ((status = decoder.next_frame(xyz)) == Status::kFrame) {
    outcome.frames.push_back(hash_frame(xyz));
    // An open-ended file (1.4) whose end has not been read has a count of 0: not known yet.
    check(header.frame_count == 0 || outcome.frames.size() <= header.frame_count);
    check(decoder.frames_decoded() == outcome.frames.size());
    check(xyz.size() == size_t(header.vertex_count) * 3);
    for (float v : xyz) check(std::isfinite(v));  // spec R14: a non-finite reconstruction is rejected
  }
  check(status == Status::kEnd || status == Status::kError);  // never kNeedData in pull mode
  if (status == Status::kEnd) {
    check(outcome.frames.size() == header.frame_count);
    check(decoder.error().empty());
  } else {
    check_failed(decoder);
  }
  // Once finished or failed, the decoder stays so.
  check(decoder.next_frame(xyz) == status);
  outcome.status = status;
  return outcome;
}

Outcome decode_push(const uint8_t* data, size_t size, uint64_t seed) {
  Outcome outcome;
  SequenceDecoder decoder(fuzz_limits());
  SplitMix random{~seed};
  size_t pos = 0;
  bool input_finished = false;
  // A caller may ask for a frame before pushing anything, or push first: the seed's top bit picks.
  if (!(seed >> 63) && size > 0) {
    size_t n = std::min(size, random.piece());
    decoder.push(data, n);
    pos = n;
  }
  std::vector<float> xyz;
  while (true) {
    Status status = decoder.next_frame(xyz);
    if (status == Status::kFrame) {
      outcome.frames.push_back(hash_frame(xyz));
      check(decoder.header().frame_count == 0 || outcome.frames.size() <= decoder.header().frame_count);
      continue;
    }
    if (status == Status::kNeedData) {
      check(!input_finished);  // after finish_input() the decoder must come to an end
      if (pos < size) {
        size_t n = std::min(size - pos, random.piece());
        decoder.push(data + pos, n);
        pos += n;
      } else {
        decoder.finish_input();
        input_finished = true;
      }
      continue;
    }
    if (status == Status::kEnd && pos < size) {
      // The final chunk ended a piece; what follows it must turn the end into an error.
      decoder.push(data + pos, size - pos);
      pos = size;
      decoder.finish_input();
      status = decoder.next_frame(xyz);
      check(status == Status::kError);
    }
    if (status == Status::kError) check_failed(decoder);
    outcome.status = status;
    return outcome;
  }
}

void check_seek(const uint8_t* data, size_t size, uint64_t seed, const Outcome& sequential) {
  const uint32_t frame = uint32_t((seed >> 32) % sequential.frames.size());
  MemorySource source(data, size);
  SequenceDecoder decoder(source, fuzz_limits());
  check(decoder.seek(frame));
  std::vector<float> xyz;
  check(decoder.next_frame(xyz) == Status::kFrame);
  check(decoder.frames_decoded() == frame + 1);
  check(hash_frame(xyz) == sequential.frames[frame]);  // bit-identical to a sequential decode
}

void check_segment_list(const uint8_t* data, size_t size, const Outcome& sequential) {
  MemorySource source(data, size);
  SequenceDecoder decoder(source, fuzz_limits());
  std::vector<SequenceDecoder::Segment> segments;
  if (decoder.list_segments(segments)) {
    check(!segments.empty() && segments[0].first_frame == 0);
    for (size_t i = 0; i < segments.size(); ++i) {
      check(segments[i].vertex_count > 0 && segments[i].face_count > 0);
      check(i == 0 || segments[i].first_frame > segments[i - 1].first_frame);
      check(segments[i].first_frame < decoder.header().frame_count);
    }
  } else {
    check(segments.empty());
  }
  uint32_t change = 0;
  if (decoder.first_topology_change(change)) check(change > 0 && change < decoder.header().frame_count);
  std::vector<float> xyz;
  check(decoder.next_frame(xyz) == Status::kFrame);
  check(hash_frame(xyz) == sequential.frames[0]);
}

void decode_all(const uint8_t* data, size_t size, uint64_t seed) {
  const Outcome pull = decode_pull(data, size, seed);
  const Outcome push = decode_push(data, size, seed);
  check(push.status == pull.status);
  check(push.frames == pull.frames);
  if (pull.status == Status::kEnd && !pull.frames.empty()) {
    check_seek(data, size, seed, pull);
    check_segment_list(data, size, pull);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const size_t seed_size = std::min(size, kSeedBytes);
  uint64_t seed = 0;
  for (size_t i = 0; i < seed_size; ++i) seed |= uint64_t(data[i]) << (8 * i);
  decode_all(data + seed_size, size - seed_size, seed);
  std::vector<uint8_t> repaired(data + seed_size, data + size);
  if (fuzz::repair_chunk_crcs(repaired)) decode_all(repaired.data(), repaired.size(), seed);
  return 0;
}

#ifdef LTMC_FUZZ_STRUCTURE_MUTATOR
// libFuzzer only: mutations that keep the stream's chunks and zstd blocks well formed, the seed
// bytes apart (structure_mutator.h).
extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned int seed) {
  return ltmc::fuzz::mutate_ltmc_input(data, size, max_size, seed, kSeedBytes);
}

extern "C" size_t LLVMFuzzerCustomCrossOver(const uint8_t* data1, size_t size1, const uint8_t* data2, size_t size2,
                                            uint8_t* out, size_t max_out_size, unsigned int seed) {
  return ltmc::fuzz::cross_over_ltmc_inputs(data1, size1, data2, size2, out, max_out_size, seed, kSeedBytes);
}
#endif
