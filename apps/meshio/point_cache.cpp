#include "point_cache.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <system_error>

#ifndef _WIN32
#include <sys/types.h>  // off_t
#endif

namespace ltmc::meshio {
namespace {

constexpr char kPc2Magic[12] = {'P', 'O', 'I', 'N', 'T', 'C', 'A', 'C', 'H', 'E', '2', '\0'};
constexpr uint64_t kPc2HeaderSize = 32;
constexpr uint64_t kMddHeaderSize = 8;
constexpr uint32_t kMaxCount = static_cast<uint32_t>(std::numeric_limits<int32_t>::max());
constexpr size_t kChunkVertices = 4096;  // vertices decoded per read while reading a frame

[[noreturn]] void fail(const std::string& path, const std::string& msg) {
  throw MeshFileError(path + ": " + msg);
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

enum class Kind { pc2, mdd, none };

Kind kind_of(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".pc2") return Kind::pc2;
  if (ext == ".mdd") return Kind::mdd;
  return Kind::none;
}

[[noreturn]] void fail_extension(const std::string& path) {
  std::string ext;
  for (char c : lower_extension(path).substr(0, 20)) {
    const auto u = static_cast<unsigned char>(c);
    ext += (u >= 0x20 && u < 0x7f) ? c : '?';
  }
  fail(path, "unknown point cache extension '" + ext + "' (expected .pc2 or .mdd)");
}

uint32_t load32(const unsigned char* b, bool big_endian) {
  if (big_endian)
    return (uint32_t(b[0]) << 24) | (uint32_t(b[1]) << 16) | (uint32_t(b[2]) << 8) | uint32_t(b[3]);
  return (uint32_t(b[3]) << 24) | (uint32_t(b[2]) << 16) | (uint32_t(b[1]) << 8) | uint32_t(b[0]);
}

float bits_to_float(uint32_t u) {
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

int32_t bits_to_int(uint32_t u) {
  return static_cast<int32_t>(u);  // two's complement (guaranteed in practice, and from C++20)
}

void store32(unsigned char* b, uint32_t v, bool big_endian) {
  for (int i = 0; i < 4; ++i) {
    const int shift = big_endian ? 8 * (3 - i) : 8 * i;
    b[i] = static_cast<unsigned char>((v >> shift) & 0xff);
  }
}

void append32(std::string& out, uint32_t v, bool big_endian) {
  unsigned char b[4];
  store32(b, v, big_endian);
  out.append(reinterpret_cast<const char*>(b), 4);
}

uint32_t float_bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

bool seek_to(std::FILE* f, uint64_t offset) {
#ifdef _WIN32
  if (offset > static_cast<uint64_t>(std::numeric_limits<long long>::max())) return false;
  return _fseeki64(f, static_cast<long long>(offset), SEEK_SET) == 0;
#else
  if (offset > static_cast<uint64_t>(std::numeric_limits<off_t>::max())) return false;
  return fseeko(f, static_cast<off_t>(offset), SEEK_SET) == 0;
#endif
}

void seek_or_fail(const std::string& path, std::FILE* f, uint64_t offset, const std::string& what) {
  errno = 0;
  if (!seek_to(f, offset))
    fail(path, "cannot seek to byte " + std::to_string(offset) + " (" + what + ")" +
                   (errno ? std::string(": ") + std::strerror(errno) : std::string()));
}

// Reads exactly n bytes at the current position; `what` names the part for the error message.
void read_exact(const std::string& path, std::FILE* f, unsigned char* dst, size_t n, const std::string& what) {
  const size_t got = std::fread(dst, 1, n, f);
  if (got == n) return;
  if (std::ferror(f)) fail(path, "read error in " + what + ": " + std::strerror(errno));
  fail(path, "file ended early in " + what + " (was it changed after it was opened?)");
}

void read_at(const std::string& path, std::FILE* f, uint64_t offset, unsigned char* dst, size_t n,
             const std::string& what) {
  seek_or_fail(path, f, offset, what);
  read_exact(path, f, dst, n, what);
}

std::string count_str(uint64_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

void PointCacheReader::Closer::operator()(std::FILE* f) const { std::fclose(f); }
void PointCacheWriter::Closer::operator()(std::FILE* f) const { std::fclose(f); }

bool is_point_cache_path(const std::string& path) { return kind_of(path) != Kind::none; }

// ---------------------------------------------------------------------------------------------
// Reading

PointCacheReader::PointCacheReader(const std::string& path) : path_(path) {
  const Kind kind = kind_of(path_);
  if (kind == Kind::none) fail_extension(path_);
  big_endian_ = kind == Kind::mdd;

  file_.reset(std::fopen(path_.c_str(), "rb"));
  if (!file_) fail(path_, std::string("cannot open: ") + std::strerror(errno));
  std::error_code ec;
  const uintmax_t fsize = std::filesystem::file_size(path_, ec);
  if (ec) fail(path_, "cannot determine the file size: " + ec.message());
  const uint64_t size = fsize;

  int32_t nverts = 0, nframes = 0;
  if (kind == Kind::pc2)
    read_pc2_header(size, nverts, nframes);
  else
    read_mdd_header(size, nverts, nframes);
  if (nverts < 0) fail(path_, "vertex count " + std::to_string(nverts) + " is negative");
  if (nframes < 0) fail(path_, "frame count " + std::to_string(nframes) + " is negative");
  if (nverts == 0) fail(path_, "the header says there are no vertices");
  if (nframes == 0) fail(path_, "the header says there are no frames");
  info_.vertex_count = static_cast<uint32_t>(nverts);
  info_.frame_count = static_cast<uint32_t>(nframes);
  if (3 * uint64_t(info_.vertex_count) > std::vector<double>().max_size())
    fail(path_, "too many vertices for this platform (" + std::to_string(info_.vertex_count) + ")");
  check_frames_fit(kind == Kind::mdd, size);
  if (kind == Kind::mdd && info_.frame_count >= 2) read_mdd_frame_rate();
}

void PointCacheReader::read_pc2_header(uint64_t size, int32_t& nverts, int32_t& nframes) {
  if (size < kPc2HeaderSize)
    fail(path_, "file is truncated: " + count_str(size, "byte", "bytes") + ", a PC2 header needs 32");
  unsigned char h[kPc2HeaderSize];
  read_at(path_, file_.get(), 0, h, sizeof h, "the PC2 header");
  if (std::memcmp(h, kPc2Magic, sizeof kPc2Magic) != 0)
    fail(path_, "not a PC2 file (it does not start with \"POINTCACHE2\")");
  const int32_t version = bits_to_int(load32(h + 12, false));
  if (version != 1) fail(path_, "unsupported PC2 version " + std::to_string(version) + " (expected 1)");
  nverts = bits_to_int(load32(h + 16, false));
  info_.start_frame = bits_to_float(load32(h + 20, false));
  info_.sampling = bits_to_float(load32(h + 24, false));
  nframes = bits_to_int(load32(h + 28, false));
  if (!std::isfinite(info_.start_frame)) fail(path_, "PC2 start frame is not finite");
  if (!std::isfinite(info_.sampling) || !(info_.sampling > 0))
    fail(path_, "PC2 sampling " + std::to_string(info_.sampling) + " is not a positive number");
  data_offset_ = kPc2HeaderSize;
}

void PointCacheReader::read_mdd_header(uint64_t size, int32_t& nverts, int32_t& nframes) {
  if (size < kMddHeaderSize)
    fail(path_, "file is truncated: " + count_str(size, "byte", "bytes") + ", an MDD header needs 8");
  unsigned char h[kMddHeaderSize];
  read_at(path_, file_.get(), 0, h, sizeof h, "the MDD header");
  nframes = bits_to_int(load32(h, true));
  nverts = bits_to_int(load32(h + 4, true));
  data_offset_ = kMddHeaderSize;
}

void PointCacheReader::check_frames_fit(bool mdd, uint64_t size) {
  const uint64_t V = info_.vertex_count, F = info_.frame_count;  // both < 2^31
  if (mdd) {
    if (4 * F > size - data_offset_)
      fail(path_, "file is truncated or its header is wrong: it claims " + count_str(F, "frame", "frames") +
                      " but has no room for their " + std::to_string(4 * F) + " bytes of frame times (file size " +
                      std::to_string(size) + ")");
    data_offset_ += 4 * F;
  }
  const uint64_t data_bytes = size - data_offset_;  // frame data after the header (and MDD frame times)

  // Count the frames the size allows; nothing here can overflow (12·V < 2^35, F < 2^31).
  const uint64_t frame_bytes = 12 * V;
  if (data_bytes % frame_bytes != 0)
    fail(path_, "file size " + std::to_string(size) + " fits no frame count: " + std::to_string(data_offset_) +
                    " header bytes + frames of " + count_str(V, "vertex", "vertices") + " (" +
                    std::to_string(frame_bytes) + " bytes each) cannot make it");
  const uint64_t held = data_bytes / frame_bytes;
  if (mdd && held == F + 1) {
    info_.had_rest_frame = true;
    data_offset_ += frame_bytes;
  } else if (held != F) {
    fail(path_, std::string(held < F ? "file is truncated or its header is wrong: " : "") + "the header says " +
                    count_str(F, "frame", "frames") + " of " + count_str(V, "vertex", "vertices") +
                    (mdd ? " (or F+1 with a rest frame)" : "") + " but the file size " + std::to_string(size) +
                    " holds " + (held < F ? "only " : "") + std::to_string(held) + " (" +
                    std::to_string(data_offset_) + " header bytes + " + std::to_string(frame_bytes) +
                    " bytes per frame)");
  }
}

// The frame times, streamed in chunks (only their first, last and order matter): evenly
// increasing ones give the frame rate.
void PointCacheReader::read_mdd_frame_rate() {
  const uint64_t F = info_.frame_count;
  std::FILE* const f = file_.get();
  std::vector<unsigned char> tb(4 * std::min<uint64_t>(F, 1 << 14));
  float first = 0, prev = 0;
  bool increasing = true;
  seek_or_fail(path_, f, kMddHeaderSize, "the MDD frame times");
  for (uint64_t i = 0; i < F && increasing;) {
    const uint64_t n = std::min<uint64_t>(F - i, tb.size() / 4);
    read_exact(path_, f, tb.data(), static_cast<size_t>(4 * n), "the MDD frame times");
    for (uint64_t k = 0; k < n; ++k, ++i) {
      const float t = bits_to_float(load32(tb.data() + 4 * k, true));
      if (!std::isfinite(t) || (i > 0 && !(t > prev))) {
        increasing = false;
        break;
      }
      if (i == 0) first = t;
      prev = t;
    }
  }
  if (increasing) {
    const double fps = static_cast<double>(F - 1) / (static_cast<double>(prev) - first);
    const auto fps_f = static_cast<float>(fps);
    if (std::isfinite(fps_f)) info_.frames_per_second = fps_f;
  }
}

std::vector<double> PointCacheReader::read_frame(uint32_t index) {
  std::vector<double> out;
  read_frame(index, out);
  return out;
}

void PointCacheReader::read_frame(uint32_t index, std::vector<double>& out) {
  if (!file_) fail(path_, "reader is not open");
  if (index >= info_.frame_count)
    fail(path_, "frame " + std::to_string(index) + " is past the " +
                    count_str(info_.frame_count, "frame", "frames") + " of the cache");
  const size_t V = info_.vertex_count;
  out.resize(3 * V);
  const uint64_t frame_offset = data_offset_ + 12 * uint64_t(V) * index;
  const std::string what = "frame " + std::to_string(index);
  buf_.resize(12 * std::min(V, kChunkVertices));
  seek_or_fail(path_, file_.get(), frame_offset, what);
  for (size_t v = 0; v < V;) {
    const size_t n = std::min(V - v, kChunkVertices);
    read_exact(path_, file_.get(), buf_.data(), 12 * n, what);
    for (size_t k = 0; k < 3 * n; ++k) {
      const float x = bits_to_float(load32(buf_.data() + 4 * k, big_endian_));
      if (!std::isfinite(x))
        fail(path_, what + ", vertex " + std::to_string(v + k / 3) + ": coordinate is not finite");
      out[3 * v + k] = x;
    }
    v += n;
  }
}

// ---------------------------------------------------------------------------------------------
// Writing

namespace {
constexpr size_t kWriteChunk = 1 << 20;
}

PointCacheWriter::PointCacheWriter(const std::string& path, uint32_t vertex_count, uint32_t frame_count,
                                   float frames_per_second)
    : path_(path), vertex_count_(vertex_count), frame_count_(frame_count) {
  const Kind kind = kind_of(path_);
  if (kind == Kind::none) fail_extension(path_);
  big_endian_ = kind == Kind::mdd;
  if (vertex_count == 0) fail(path_, "cannot write a point cache without vertices");
  if (frame_count == 0) fail(path_, "cannot write a point cache without frames");
  if (vertex_count > kMaxCount)
    fail(path_, "vertex count " + std::to_string(vertex_count) + " does not fit the format's int32");
  if (frame_count > kMaxCount)
    fail(path_, "frame count " + std::to_string(frame_count) + " does not fit the format's int32");
  if (kind == Kind::mdd && (!std::isfinite(frames_per_second) || !(frames_per_second > 0)))
    fail(path_, "frames per second " + std::to_string(frames_per_second) +
                    " is not a positive number (needed for MDD frame times)");

  file_.reset(std::fopen(path_.c_str(), "wb"));
  if (!file_) fail(path_, std::string("cannot open for writing: ") + std::strerror(errno));
  buf_.reserve(kWriteChunk + 12 * 1024);

  if (kind == Kind::pc2) {
    buf_.append(kPc2Magic, sizeof kPc2Magic);
    append32(buf_, 1, false);
    append32(buf_, vertex_count, false);
    append32(buf_, float_bits(0.0f), false);
    append32(buf_, float_bits(1.0f), false);
    append32(buf_, frame_count, false);
  } else {
    append32(buf_, frame_count, true);
    append32(buf_, vertex_count, true);
    for (uint32_t i = 0; i < frame_count; ++i) {
      const auto t = static_cast<float>(static_cast<double>(i) / frames_per_second);
      append32(buf_, float_bits(t), true);
      if (buf_.size() >= kWriteChunk) flush();
    }
  }
}

void PointCacheWriter::flush() {
  if (!buf_.empty() && std::fwrite(buf_.data(), 1, buf_.size(), file_.get()) != buf_.size())
    fail(path_, std::string("write error: ") + std::strerror(errno));
  buf_.clear();
}

void PointCacheWriter::write_frame(const float* xyz) {
  if (finished_ || !file_) fail(path_, "write_frame called after finish");
  if (frames_written_ >= frame_count_)
    fail(path_, "more frames written than the " + count_str(frame_count_, "frame", "frames") +
                    " announced");
  if (!xyz) fail(path_, "frame " + std::to_string(frames_written_) + ": no vertex data");
  const size_t n = 3 * size_t(vertex_count_);
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(xyz[i]))
      fail(path_, "frame " + std::to_string(frames_written_) + ", vertex " + std::to_string(i / 3) +
                      ": coordinate is not finite");
  }
  unsigned char b[4];
  for (size_t i = 0; i < n; ++i) {
    store32(b, float_bits(xyz[i]), big_endian_);
    buf_.append(reinterpret_cast<const char*>(b), 4);
    if (buf_.size() >= kWriteChunk) flush();
  }
  ++frames_written_;
}

void PointCacheWriter::finish() {
  if (finished_ || !file_) fail(path_, "finish called twice");
  finished_ = true;
  if (frames_written_ != frame_count_) {
    file_.reset();
    fail(path_, "wrote " + count_str(frames_written_, "frame", "frames") + " but the header announces " +
                    std::to_string(frame_count_));
  }
  flush();
  std::FILE* f = file_.release();
  const bool err = std::ferror(f) != 0;
  if (std::fclose(f) != 0 || err) fail(path_, std::string("write error: ") + std::strerror(errno));
}

}  // namespace ltmc::meshio
