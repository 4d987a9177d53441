#include "format/intermediate_gop_chunk.h"

#include <algorithm>
#include <cstdint>
#include <limits>

#include "bitstream/zstd_block.h"
#include "format/block_field.h"
#include "format/label_changes.h"

namespace ltmc::format {
namespace {

constexpr const char* kChunk = "intermediate frames";

// The largest block content a caller may ask for, also where size_t has 32 bits (WebAssembly).
size_t as_bound(uint64_t bound) { return size_t(std::min<uint64_t>(bound, std::numeric_limits<size_t>::max())); }

std::string over_memory(const char* what) {
  return std::string(kChunk) + ": its " + what + " would take the decoder past its memory limit";
}

// A block field whose content is held to `bound` bytes (a malformed block past it) and, if
// `budget` is given, to what is left of it (the memory the limits leave: a limit), checked on the
// size its header declares before it is decompressed.
bool read_block(ByteReader& r, const char* block, uint64_t bound, uint64_t* budget, std::vector<uint8_t>& content,
                std::string& error, DecodeErrorKind& kind) {
  const uint64_t size = r.varint();
  if (!r.ok() || size > r.remaining())
    return error = std::string(kChunk) + ": " + block + " block past the chunk", false;
  const uint8_t* bytes = r.bytes(size);
  uint64_t declared = 0;
  if (budget && zstd_block_content_size(bytes, size, declared) && declared <= bound && declared > *budget) {
    kind = DecodeErrorKind::kLimit;
    return error = over_memory((std::string(block) + " block").c_str()), false;
  }
  if (!zstd_decompress_block(bytes, size, as_bound(bound), content, error))
    return error = std::string(kChunk) + ": " + block + " block: " + error, false;
  if (budget) *budget -= content.size();
  return true;
}

// A block of exactly `values.size()` svarints, each within the signed 32-bit range.
bool read_values(ByteReader& r, const char* block, std::vector<int32_t>& values, std::string& error,
                 DecodeErrorKind& kind) {
  std::vector<uint8_t> raw;
  if (!read_block(r, block, 10 * uint64_t(values.size()), nullptr, raw, error, kind)) return false;
  ByteReader content(raw.data(), raw.size());
  const std::string what = std::string(block) + " residual";
  if (!read_svarints(content, kChunk, what.c_str(), values, error)) return false;
  if (!content.ok() || !content.at_end())
    return error = std::string(kChunk) + ": " + block + " block has the wrong length", false;
  return true;
}

// For each cluster c, the frames that have it (c < k) in frame order, one list after the other:
// the order of the matrix block, entry by entry within each cluster (spec §3.4a). Visits
// (frame, c) pairs in that order; the work is one step per pair, whatever the cluster counts.
template <typename Visit>
void for_each_cluster_frame(const std::vector<uint32_t>& clusters_per_frame, Visit visit) {
  std::vector<uint32_t> frames(clusters_per_frame.size());
  for (uint32_t m = 0; m < frames.size(); ++m) frames[m] = m;
  for (uint32_t c = 0; !frames.empty(); ++c) {
    size_t kept = 0;
    for (uint32_t m : frames)
      if (clusters_per_frame[m] > c) frames[kept++] = m;
    frames.resize(kept);
    for (uint32_t m : frames) visit(m, c);
  }
}

}  // namespace

std::vector<uint8_t> serialize(const IntermediateGopChunk& c, uint32_t face_count, IntermediateGopLayout* layout) {
  const size_t n = c.frames.size();
  ByteWriter headers, labels, matrices, anchors;
  IntermediateGopLayout l;
  l.label_content.resize(n);
  l.matrix_content.resize(n);
  l.anchor_content.resize(n);
  bool any_labels = false;
  std::vector<uint32_t> clusters(n);
  for (size_t m = 0; m < n; ++m) {
    const IntermediateFrameChunk& frame = c.frames[m];
    headers.u8(frame.has_label_changes ? 1 : 0);
    headers.varint(frame.cluster_count);
    clusters[m] = frame.cluster_count;
    const size_t before = labels.size();
    if (frame.has_label_changes)
      write_label_changes(labels, face_count, frame.cluster_count, frame.changed_faces, frame.new_labels);
    any_labels = any_labels || frame.has_label_changes;
    l.label_content[m] = labels.size() - before;
  }
  // Cluster by cluster, entry by entry, the frames' residuals of that entry.
  {
    std::vector<std::pair<uint32_t, uint32_t>> order;  // (frame, cluster), in the block's order
    for_each_cluster_frame(clusters, [&](uint32_t m, uint32_t cluster) { order.push_back({m, cluster}); });
    size_t start = 0;
    while (start < order.size()) {  // one cluster's frames at a time
      size_t end = start;
      while (end < order.size() && order[end].second == order[start].second) ++end;
      for (int i = 0; i < 9; ++i)
        for (size_t p = start; p < end; ++p) {
          const size_t before = matrices.size();
          matrices.svarint(c.frames[order[p].first].matrix_residuals[9 * size_t(order[p].second) + i]);
          l.matrix_content[order[p].first] += matrices.size() - before;
        }
      start = end;
    }
  }
  // Anchor by anchor, coordinate by coordinate, the frames' residuals of that coordinate.
  const size_t anchor_values = n ? c.frames[0].anchor_residuals.size() : 0;
  for (size_t v = 0; v < anchor_values; ++v)
    for (size_t m = 0; m < n; ++m) {
      const size_t before = anchors.size();
      anchors.svarint(c.frames[m].anchor_residuals[v]);
      l.anchor_content[m] += anchors.size() - before;
    }
  ByteWriter w;
  w.u32(c.frame_index);
  w.varint(n);
  w.u8(0);  // flags, all reserved
  write_block_field(w, headers.take());
  l.header_bytes = w.size();
  if (any_labels) write_block_field(w, labels.take());
  l.label_bytes = w.size() - l.header_bytes;
  write_block_field(w, matrices.take());
  l.matrix_bytes = w.size() - l.header_bytes - l.label_bytes;
  write_block_field(w, anchors.take());
  l.anchor_bytes = w.size() - l.header_bytes - l.label_bytes - l.matrix_bytes;
  if (layout) *layout = std::move(l);
  return w.take();
}

bool IntermediateGopFrames::parse(const std::vector<uint8_t>& payload, const SequenceHeader& h,
                                  const DecodeLimits& limits, uint32_t anchor_count, std::string& error,
                                  DecodeErrorKind* kind) {
  DecodeErrorKind failure = DecodeErrorKind::kMalformed;
  auto fail = [&](const std::string& message) {
    error = message;
    if (kind) *kind = failure;
    clear();
    return false;
  };
  const std::string prefix = std::string(kChunk) + ": ";
  clear();
  face_count_ = h.face_count;
  anchor_count_ = anchor_count;
  ByteReader r(payload.data(), payload.size());
  first_frame_index_ = r.u32();
  const uint64_t n = r.varint();
  const uint8_t flags = r.u8();
  if (!r.ok()) return fail("intermediate frames chunk is cut short");
  if (flags != 0) return fail(prefix + "reserved flags are set");
  if (first_frame_index_ >= h.frame_count) return fail(prefix + "frame index past the frame count");
  if (n == 0) return fail(prefix + "no frames");
  if (n > h.frame_count - first_frame_index_) return fail(prefix + "more frames than the frame count leaves");
  const uint64_t estimate = estimated_decoder_memory(h.vertex_count, h.face_count, h.max_clusters);
  uint64_t budget = estimate < limits.max_memory_bytes ? limits.max_memory_bytes - estimate : 0;

  std::vector<uint8_t> raw;
  if (!read_block(r, "frame header", 11 * n, &budget, raw, error, failure)) return fail(error);
  // Two bytes at least per frame, before the headers are allocated.
  if (raw.size() < 2 * n) return fail(prefix + "frame header block has the wrong length");
  ByteReader hr(raw.data(), raw.size());
  uint64_t clusters = 0, label_bound = 0;
  headers_.resize(size_t(n));
  for (FrameHeader& header : headers_) {
    const uint8_t frame_flags = hr.u8();
    const uint64_t k = hr.varint();
    if (!hr.ok()) return fail(prefix + "frame header block has the wrong length");
    if (frame_flags > 1) return fail(prefix + "a frame's reserved flag bits are set");
    if (k == 0 || k > h.max_clusters) return fail(prefix + "cluster count is zero or above the header's maximum");
    header.has_label_changes = frame_flags == 1;
    header.cluster_count = uint32_t(k);
    clusters += k;
    if (header.has_label_changes) label_bound += label_changes_bound(h.face_count, header.cluster_count);
  }
  if (!hr.at_end()) return fail(prefix + "frame header block has the wrong length");
  // The residuals' memory, known from the counts, before any of them is allocated.
  const uint64_t values = 9 * clusters + 3 * uint64_t(anchor_count) * n;
  if (values > budget / kBytesPerIntermediateValue) {
    failure = DecodeErrorKind::kLimit;
    return fail(over_memory("residuals"));
  }
  budget -= values * kBytesPerIntermediateValue;
  if (label_bound > 0 && !read_block(r, "label", label_bound, &budget, labels_, error, failure)) return fail(error);
  if (!read_matrices(r, 9 * clusters, error, failure)) return fail(error);
  if (!read_anchors(r, error, failure)) return fail(error);
  if (!r.ok()) return fail("intermediate frames chunk is cut short");
  if (!r.at_end()) return fail("intermediate frames chunk has bytes after its last field");

  // Every frame's labels read once now, so that a bad one fails the chunk before any of its
  // frames is out.
  IntermediateFrameChunk frame;
  for (const FrameHeader& header : headers_)
    if (!read_frame(header, frame, error)) return fail(error);
  if (label_offset_ != labels_.size()) return fail(prefix + "label count does not match the masks");
  label_offset_ = matrix_offset_ = 0;
  return true;
}

bool IntermediateGopFrames::read_matrices(ByteReader& r, uint64_t count, std::string& error, DecodeErrorKind& kind) {
  std::vector<int32_t> block = std::vector<int32_t>(size_t(count));
  if (!read_values(r, "matrix", block, error, kind)) return false;
  // Back to frame order: frame m's 9k values start at the sum of the 9k before it.
  std::vector<uint32_t> clusters(headers_.size());
  std::vector<size_t> start(headers_.size());
  size_t total = 0;
  for (size_t m = 0; m < headers_.size(); ++m) {
    clusters[m] = headers_[m].cluster_count;
    start[m] = total;
    total += 9 * size_t(clusters[m]);
  }
  matrices_.resize(total);
  size_t p = 0;
  std::vector<std::pair<uint32_t, uint32_t>> run;  // one cluster's (frame, cluster) pairs
  auto flush = [&] {
    for (int i = 0; i < 9; ++i)
      for (const auto& [m, c] : run) matrices_[start[m] + 9 * size_t(c) + i] = block[p++];
    run.clear();
  };
  for_each_cluster_frame(clusters, [&](uint32_t m, uint32_t c) {
    if (!run.empty() && run.back().second != c) flush();
    run.push_back({m, c});
  });
  flush();
  return true;
}

bool IntermediateGopFrames::read_anchors(ByteReader& r, std::string& error, DecodeErrorKind& kind) {
  const size_t n = headers_.size(), per_frame = 3 * size_t(anchor_count_);
  std::vector<int32_t> block(n * per_frame);
  if (!read_values(r, "anchor", block, error, kind)) return false;
  anchors_.resize(block.size());
  for (size_t v = 0; v < per_frame; ++v)
    for (size_t m = 0; m < n; ++m) anchors_[m * per_frame + v] = block[v * n + m];
  return true;
}

bool IntermediateGopFrames::read_frame(const FrameHeader& header, IntermediateFrameChunk& frame, std::string& error) {
  frame.has_label_changes = header.has_label_changes;
  frame.cluster_count = header.cluster_count;
  frame.anchors_compressed = true;
  frame.changed_faces.clear();
  frame.new_labels.clear();
  if (header.has_label_changes) {
    ByteReader r(labels_.data() + label_offset_, labels_.size() - label_offset_);
    if (!read_label_changes(r, kChunk, face_count_, header.cluster_count, frame.changed_faces, frame.new_labels, error))
      return false;
    label_offset_ += r.position();
  }
  const size_t matrix_values = 9 * size_t(header.cluster_count);
  frame.matrix_residuals.assign(matrices_.begin() + long(matrix_offset_),
                                matrices_.begin() + long(matrix_offset_ + matrix_values));
  matrix_offset_ += matrix_values;
  return true;
}

void IntermediateGopFrames::next(IntermediateFrameChunk& frame) {
  std::string error;
  frame.frame_index = first_frame_index_ + uint32_t(next_frame_);
  read_frame(headers_[next_frame_], frame, error);  // cannot fail: parse() read every frame so
  const size_t per_frame = 3 * size_t(anchor_count_);
  frame.anchor_residuals.assign(anchors_.begin() + long(next_frame_ * per_frame),
                                anchors_.begin() + long((next_frame_ + 1) * per_frame));
  if (++next_frame_ == headers_.size()) clear();  // spent: its memory goes
}

void IntermediateGopFrames::clear() {
  headers_.clear();
  std::vector<uint8_t>().swap(labels_);
  std::vector<int32_t>().swap(matrices_);
  std::vector<int32_t>().swap(anchors_);
  label_offset_ = matrix_offset_ = next_frame_ = 0;
}

}  // namespace ltmc::format
