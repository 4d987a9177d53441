#pragma once
// The LTMC decoder: reads an .ltmc stream front to back and gives back frames in the input's
// vertex order as they complete. Safe on untrusted input: every failure is a status and a message
// naming the frame and byte offset, never a crash.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bitstream/byte_source.h"
#include "format/decode_error.h"
#include "format/sequence_header.h"
#include "format/texture_coordinates_chunk.h"

namespace ltmc {

class SequenceDecoder {
 public:
  // kNeedData only in push mode: no complete chunk is buffered yet. It is not an error.
  enum class Status { kFrame, kEnd, kError, kNeedData };

  // Pull mode: the decoder reads from `source` as it needs bytes.
  explicit SequenceDecoder(ByteSource& source, const format::DecodeLimits& limits = {});
  // Push mode: the caller hands over bytes with push() as they arrive, in pieces of any size.
  explicit SequenceDecoder(const format::DecodeLimits& limits = {});
  ~SequenceDecoder();

  // Reads the file header, the sequence header and the connectivity; when the faces come from the
  // first key frame (CONK), also that key frame, whose frame the first next_frame() then returns.
  // False with error() on failure; in push mode also false, with error() empty, while those bytes
  // have not all arrived.
  bool open();
  // Threads the decoder may take; 0 and 1 mean its caller's alone. With two, in pull mode, it
  // prepares the next GOP's start (its key frame and the factorisation of its system) on a second
  // thread while the current GOP is decoded. The frames are the same bits for any number.
  void set_threads(uint32_t threads);
  bool header_ready() const;

  // Push mode: more bytes of the stream, and the end of the stream.
  void push(const uint8_t* data, size_t size);
  void finish_input();
  const format::SequenceHeader& header() const;
  // 3 per triangle: the input's order (CONN), or the first key frame's (CONK), the same triangles.
  const std::vector<uint32_t>& faces() const;
  // True when faces() is in the first key frame's order (CONK), false for the input's (CONN).
  bool faces_in_key_frame_order() const;
  // The file's texture coordinates (TEXC, format 1.5), per corner of faces(); null if it has none.
  // Known once open() has returned true.
  const format::TextureCoordinatesChunk* texture_coordinates() const;

  // Decodes the next frame into xyz (3 floats per vertex). kEnd after the final chunk (and only if
  // no bytes follow it); kError with error() set on any damage; kNeedData in push mode when the
  // next frame's bytes have not all arrived. The header is read first if open() was not called.
  Status next_frame(std::vector<float>& xyz);
  // Random access (pull mode over a seekable source): the next next_frame() returns `frame`,
  // bit-identical to a sequential decode. It decodes from the key frame of frame's GOP.
  bool seek(uint32_t frame);

  // Segments (format 1.8): whether the file's topology may change (SEQH's flag), and the segment
  // of the frame next_frame() last gave, counted from 0 (the first frame of a segment comes with
  // its number moved on). header()'s counts, faces() and texture_coordinates() are that segment's.
  bool segmented() const;
  uint32_t segment() const;
  // The first frame of the file's second segment: where its topology first changes. False if it
  // has one segment, or if that cannot be known before the frames arrive (a pipe, push mode).
  // The decoder goes on where it was.
  bool first_topology_change(uint32_t& frame);
  // One segment: its first frame and its mesh's counts. Its frames run to the next one's first
  // frame, the last one's to the file's frame count.
  struct Segment {
    uint32_t first_frame;
    uint32_t vertex_count;
    uint32_t face_count;
  };
  // The file's segments in order, from its seek index or a walk over its chunks, and each SEGM;
  // one for a file of one topology. False, `segments` empty, for a file whose topology may change
  // if they cannot be known before the frames arrive (a pipe, push mode) or its chunks do not say
  // (damage, which the decoder then meets where it reaches it). The decoder goes on where it was.
  bool list_segments(std::vector<Segment>& segments);

  uint32_t frames_decoded() const;
  uint16_t minor_version() const;  // of the file, once its header is read
  const std::string& error() const;
  format::DecodeErrorKind error_kind() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace ltmc
