#pragma once
// Why decoding stopped, in a few stable classes: the C API turns them into status numbers.

namespace ltmc::format {

enum class DecodeErrorKind {
  kNone,
  kNotLtmc,             // empty input or a wrong magic number (R4)
  kUnsupportedVersion,  // another major version (R5)
  kTruncated,           // the data ends inside a chunk or before the final chunk (R7, R10)
  kDamaged,             // a CRC mismatch (R6)
  kLimit,               // a count or size over a decoder limit (R7, R11, R17)
  kMalformed,           // any other rule broken by the bytes
  kIo,                  // the source could not be read
};

}  // namespace ltmc::format
