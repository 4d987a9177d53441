// INTG (format 1.6, spec §3.4a): a GOP's intermediate frames in one chunk. Its fields round trip,
// every rule of R21 is enforced, and a file decodes to exactly the frames of the same GOPs sent
// as INTFs.
#include <catch2/catch.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "bitstream/byte_writer.h"
#include "chunk_edit.h"
#include "codec/decoder/sequence_decoder.h"
#include "format/block_field.h"
#include "format/container.h"
#include "format/intermediate_gop_chunk.h"
#include "format/seek_index_chunk.h"
#include "small_header.h"
#include "test_files.h"

using namespace ltmc;
using namespace ltmc::format;

namespace {

// Six frames, so that an INTG from frame 1 may hold five.
SequenceHeader small_header() { return test::small_header(6); }

IntermediateFrameChunk frame_of(uint32_t index, uint32_t clusters, int32_t value) {
  IntermediateFrameChunk frame;
  frame.frame_index = index;
  frame.cluster_count = clusters;
  frame.matrix_residuals.assign(size_t(clusters) * 9, value);
  frame.anchor_residuals = {value, -value, 2 * value, 4, -5, 6};  // two anchors
  return frame;
}

// Three frames from frame 1: labels of one byte, none, then of two bytes (k = 300).
IntermediateGopChunk three_frames() {
  IntermediateGopChunk chunk;
  chunk.frame_index = 1;
  chunk.frames = {frame_of(1, 2, 1), frame_of(2, 2, -1), frame_of(3, 300, 70000)};
  chunk.frames[0].has_label_changes = true;
  chunk.frames[0].changed_faces = {0, 2};
  chunk.frames[0].new_labels = {1, 1};
  chunk.frames[2].has_label_changes = true;
  chunk.frames[2].changed_faces = {1};
  chunk.frames[2].new_labels = {299};
  return chunk;
}

// An INTG payload from its fields as given, block contents and all, right or wrong.
std::vector<uint8_t> payload_of(uint32_t frame_index, uint64_t n, uint8_t flags, const std::vector<uint8_t>& headers,
                                const std::vector<uint8_t>* labels, const std::vector<int32_t>& matrices,
                                const std::vector<int32_t>& anchors) {
  ByteWriter w;
  w.u32(frame_index);
  w.varint(n);
  w.u8(flags);
  write_block_field(w, headers);
  if (labels) write_block_field(w, *labels);
  write_block_field(w, svarint_bytes(matrices));
  write_block_field(w, svarint_bytes(anchors));
  return w.take();
}

bool parses(const std::vector<uint8_t>& payload, std::string& error, const DecodeLimits& limits = {},
            DecodeErrorKind* kind = nullptr) {
  IntermediateGopFrames frames;
  return frames.parse(payload, small_header(), limits, 2, error, kind);
}

}  // namespace

TEST_CASE("an INTG round trips every frame's fields, one-byte and two-byte labels among them", "[format]") {
  const IntermediateGopChunk chunk = three_frames();
  IntermediateGopLayout layout;
  const std::vector<uint8_t> bytes = serialize(chunk, 3, &layout);
  REQUIRE(layout.header_bytes + layout.label_bytes + layout.matrix_bytes + layout.anchor_bytes == bytes.size());
  REQUIRE(layout.label_content == std::vector<size_t>{1 + 2, 0, 1 + 2});
  IntermediateGopFrames frames;
  std::string error;
  REQUIRE(frames.parse(bytes, small_header(), {}, 2, error));
  REQUIRE(frames.first_frame_index() == 1);
  REQUIRE(frames.frame_count() == 3);
  for (const IntermediateFrameChunk& sent : chunk.frames) {
    REQUIRE(frames.frames_left() > 0);
    IntermediateFrameChunk back;
    frames.next(back);
    REQUIRE(back.frame_index == sent.frame_index);
    REQUIRE(back.has_label_changes == sent.has_label_changes);
    REQUIRE(back.cluster_count == sent.cluster_count);
    REQUIRE(back.changed_faces == sent.changed_faces);
    REQUIRE(back.new_labels == sent.new_labels);
    REQUIRE(back.matrix_residuals == sent.matrix_residuals);
    REQUIRE(back.anchor_residuals == sent.anchor_residuals);
  }
  REQUIRE(frames.frames_left() == 0);
  // The anchor count comes from the key frame: another one cannot parse.
  REQUIRE_FALSE(frames.parse(bytes, small_header(), {}, 3, error));
}

TEST_CASE("R21: an INTG without frames, past the frame count, or with reserved flags is rejected",
          "[format][bad-input]") {
  std::string error;
  const std::vector<uint8_t> one = {0, 2};  // a frame header: no label changes, k = 2
  const std::vector<int32_t> matrices(18, 0), anchors(6, 0);
  REQUIRE(parses(payload_of(1, 1, 0, one, nullptr, matrices, anchors), error));
  REQUIRE_FALSE(parses(payload_of(1, 0, 0, {}, nullptr, {}, {}), error));
  REQUIRE(error.find("no frames") != std::string::npos);
  REQUIRE_FALSE(parses(payload_of(6, 1, 0, one, nullptr, matrices, anchors), error));
  REQUIRE(error.find("frame index past the frame count") != std::string::npos);
  // Frames 1 to 6 of a 6-frame file: one too many.
  std::vector<uint8_t> six;
  for (int m = 0; m < 6; ++m) six.insert(six.end(), one.begin(), one.end());
  REQUIRE_FALSE(
      parses(payload_of(1, 6, 0, six, nullptr, std::vector<int32_t>(6 * 18), std::vector<int32_t>(36)), error));
  REQUIRE(error.find("more frames than the frame count leaves") != std::string::npos);
  REQUIRE_FALSE(parses(payload_of(1, 1, 1, one, nullptr, matrices, anchors), error));
  REQUIRE(error.find("reserved flags") != std::string::npos);
  REQUIRE_FALSE(parses(payload_of(1, 1, 0, {2, 2}, nullptr, matrices, anchors), error));
  REQUIRE(error.find("reserved flag bits") != std::string::npos);
  REQUIRE_FALSE(parses(payload_of(1, 1, 0, {0, 0}, nullptr, {}, anchors), error));
  REQUIRE(error.find("cluster count is zero") != std::string::npos);
  REQUIRE_FALSE(parses(payload_of(1, 1, 0, {0, 0xAD, 0x02}, nullptr, std::vector<int32_t>(301 * 9), anchors), error));
  REQUIRE(error.find("above the header's maximum") != std::string::npos);
  REQUIRE_FALSE(parses(payload_of(1, 1, 0, {0, 2, 0}, nullptr, matrices, anchors), error));
  REQUIRE(error.find("frame header block has the wrong length") != std::string::npos);
}

TEST_CASE("R21: an INTG whose blocks hold other than their frames' values, or with bytes after it, is rejected",
          "[format][bad-input]") {
  std::string error;
  const std::vector<uint8_t> two = {1, 2, 0, 2};     // frame 1 has label changes, frame 2 not; k = 2
  const std::vector<uint8_t> labels = {0x05, 1, 1};  // faces 0 and 2 take label 1
  const std::vector<int32_t> matrices(36, 0), anchors(12, 0);
  REQUIRE(parses(payload_of(1, 2, 0, two, &labels, matrices, anchors), error));
  std::vector<int32_t> fewer(matrices.begin(), matrices.end() - 1), more = matrices;
  more.push_back(0);
  REQUIRE_FALSE(parses(payload_of(1, 2, 0, two, &labels, fewer, anchors), error));
  REQUIRE(error.find("matrix block has the wrong length") != std::string::npos);
  REQUIRE_FALSE(parses(payload_of(1, 2, 0, two, &labels, more, anchors), error));
  REQUIRE(error.find("matrix block has the wrong length") != std::string::npos);
  REQUIRE_FALSE(parses(payload_of(1, 2, 0, two, &labels, matrices, std::vector<int32_t>(11)), error));
  REQUIRE(error.find("anchor block has the wrong length") != std::string::npos);
  REQUIRE_FALSE(parses(payload_of(1, 2, 0, two, &labels, matrices, std::vector<int32_t>(13)), error));
  REQUIRE(error.find("anchor block has the wrong length") != std::string::npos);
  // Label changes: one label too many or too few, a set padding bit, a label ≥ k, none at all.
  std::vector<uint8_t> longer = labels, shorter = labels, padding = labels, past = labels;
  longer.push_back(1);
  shorter.pop_back();
  padding[0] |= 0x80;
  past[2] = 2;
  REQUIRE_FALSE(parses(payload_of(1, 2, 0, two, &longer, matrices, anchors), error));
  REQUIRE(error.find("label count does not match the masks") != std::string::npos);
  REQUIRE_FALSE(parses(payload_of(1, 2, 0, two, &shorter, matrices, anchors), error));
  REQUIRE(error.find("label count does not match the mask") != std::string::npos);
  REQUIRE_FALSE(parses(payload_of(1, 2, 0, two, &padding, matrices, anchors), error));
  REQUIRE(error.find("label mask padding is not zero") != std::string::npos);
  REQUIRE_FALSE(parses(payload_of(1, 2, 0, two, &past, matrices, anchors), error));
  REQUIRE(error.find("label past the cluster count") != std::string::npos);
  REQUIRE_FALSE(parses(payload_of(1, 2, 0, two, nullptr, matrices, anchors), error));
  // A residual outside the signed 32-bit range.
  {
    ByteWriter w;
    w.u32(1);
    w.varint(1);
    w.u8(0);
    write_block_field(w, {0, 2});
    ByteWriter values;
    values.svarint(int64_t(1) << 31);
    for (int i = 1; i < 18; ++i) values.svarint(0);
    write_block_field(w, values.take());
    write_block_field(w, svarint_bytes(std::vector<int32_t>(6)));
    REQUIRE_FALSE(parses(w.take(), error));
    REQUIRE(error.find("matrix residual out of range") != std::string::npos);
  }
  // Bytes after the last field, and every prefix cut short.
  std::vector<uint8_t> bytes = payload_of(1, 2, 0, two, &labels, matrices, anchors);
  for (size_t size = 0; size < bytes.size(); ++size) {
    INFO(size);
    REQUIRE_FALSE(parses(std::vector<uint8_t>(bytes.begin(), bytes.begin() + long(size)), error));
  }
  bytes.push_back(0);
  REQUIRE_FALSE(parses(bytes, error));
  REQUIRE(error.find("bytes after its last field") != std::string::npos);
}

TEST_CASE(
    "R17: an INTG whose blocks would take the decoder past its memory limit is refused before they are "
    "decompressed",
    "[format][bad-input]") {
  const std::vector<uint8_t> bytes = serialize(three_frames(), 3);
  std::string error;
  DecodeLimits tight;
  const SequenceHeader h = small_header();
  tight.max_memory_bytes = estimated_decoder_memory(h.vertex_count, h.face_count, h.max_clusters) + 10;
  DecodeErrorKind kind = DecodeErrorKind::kNone;
  REQUIRE_FALSE(parses(bytes, error, tight, &kind));
  REQUIRE(kind == DecodeErrorKind::kLimit);
  REQUIRE(error.find("past its memory limit") != std::string::npos);
  REQUIRE(parses(bytes, error));
}

namespace {

EncoderOptions sample_options() {
  EncoderOptions options;
  options.gop_length = 5;
  options.clusters = 4;
  options.residual_modes = 3;
  options.threads = 1;
  return options;
}

std::vector<uint32_t> types_of(const std::vector<uint8_t>& bytes) {
  std::vector<uint32_t> types;
  for (const Chunk& chunk : test::chunks_of(bytes)) types.push_back(chunk.type);
  return types;
}

// Every frame of a file, as the decoder outputs them, back to back.
std::vector<float> decoded_frames(const std::vector<uint8_t>& bytes) {
  MemorySource source(bytes.data(), bytes.size());
  SequenceDecoder decoder(source);
  std::vector<float> all, xyz;
  SequenceDecoder::Status status;
  while ((status = decoder.next_frame(xyz)) == SequenceDecoder::Status::kFrame)
    all.insert(all.end(), xyz.begin(), xyz.end());
  INFO(decoder.error());
  REQUIRE(status == SequenceDecoder::Status::kEnd);
  return all;
}

}  // namespace

TEST_CASE("the encoder sends each GOP's intermediate frames in one INTG after its KEYF and RMOD (format 1.6)",
          "[codec]") {
  const std::vector<uint8_t> bytes = test::encode_sample(sample_options(), 10);
  REQUIRE(types_of(bytes) == std::vector<uint32_t>{kSequenceHeaderChunk, kKeyFrameConnectivityChunk, kKeyFrameChunk,
                                                   kResidualModesChunk, kIntermediateGopChunk, kKeyFrameChunk,
                                                   kResidualModesChunk, kIntermediateGopChunk, kSeekIndexChunk,
                                                   kFinalChunk});
  REQUIRE(uint16_t(bytes[10] | bytes[11] << 8) == 8);  // every file written is 1.8
  // A file without an intermediate frame holds no INTG.
  EncoderOptions one_frame_gops = sample_options();
  one_frame_gops.gop_length = 1;
  const std::vector<uint8_t> keys = test::encode_sample(one_frame_gops, 3);
  for (uint32_t type : types_of(keys)) REQUIRE(type != kIntermediateGopChunk);
}

TEST_CASE("a file with INTGs decodes bit for bit to the same GOPs sent as INTFs, and is smaller", "[codec]") {
  for (bool labels_per_gop : {true, false}) {
    EncoderOptions options = sample_options();
    options.labels_per_gop = labels_per_gop;
    INFO(labels_per_gop);
    const std::vector<uint8_t> joined = test::encode_sample(options, 12);
    const std::vector<uint8_t> separate = test::with_intermediate_frames(joined);
    // GOPs of frames 0–4 and 5–11 (the last two frames join the one before): 2 INTGs, 10 INTFs.
    REQUIRE(types_of(separate).size() == types_of(joined).size() - 2 + 10);
    REQUIRE(joined.size() < separate.size());
    REQUIRE(decoded_frames(joined) == decoded_frames(separate));
  }
}

TEST_CASE("R21: a GOP that mixes INTFs and an INTG, or sends a second INTG, is rejected", "[codec][bad-input]") {
  const std::vector<uint8_t> bytes = test::encode_sample(sample_options(), 10);
  std::vector<Chunk> chunks = test::chunks_of(bytes);
  const std::vector<Chunk> separate = test::chunks_of(test::with_intermediate_frames(bytes));
  // GOP 0 is chunks 2 (KEYF), 3 (RMOD), 4 (INTG): frames 1 to 4. Its first frame as an INTF, then its INTG.
  std::vector<Chunk> mixed(chunks.begin(), chunks.begin() + 4);
  mixed.push_back(separate[4]);
  mixed.insert(mixed.end(), chunks.begin() + 4, chunks.end());
  test::DecodeOutcome o = test::decode_whole(test::file_of(mixed, 6));
  REQUIRE(o.error.find("INTG after other intermediate frames") != std::string::npos);
  REQUIRE(o.frames == 2);
  // Its INTG, then an INTF of frame 5 (past the INTG's frames: the index is right).
  mixed.assign(chunks.begin(), chunks.begin() + 5);
  mixed.push_back(separate[4]);  // frame 1's INTF, renumbered as frame 5
  mixed.back().payload[0] = 5;
  mixed.insert(mixed.end(), chunks.begin() + 5, chunks.end());
  o = test::decode_whole(test::file_of(mixed, 6));
  REQUIRE(o.error.find("an intermediate frame after its GOP's INTG") != std::string::npos);
  REQUIRE(o.frames == 5);
  // The INTG twice.
  mixed.assign(chunks.begin(), chunks.begin() + 5);
  mixed.push_back(chunks[4]);
  mixed.insert(mixed.end(), chunks.begin() + 5, chunks.end());
  o = test::decode_whole(test::file_of(mixed, 6));
  REQUIRE(o.error.find("INTG after other intermediate frames") != std::string::npos);
  REQUIRE(o.frames == 5);
}

TEST_CASE("R21: an INTG before any key frame, not at the next frame, or past its GOP's residual modes is rejected",
          "[codec][bad-input]") {
  const std::vector<uint8_t> bytes = test::encode_sample(sample_options(), 10);
  const std::vector<Chunk> chunks = test::chunks_of(bytes);
  REQUIRE(chunks[4].type == kIntermediateGopChunk);
  // Before the first key frame (after CONN's place): the faces come from the first KEYF, so the
  // decoder stops at once.
  std::vector<Chunk> early = chunks;
  std::swap(early[2], early[4]);
  test::DecodeOutcome o = test::decode_whole(test::file_of(early, 6));
  REQUIRE_FALSE(o.ended);
  REQUIRE(o.frames == 0);
  // Frame index 2 instead of 1.
  std::vector<Chunk> skipped = chunks;
  skipped[4].payload[0] = 2;
  o = test::decode_whole(test::file_of(skipped, 6));
  REQUIRE(o.error.find("frame index out of order") != std::string::npos);
  REQUIRE(o.frames == 1);
  // Residual modes that cover 3 frames (the RMOD of a 4-frame encode), then an INTG of 4.
  const std::vector<Chunk> four = test::chunks_of(test::encode_sample(sample_options(), 4));
  REQUIRE(four[3].type == kResidualModesChunk);
  std::vector<Chunk> past(chunks.begin(), chunks.begin() + 3);
  past.push_back(four[3]);                                    // an RMOD covering frames 1 to 3
  past.insert(past.end(), chunks.begin() + 4, chunks.end());  // an INTG of frames 1 to 4
  o = test::decode_whole(test::file_of(past, 6));
  REQUIRE(o.error.find("more intermediate frames than the key frame's residual modes cover") != std::string::npos);
  REQUIRE(o.frames == 1);
}
