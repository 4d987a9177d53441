// Point caches: reading and writing PC2 and MDD vertex animation files.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "mesh_file.h"  // MeshFileError

namespace ltmc::meshio {

// Layouts (all values are built from / written as bytes, so the host byte order does not matter):
//
// PC2, little-endian: a 32-byte header, then frame_count × vertex_count × (x, y, z) float32,
// frame-major. The file size is exactly 32 + 12·V·F.
//   offset 0  char[12] "POINTCACHE2\0"
//   offset 12 int32    file version, 1
//   offset 16 int32    vertex count
//   offset 20 float32  start frame
//   offset 24 float32  sampling (frames per sample)
//   offset 28 int32    sample (frame) count
//
// MDD (LightWave), big-endian: int32 frame count F, int32 vertex count V, F float32 frame times in
// seconds, then frames of V × (x, y, z) float32. Blender's exporter writes one extra rest frame
// before the F frames its header counts, so the reader accepts F or F + 1 frames.
//
// Neither format stores faces.

struct PointCacheInfo {
  uint32_t vertex_count = 0, frame_count = 0;
  float start_frame = 0, sampling = 1;  // PC2 (MDD: 0 and 1)
  float frames_per_second = 0;          // MDD: (F-1) / (t[F-1] - t[0]) when F >= 2 and the times
                                        // are finite and strictly increasing, else 0. PC2: 0.
  bool had_rest_frame = false;          // MDD: the file held F+1 frames and the first was skipped
};

// Opens a .pc2 or .mdd (by extension, case-insensitive) and validates its header and size; the
// file stays open and frames are read on demand, so a long cache is never held in memory at once.
// Throws MeshFileError (one line starting with the path) on any problem: unknown extension,
// wrong PC2 signature or version, negative or zero counts, a non-finite PC2 start frame or a
// sampling that is not finite and > 0, a file size that fits no frame count (or a different one
// than the header says), counts too large for this platform, I/O errors. Frame times are only
// used for frames_per_second, never rejected.
class PointCacheReader {
 public:
  explicit PointCacheReader(const std::string& path);
  PointCacheReader(PointCacheReader&&) noexcept = default;
  PointCacheReader& operator=(PointCacheReader&&) noexcept = default;

  const PointCacheInfo& info() const { return info_; }
  const std::string& path() const { return path_; }

  // Frame `index` (0-based, after any skipped rest frame) as 3 doubles per vertex (x y z).
  // Throws MeshFileError if index >= frame_count, on NaN/Inf coordinates in that frame, or if
  // the file cannot be read (e.g. it was truncated after opening).
  std::vector<double> read_frame(uint32_t index);
  // The same, into `out` (resized to 3 × vertex_count), to reuse its storage between frames.
  void read_frame(uint32_t index, std::vector<double>& out);

 private:
  struct Closer {
    void operator()(std::FILE* f) const;
  };
  // The constructor's steps: the header's counts (and PC2's timing) with data_offset_ after it; the
  // counts checked against the file's size, which may also hold MDD's frame times and rest frame;
  // and MDD's frame rate from its frame times.
  void read_pc2_header(uint64_t size, int32_t& vertices, int32_t& frames);
  void read_mdd_header(uint64_t size, int32_t& vertices, int32_t& frames);
  void check_frames_fit(bool mdd, uint64_t size);
  void read_mdd_frame_rate();
  std::string path_;
  std::unique_ptr<std::FILE, Closer> file_;
  PointCacheInfo info_;
  bool big_endian_ = false;
  uint64_t data_offset_ = 0;  // byte offset of frame 0 (after any rest frame)
  std::vector<unsigned char> buf_;
};

// True when `path` ends in .pc2 or .mdd (case-insensitive).
bool is_point_cache_path(const std::string& path);

// Streams frames one at a time into a .pc2 or .mdd (kind chosen by the extension,
// case-insensitive). The header, with the frame count, is written up front.
// PC2: start frame 0, sampling 1 (frames_per_second is not used). MDD: frame times
// t_i = i / frames_per_second as float32, exactly F frames (no rest frame).
// Writes `path` directly (no temporary file); after an error the file is left incomplete.
// The constructor throws MeshFileError for an unknown extension, vertex_count or frame_count 0 or
// above 2^31 - 1, an MDD frames_per_second that is not finite and > 0, or when the file cannot
// be created.
class PointCacheWriter {
 public:
  PointCacheWriter(const std::string& path, uint32_t vertex_count, uint32_t frame_count,
                   float frames_per_second);
  PointCacheWriter(PointCacheWriter&&) noexcept = default;
  PointCacheWriter& operator=(PointCacheWriter&&) noexcept = default;

  // xyz: 3 × vertex_count floats. Throws MeshFileError on NaN/Inf coordinates (nothing of the
  // frame is written), on more frames than frame_count, after finish(), or on a write error.
  void write_frame(const float* xyz);
  // Flushes and closes the file. Throws MeshFileError if the number of frames written differs
  // from frame_count (the file is closed anyway), on a write error, or if called twice.
  void finish();

 private:
  struct Closer {
    void operator()(std::FILE* f) const;
  };
  void flush();
  // The constructor's steps: the header's counts (and PC2's timing) with data_offset_ after it; the
  // counts checked against the file's size, which may also hold MDD's frame times and rest frame;
  // and MDD's frame rate from its frame times.
  void read_pc2_header(uint64_t size, int32_t& vertices, int32_t& frames);
  void read_mdd_header(uint64_t size, int32_t& vertices, int32_t& frames);
  void check_frames_fit(bool mdd, uint64_t size);
  void read_mdd_frame_rate();
  std::string path_;
  std::unique_ptr<std::FILE, Closer> file_;
  bool big_endian_ = false;
  bool finished_ = false;
  uint32_t vertex_count_ = 0, frame_count_ = 0, frames_written_ = 0;
  std::string buf_;
};

}  // namespace ltmc::meshio
