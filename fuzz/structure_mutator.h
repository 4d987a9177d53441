#pragma once
// Structure-aware mutation for the fuzz targets that read .ltmc streams (chunk_reader, decoder;
// issue 14). A byte-level mutation of a zstd block almost never still decompresses, so libFuzzer's
// own mutations rarely reach the parsers of the block contents (CONN's signed-overflow bug hid
// there). This mutator edits the file as chunks and blocks (chunk_layout.h; the varint edits and
// edge values are in varint_edits.h) instead:
//   - a block's content: decompressed, mutated (varints replaced, inserted, deleted or nudged,
//     with extreme values and non-canonical or overlong encodings among them; libFuzzer's own
//     byte mutations; truncation; a range duplicated; another block's content spliced in), then
//     recompressed (zstd level 1, sometimes framed wrongly on purpose) behind a fresh size varint;
//   - a payload's fields outside its blocks (frame index, flags, counts, the Draco mesh, SEQH's
//     fields, the file header's version);
//   - the chunk sequence (a chunk dropped, duplicated, moved, swapped, retagged, inserted, cut short);
// and then writes every chunk's length and CRC-32C anew. One mutation in eight is libFuzzer's plain
// byte mutation of the whole input, followed (seven times in eight) by the CRC repair of
// chunk_crc_repair.h. LTMC_FUZZ_PLAIN_MUTATOR=1 in the environment makes every mutation plain (and
// cross-over a byte splice), to compare coverage with and without the structure.
//
// Only for libFuzzer builds: it calls LLVMFuzzerMutate. Deterministic given libFuzzer's seed
// argument. `prefix_size` bytes before the .ltmc stream (the decoder target's 8 seed bytes) are
// kept apart from the stream and mutated on their own now and then.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

#include "fuzz/chunk_crc_repair.h"
#include "fuzz/chunk_layout.h"
#include "fuzz/varint_edits.h"

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace ltmc::fuzz {

// LTMC_FUZZ_PLAIN_MUTATOR set to anything but "" or "0": plain byte mutations only.
inline bool plain_mutation_only() {
  static const bool plain = [] {
    const char* value = std::getenv("LTMC_FUZZ_PLAIN_MUTATOR");
    const bool set = value != nullptr && *value != '\0' && std::strcmp(value, "0") != 0;
    if (set) std::fprintf(stderr, "LTMC_FUZZ_PLAIN_MUTATOR: byte-level mutation and CRC repair only\n");
    return set;
  }();
  return plain;
}

class StructureMutator {
 public:
  StructureMutator(unsigned seed, size_t prefix_size) : random_(seed), prefix_size_(prefix_size) {}

  // Mutates the input in place (the buffer holds max_size bytes) and returns its new size.
  size_t mutate(uint8_t* data, size_t size, size_t max_size) {
    if (plain_mutation_only() || size < prefix_size_ + format::kFileHeaderSize || random_.one_in(8))
      return mutate_bytes(data, size, max_size);
    if (prefix_size_ > 0 && random_.one_in(16)) {
      mutate_prefix(data);
      return size;
    }
    const ChunkLayout layout = split_chunks(data + prefix_size_, size - prefix_size_);
    learn_header_values(layout);
    for (int attempt = 0; attempt < 4; ++attempt) {
      ChunkLayout edited = layout;
      const size_t count = random_.one_in(4) ? 2 + random_.below(2) : 1;
      bool changed = false;
      for (size_t i = 0; i < count; ++i) changed |= mutate_layout(edited);
      if (!changed) continue;
      const std::vector<uint8_t> file = join_chunks(edited);
      if (prefix_size_ + file.size() > max_size) continue;
      std::memcpy(data + prefix_size_, file.data(), file.size());
      return prefix_size_ + file.size();
    }
    return mutate_bytes(data, size, max_size);
  }

  // Combines two inputs chunk-wise (or block-wise) into `out`; 0 if the result does not fit.
  size_t cross_over(const uint8_t* a, size_t a_size, const uint8_t* b, size_t b_size, uint8_t* out, size_t max_out) {
    const size_t min_size = prefix_size_ + format::kFileHeaderSize;
    if (plain_mutation_only() || a_size < min_size || b_size < min_size)
      return splice_bytes(a, a_size, b, b_size, out, max_out);
    ChunkLayout first = split_chunks(a + prefix_size_, a_size - prefix_size_);
    const ChunkLayout second = split_chunks(b + prefix_size_, b_size - prefix_size_);
    if (first.chunks.empty() || second.chunks.empty()) return splice_bytes(a, a_size, b, b_size, out, max_out);
    std::vector<ChunkRecord>& mine = first.chunks;
    const std::vector<ChunkRecord>& theirs = second.chunks;
    switch (random_.below(4)) {
      case 0: {  // a chunk of A replaced by one of B, of the same type if B has one
        ChunkRecord& target = mine[random_.below(mine.size())];
        std::vector<size_t> same;
        for (size_t i = 0; i < theirs.size(); ++i)
          if (theirs[i].type == target.type) same.push_back(i);
        target = theirs[same.empty() ? random_.below(theirs.size()) : same[random_.below(same.size())]];
        break;
      }
      case 1: {  // A's first chunks, then B's last ones
        mine.resize(random_.below(mine.size() + 1));
        mine.insert(mine.end(), theirs.begin() + ptrdiff_t(random_.below(theirs.size())), theirs.end());
        first.tail = second.tail;
        break;
      }
      case 2:  // a chunk of B inserted into A
        mine.insert(mine.begin() + ptrdiff_t(random_.below(mine.size() + 1)), theirs[random_.below(theirs.size())]);
        break;
      default:
        if (!cross_over_block(first, second)) return 0;
        break;
    }
    const std::vector<uint8_t> file = join_chunks(first);
    if (prefix_size_ + file.size() > max_out) return 0;
    std::memcpy(out, random_.one_in(4) ? b : a, prefix_size_);
    std::memcpy(out + prefix_size_, file.data(), file.size());
    return prefix_size_ + file.size();
  }

 private:
  // libFuzzer's byte mutations on the whole input, then (mostly) the CRC repair, so that most
  // mutants reach the parsers and a few keep exercising the CRC check.
  size_t mutate_bytes(uint8_t* data, size_t size, size_t max_size) {
    const size_t new_size = LLVMFuzzerMutate(data, size, max_size);
    if (new_size > prefix_size_ && !random_.one_in(8)) repair_stream(data, new_size);
    return new_size;
  }

  void repair_stream(uint8_t* data, size_t size) {
    std::vector<uint8_t> stream(data + prefix_size_, data + size);
    if (repair_chunk_crcs(stream)) std::memcpy(data + prefix_size_, stream.data(), stream.size());
  }

  size_t splice_bytes(const uint8_t* a, size_t a_size, const uint8_t* b, size_t b_size, uint8_t* out, size_t max_out) {
    const size_t head = std::min(random_.below(a_size + 1), max_out);
    std::memcpy(out, a, head);
    const size_t from = random_.below(b_size + 1);
    const size_t rest = std::min(b_size - from, max_out - head);
    std::memcpy(out + head, b + from, rest);
    if (head + rest > prefix_size_ && !random_.one_in(8)) repair_stream(out, head + rest);
    return head + rest;
  }

  // The decoder target's seed bytes: its piece sizes, push order (top bit) and seek frame.
  void mutate_prefix(uint8_t* data) {
    switch (random_.below(3)) {
      case 0:
        data[prefix_size_ - 1] ^= 0x80;
        break;
      case 1:
        data[random_.below(prefix_size_)] = uint8_t(random_.next());
        break;
      default:
        for (size_t i = 0; i < prefix_size_; ++i) data[i] = uint8_t(random_.next());
        break;
    }
  }

  // Values worth trying that depend on the file: SEQH's counts, and their edges.
  void learn_header_values(const ChunkLayout& layout) {
    header_values_.clear();
    frame_count_ = 0;
    for (const ChunkRecord& chunk : layout.chunks) {
      if (chunk.type != format::kSequenceHeaderChunk || chunk.payload.size() < 24) continue;
      frame_count_ = load_le32(chunk.payload.data() + 8);
      for (size_t at : {0, 4, 8, 20}) {
        const uint64_t n = load_le32(chunk.payload.data() + at);
        for (uint64_t v : {n - 1, n, n + 1, 3 * n, 2 * n, 2 * n - 1}) header_values_.push_back(v);
      }
      return;
    }
  }

  uint64_t interesting_value() {
    const size_t roll = random_.below(10);
    if (roll < 7 || (roll < 9 && header_values_.empty())) return random_.pick(kExtremeVarints);
    if (roll < 9) return header_values_[random_.below(header_values_.size())];
    const uint64_t power = 1ull << random_.below(64);
    return power + uint64_t(random_.below(3)) - 1;
  }

  bool mutate_layout(ChunkLayout& layout) {
    const size_t roll = random_.below(100);
    if (roll < 12) return mutate_chunk_sequence(layout);
    if (roll < 20) return mutate_header(layout);
    if (roll < 35) return mutate_payload_field(layout);
    return mutate_block(layout) || mutate_payload_field(layout);
  }

  bool mutate_chunk_sequence(ChunkLayout& layout) {
    static constexpr uint32_t kTypes[] = {format::kSequenceHeaderChunk,
                                          format::kConnectivityChunk,
                                          format::kKeyFrameConnectivityChunk,
                                          format::kKeyFrameChunk,
                                          format::kResidualModesChunk,
                                          format::kIntermediateFrameChunk,
                                          format::kIntermediateGopChunk,  // a GOP's intermediate frames (1.6)
                                          format::kFinalChunk,
                                          format::fourcc('T', 'E', 'X', 'C'),  // texture coordinates (1.5)
                                          format::fourcc('s', 'i', 'd', 'x'),
                                          format::fourcc('Z', 'Z', 'Z', 'Z'),
                                          format::fourcc('z', 'z', 'z', 'z')};
    std::vector<ChunkRecord>& chunks = layout.chunks;
    const size_t n = chunks.size();
    const size_t i = random_.below(n), j = random_.below(n);
    switch (random_.below(7)) {
      case 0:
        if (n == 0) return false;
        chunks.erase(chunks.begin() + ptrdiff_t(i));
        return true;
      case 1: {
        if (n == 0) return false;
        const ChunkRecord copy = chunks[i];
        chunks.insert(chunks.begin() + ptrdiff_t(random_.below(n + 1)), copy);
        return true;
      }
      case 2:
        if (i == j) return false;
        std::swap(chunks[i], chunks[j]);
        return true;
      case 3: {
        if (i == j) return false;
        ChunkRecord moved = std::move(chunks[i]);
        chunks.erase(chunks.begin() + ptrdiff_t(i));
        chunks.insert(chunks.begin() + ptrdiff_t(j), std::move(moved));
        return true;
      }
      case 4:
        if (n == 0) return false;
        chunks[i].type = random_.pick(kTypes);
        return true;
      case 5: {  // the stream ends inside chunk i
        if (n == 0) return false;
        ChunkLayout cut;
        cut.chunks.push_back(chunks[i]);
        std::vector<uint8_t> bytes = join_chunks(cut);
        bytes.resize(random_.below(bytes.size()));
        chunks.resize(i);
        layout.tail = std::move(bytes);
        return true;
      }
      default: {  // a new short chunk
        ChunkRecord chunk;
        chunk.type = random_.pick(kTypes);
        chunk.payload.resize(random_.below(17));
        for (uint8_t& b : chunk.payload) b = uint8_t(random_.next());
        chunks.insert(chunks.begin() + ptrdiff_t(random_.below(n + 1)), std::move(chunk));
        return true;
      }
    }
  }

  // The file header's version, or one of SEQH's fields, set to an edge value.
  bool mutate_header(ChunkLayout& layout) {
    ChunkRecord* header = nullptr;
    for (ChunkRecord& chunk : layout.chunks)
      if (chunk.type == format::kSequenceHeaderChunk && chunk.payload.size() == 36) header = &chunk;
    if (header == nullptr || random_.one_in(6)) {
      if (layout.header.size() != format::kFileHeaderSize) return false;
      static constexpr uint16_t kVersions[] = {0, 1, 2, 3, 4, 0x7FFF, 0xFFFF};
      const size_t at = random_.one_in(4) ? 8 : 10;  // major or minor version
      const uint16_t v = random_.pick(kVersions);
      layout.header[at] = uint8_t(v);
      layout.header[at + 1] = uint8_t(v >> 8);
      return true;
    }
    uint8_t* p = header->payload.data();
    switch (random_.below(8)) {
      case 0:
      case 1:
      case 2: {  // vertex, face, frame, GOP or cluster count
        static constexpr size_t kCounts[] = {0, 4, 8, 16, 20};
        static constexpr uint32_t kEdges[] = {
            0,          1,         2, 3, 1u << 16, (1u << 16) + 1, 1u << 24, (1u << 24) + 1, 1u << 25, (1u << 25) + 1,
            0x7FFFFFFF, 0xFFFFFFFF};
        uint8_t* field = p + random_.pick(kCounts);
        const uint32_t now = load_le32(field);
        const uint32_t nearby[] = {now - 1, now + 1, now * 2, now / 2};
        store_le32(field, random_.one_in(2) ? random_.pick(kEdges) : random_.pick(nearby));
        return true;
      }
      case 3: {  // frames per second
        const float kRates[] = {0.0f,
                                -0.0f,
                                -30.0f,
                                std::numeric_limits<float>::quiet_NaN(),
                                std::numeric_limits<float>::infinity(),
                                std::numeric_limits<float>::denorm_min(),
                                std::numeric_limits<float>::max()};
        const float rate = random_.pick(kRates);
        std::memcpy(p + 12, &rate, 4);
        return true;
      }
      case 4: {  // key_frame_qp, matrix_step_log2
        static constexpr uint8_t kBytes[] = {0, 1, 29, 30, 31, 32, 63, 64, 255};
        p[24 + random_.below(2)] = random_.pick(kBytes);
        return true;
      }
      case 5:  // reserved
        p[26 + random_.below(2)] = uint8_t(1u << random_.below(8));
        return true;
      default: {  // anchor step
        double step = 0;
        std::memcpy(&step, p + 28, 8);
        const double kSteps[] = {0.0,
                                 -step,
                                 std::numeric_limits<double>::quiet_NaN(),
                                 std::numeric_limits<double>::infinity(),
                                 std::numeric_limits<double>::denorm_min(),
                                 1e-300,
                                 1e-20,
                                 1e20,
                                 1e300,
                                 std::numeric_limits<double>::max(),
                                 step * 1e-6,
                                 step * 1e6,
                                 step * 0.5,
                                 step * 2};
        step = random_.pick(kSteps);
        std::memcpy(p + 28, &step, 8);
        return true;
      }
    }
  }

  // A payload offset outside its zstd frames (or its end): where fixed fields and varints are.
  size_t field_offset(const std::vector<uint8_t>& payload, const std::vector<BlockSpan>& blocks) {
    size_t at = 0;
    for (int attempt = 0; attempt < 8; ++attempt) {
      at = random_.below(payload.size() + 1);
      bool inside = false;
      for (const BlockSpan& block : blocks) inside |= at > block.frame_at && at < block.frame_at + block.frame_size;
      if (!inside) break;
    }
    return at;
  }

  bool mutate_payload_field(ChunkLayout& layout) {
    if (layout.chunks.empty()) return false;
    ChunkRecord& chunk = layout.chunks[random_.below(layout.chunks.size())];
    std::vector<uint8_t>& p = chunk.payload;
    const bool frame_chunk = chunk.type == format::kKeyFrameChunk || chunk.type == format::kIntermediateFrameChunk ||
                             chunk.type == format::kIntermediateGopChunk || chunk.type == format::kResidualModesChunk;
    switch (random_.below(8)) {
      case 0:  // frame index
        if (frame_chunk && p.size() >= 4) {
          const uint32_t now = load_le32(p.data());
          const uint32_t values[] = {now - 1, now + 1, now + 2, 0, frame_count_ - 1, frame_count_, 0xFFFFFFFF};
          store_le32(p.data(), random_.pick(values));
          return true;
        }
        break;
      case 1:  // flags
        if (frame_chunk && chunk.type != format::kResidualModesChunk && p.size() >= 5) {
          p[4] ^= uint8_t(1u << random_.below(8));
          return true;
        }
        break;
      case 2:
        if (chunk.type == format::kKeyFrameChunk && mutate_draco_mesh(p)) return true;
        break;
      case 6: {
        const size_t size = p.size();
        p.resize(size + 64 + size / 2);
        p.resize(LLVMFuzzerMutate(p.data(), size, p.size()));
        return true;
      }
      case 7:
        if (p.empty()) return false;
        if (random_.one_in(2)) {
          p.resize(random_.below(p.size()));
        } else {
          const size_t from = random_.below(p.size());
          p.erase(p.begin() + ptrdiff_t(from), p.begin() + ptrdiff_t(from + 1 + random_.below(p.size() - from)));
        }
        return true;
      default:
        break;
    }
    // A varint field replaced by an edge value, or one inserted.
    const std::vector<BlockSpan> blocks = find_blocks(p);
    const size_t at = field_offset(p, blocks);
    size_t end = at;
    if (random_.below(3) != 0) {
      while (end < p.size() && (p[end] & 0x80) != 0 && end - at < 10) ++end;
      if (end < p.size()) ++end;
    }
    const std::vector<uint8_t> field = encode_varint(random_, interesting_value(), !random_.one_in(5));
    p.insert(p.erase(p.begin() + ptrdiff_t(at), p.begin() + ptrdiff_t(end)), field.begin(), field.end());
    return true;
  }

  // KEYF: frame_index u32, flags u8, then the Draco mesh behind its size varint. The mesh's bytes
  // mutated, with its size varint rewritten to match.
  bool mutate_draco_mesh(std::vector<uint8_t>& p) {
    size_t end = 5;
    while (end < p.size() && (p[end] & 0x80) != 0 && end - 5 < 10) ++end;
    if (end >= p.size()) return false;
    ++end;
    const uint64_t size = varint_value(p, 5, end);
    if (size > p.size() - end) return false;
    std::vector<uint8_t> mesh(p.begin() + ptrdiff_t(end), p.begin() + ptrdiff_t(end + size));
    const size_t mesh_size = mesh.size();
    mesh.resize(mesh_size + 32);
    mesh.resize(LLVMFuzzerMutate(mesh.data(), mesh_size, mesh.size()));
    std::vector<uint8_t> field;
    append_varint(field, mesh.size());
    field.insert(field.end(), mesh.begin(), mesh.end());
    p.insert(p.erase(p.begin() + 5, p.begin() + ptrdiff_t(end + size)), field.begin(), field.end());
    return true;
  }

  struct BlockRef {
    size_t chunk;
    BlockSpan span;
  };

  // One block of the file: a chunk type first (so that a file's single CONN block is as likely as
  // its many INTF blocks), then a chunk of that type, then one of its blocks.
  bool pick_block(const ChunkLayout& layout, BlockRef& ref) {
    std::vector<uint32_t> types;
    std::vector<std::vector<BlockRef>> by_type;
    for (size_t c = 0; c < layout.chunks.size(); ++c) {
      const std::vector<BlockSpan> spans = find_blocks(layout.chunks[c].payload);
      if (spans.empty()) continue;
      size_t t = 0;
      while (t < types.size() && types[t] != layout.chunks[c].type) ++t;
      if (t == types.size()) {
        types.push_back(layout.chunks[c].type);
        by_type.emplace_back();
      }
      // Chunks of a type get an equal chance whatever their block count: one entry per chunk,
      // its block picked below.
      by_type[t].push_back({c, spans[random_.below(spans.size())]});
    }
    if (types.empty()) return false;
    const std::vector<BlockRef>& refs = by_type[random_.below(types.size())];
    ref = refs[random_.below(refs.size())];
    return true;
  }

  static constexpr size_t kMaxContent = size_t(1) << 20;  // the targets' chunk size limit

  bool mutate_block(ChunkLayout& layout) {
    BlockRef ref;
    if (!pick_block(layout, ref)) return false;
    std::vector<uint8_t>& payload = layout.chunks[ref.chunk].payload;
    std::vector<uint8_t> content;
    if (!decompress_block(payload, ref.span, kMaxContent, content)) return false;
    BlockRef donor;
    std::vector<uint8_t> donated;
    if (random_.one_in(20) && pick_block(layout, donor) &&
        decompress_block(layout.chunks[donor.chunk].payload, donor.span, kMaxContent, donated)) {
      splice(content, donated);
    } else {
      mutate_content(content);
    }
    std::vector<uint8_t> frame;
    if (!compress(content, frame)) return false;
    replace_block(payload, ref.span, frame);
    return true;
  }

  // Another block's content in place of this one, or a piece of it inserted.
  void splice(std::vector<uint8_t>& content, const std::vector<uint8_t>& donated) {
    if (random_.one_in(2)) {
      content = donated;
      return;
    }
    const size_t from = random_.below(donated.size() + 1);
    const size_t length = random_.below(donated.size() - from + 1);
    content.insert(content.begin() + ptrdiff_t(random_.below(content.size() + 1)), donated.begin() + ptrdiff_t(from),
                   donated.begin() + ptrdiff_t(from + length));
  }

  void mutate_content(std::vector<uint8_t>& content) {
    const std::vector<std::pair<size_t, size_t>> ranges = varint_ranges(content);
    const size_t roll = random_.below(100);
    if (ranges.empty() || roll < 10) {  // an edge value inserted between two varints
      const size_t at = ranges.empty() ? content.size() : ranges[random_.below(ranges.size())].first;
      const std::vector<uint8_t> field = encode_varint(random_, interesting_value(), !random_.one_in(4));
      content.insert(content.begin() + ptrdiff_t(at), field.begin(), field.end());
      return;
    }
    const std::pair<size_t, size_t> range = ranges[random_.below(ranges.size())];
    const auto first = content.begin() + ptrdiff_t(range.first);
    const auto last = content.begin() + ptrdiff_t(range.second);
    if (roll < 40) {  // a varint replaced by an edge value, canonical or not
      const std::vector<uint8_t> field = encode_varint(random_, interesting_value(), roll < 30);
      content.insert(content.erase(first, last), field.begin(), field.end());
    } else if (roll < 47) {
      content.erase(first, last);
    } else if (roll < 62) {
      std::vector<uint8_t> field;
      append_varint(field, nudge(random_, varint_value(content, range.first, range.second)));
      content.insert(content.erase(first, last), field.begin(), field.end());
    } else if (roll < 80) {
      const size_t size = content.size();
      content.resize(size + 64 + size / 2);
      content.resize(LLVMFuzzerMutate(content.data(), size, content.size()));
    } else if (roll < 86) {
      content.resize(random_.below(content.size()));
    } else if (roll < 94) {  // a range duplicated, from a varint's start (half the time)
      const size_t from = random_.one_in(2) ? range.first : random_.below(content.size());
      const size_t length = 1 + random_.below(std::min<size_t>(content.size() - from, 64));
      const std::vector<uint8_t> copy(content.begin() + ptrdiff_t(from), content.begin() + ptrdiff_t(from + length));
      const size_t to =
          random_.one_in(2) ? ranges[random_.below(ranges.size())].first : random_.below(content.size() + 1);
      content.insert(content.begin() + ptrdiff_t(to), copy.begin(), copy.end());
    } else {  // a varint repeated, or an unfinished varint at the end
      if (random_.one_in(2)) {
        const std::vector<uint8_t> copy(first, last);
        for (size_t i = 1 + random_.below(8); i > 0; --i) content.insert(content.end(), copy.begin(), copy.end());
      } else {
        content.insert(content.end(), 1 + random_.below(3), uint8_t(0x80 | random_.next()));
      }
    }
  }

  // zstd at a low level. One time in ten the frame breaks a rule of spec §1 on purpose (no content
  // size, bytes after the frame, a second frame) or carries a checksum (allowed).
  bool compress(const std::vector<uint8_t>& content, std::vector<uint8_t>& frame) {
    static ZSTD_CCtx* context = ZSTD_createCCtx();
    ZSTD_CCtx_reset(context, ZSTD_reset_session_and_parameters);
    static constexpr int kLevels[] = {1, 1, 1, 3, -5};
    ZSTD_CCtx_setParameter(context, ZSTD_c_compressionLevel, random_.pick(kLevels));
    const size_t variant = random_.below(40);
    if (variant == 0) ZSTD_CCtx_setParameter(context, ZSTD_c_contentSizeFlag, 0);
    if (variant == 1) ZSTD_CCtx_setParameter(context, ZSTD_c_checksumFlag, 1);
    frame.resize(ZSTD_compressBound(content.size()));
    const size_t size = ZSTD_compress2(context, frame.data(), frame.size(), content.data(), content.size());
    if (ZSTD_isError(size)) return false;
    frame.resize(size);
    if (variant == 2) frame.insert(frame.end(), 1 + random_.below(3), uint8_t(random_.next()));
    if (variant == 3) {
      const std::vector<uint8_t> copy = frame;
      frame.insert(frame.end(), copy.begin(), copy.end());
    }
    return true;
  }

  // A block of A given B's content for one of its blocks.
  bool cross_over_block(ChunkLayout& first, const ChunkLayout& second) {
    BlockRef target, donor;
    if (!pick_block(first, target) || !pick_block(second, donor)) return false;
    std::vector<uint8_t> content;
    if (!decompress_block(second.chunks[donor.chunk].payload, donor.span, kMaxContent, content)) return false;
    std::vector<uint8_t> frame;
    if (!compress(content, frame)) return false;
    replace_block(first.chunks[target.chunk].payload, target.span, frame);
    return true;
  }

  MutationRandom random_;
  size_t prefix_size_;
  std::vector<uint64_t> header_values_;
  uint32_t frame_count_ = 0;
};

// The bodies of LLVMFuzzerCustomMutator and LLVMFuzzerCustomCrossOver for a target whose input is
// `prefix_size` bytes, then an .ltmc stream.
inline size_t mutate_ltmc_input(uint8_t* data, size_t size, size_t max_size, unsigned seed, size_t prefix_size) {
  return StructureMutator(seed, prefix_size).mutate(data, size, max_size);
}

inline size_t cross_over_ltmc_inputs(const uint8_t* a, size_t a_size, const uint8_t* b, size_t b_size, uint8_t* out,
                                     size_t max_out, unsigned seed, size_t prefix_size) {
  return StructureMutator(seed, prefix_size).cross_over(a, a_size, b, b_size, out, max_out);
}

}  // namespace ltmc::fuzz
