// What the OBJ and PLY readers and writers share: their errors, whole-file reading, buffered
// writing, fan triangulation and the checks on a frame before it is written. Internal to
// ltmc_meshio (mesh_file.h does not include it).
#pragma once

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "mesh_file.h"  // MeshFileError

namespace ltmc::meshio::detail {

// Throws MeshFileError with the message "path: msg", or "path: line N: msg".
[[noreturn]] void fail(const std::string& path, const std::string& msg);
[[noreturn]] void fail_line(const std::string& path, size_t line, const std::string& msg);

using FilePtr = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

// The bytes of the file at `path`. Throws MeshFileError if it cannot be opened or read.
std::string read_whole_file(const std::string& path);

// Appends the triangles of a polygon's fan, (p0,p1,p2), (p0,p2,p3), ..., to `faces`.
void add_polygon(std::vector<uint32_t>& faces, const std::vector<uint32_t>& poly);

// Throws MeshFileError for a frame that read_mesh would reject once written: a face list whose
// length is not a multiple of 3 or whose indices are out of range, or NaN/Inf coordinates.
void check_frame(const std::string& path, const float* xyz, size_t vertex_count, const std::vector<uint32_t>& faces);
// Throws MeshFileError for texture coordinates that are not one entry per corner, name an entry
// past the table or hold NaN/Inf.
void check_texture_coordinates(const std::string& path, const TextureCoordinates& uvs, size_t corner_count);

// Writes a file through a buffer the caller appends to, flushed about every MiB. Throws
// MeshFileError on any I/O failure; finish() reports errors that only closing reveals.
class Writer {
 public:
  explicit Writer(const std::string& path) : path_(path), f_(std::fopen(path.c_str(), "wb"), &std::fclose) {
    if (!f_) fail(path_, std::string("cannot open for writing: ") + std::strerror(errno));
    buf_.reserve(kChunk + 256);
  }
  std::string& buf() { return buf_; }
  void maybe_flush() {
    if (buf_.size() >= kChunk) flush();
  }
  void finish() {
    flush();
    std::FILE* f = f_.release();
    const bool err = std::ferror(f) != 0;
    if (std::fclose(f) != 0 || err) fail(path_, std::string("write error: ") + std::strerror(errno));
  }

 private:
  static constexpr size_t kChunk = 1 << 20;
  const std::string& path_;
  FilePtr f_;
  std::string buf_;

  void flush() {
    if (!buf_.empty() && std::fwrite(buf_.data(), 1, buf_.size(), f_.get()) != buf_.size())
      fail(path_, std::string("write error: ") + std::strerror(errno));
    buf_.clear();
  }
};

}  // namespace ltmc::meshio::detail
