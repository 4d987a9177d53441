#pragma once
// Where a streaming decoder pulls its bytes from: a file, stdin or memory. read() may return fewer
// bytes than asked; it returns 0 only at the end of the data (or on a read error, which error()
// then describes).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace ltmc {

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual size_t read(uint8_t* dst, size_t size) = 0;
  virtual std::string error() const { return {}; }
  // Moves to an absolute byte offset for random access; false if the source cannot (a pipe).
  virtual bool seek(uint64_t /*offset*/) { return false; }
  // The data's whole size, if the source knows it (a file, memory); false for a pipe. The read
  // position is left where it was.
  virtual bool size(uint64_t& /*bytes*/) { return false; }
};

// Reads from a C stdio stream it does not own (stdin, or a file opened by the caller).
class StdioSource : public ByteSource {
 public:
  explicit StdioSource(std::FILE* file) : file_(file) {}
  size_t read(uint8_t* dst, size_t size) override;
  std::string error() const override;
  bool seek(uint64_t offset) override;
  bool size(uint64_t& bytes) override;

 private:
  std::FILE* file_;
};

// Reads from a buffer it does not own.
class MemorySource : public ByteSource {
 public:
  MemorySource(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  size_t read(uint8_t* dst, size_t size) override;
  bool seek(uint64_t offset) override;
  bool size(uint64_t& bytes) override {
    bytes = size_;
    return true;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

}  // namespace ltmc
