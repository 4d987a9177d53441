#include "format/texture_coordinates_chunk.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <unordered_map>

#include "bitstream/byte_reader.h"
#include "bitstream/byte_writer.h"
#include "format/block_field.h"

namespace ltmc::format {
namespace {

constexpr const char* kChunkName = "texture coordinates";

// The prediction of a table entry made at corner c = 3j + k (spec §3.2a). Across the edge
// opposite the corner, the latest earlier face that has that edge gives a parallelogram: the
// values of its two corners on the edge, less the value of its third. Without one: the face's
// earlier corner (k = 1), the floored mean of its two earlier corners (k = 2), else the corner
// before it in order (0 0 for the first). Encoder and decoder see the same values there.
class Predictor {
 public:
  Predictor(const std::vector<uint32_t>& faces, const std::vector<uint32_t>& corner_values, int bits)
      : faces_(faces), values_(corner_values), largest_((int64_t(1) << bits) - 1) {}

  void predict(size_t c, int64_t prediction[2]) const {
    const size_t j = c / 3, k = c % 3;
    const auto across = opposite_.find(edge(faces_[3 * j + (k + 1) % 3], faces_[3 * j + (k + 2) % 3]));
    for (int axis = 0; axis < 2; ++axis) {
      if (across != opposite_.end()) {
        const size_t o = across->second, first = o - o % 3;
        const int64_t p = int64_t(values_[2 * (first + (o + 1) % 3) + axis]) +
                          values_[2 * (first + (o + 2) % 3) + axis] - values_[2 * o + axis];
        prediction[axis] = std::clamp<int64_t>(p, 0, largest_);
      } else if (k == 2) {
        prediction[axis] = (int64_t(values_[2 * (c - 2) + axis]) + values_[2 * (c - 1) + axis]) >> 1;
      } else if (c > 0) {
        prediction[axis] = values_[2 * (c - 1) + axis];
      } else {
        prediction[axis] = 0;
      }
    }
  }
  // After the last corner of face j: its edges, each with the corner opposite it.
  void face_done(size_t j) {
    for (size_t k = 0; k < 3; ++k)
      opposite_[edge(faces_[3 * j + (k + 1) % 3], faces_[3 * j + (k + 2) % 3])] = uint32_t(3 * j + k);
  }

 private:
  static uint64_t edge(uint32_t a, uint32_t b) { return a < b ? uint64_t(a) << 32 | b : uint64_t(b) << 32 | a; }
  const std::vector<uint32_t>& faces_;
  const std::vector<uint32_t>& values_;  // 2 per corner, filled up to the corner being coded
  const int64_t largest_;
  std::unordered_map<uint64_t, uint32_t> opposite_;  // looked up only; its order never matters
};

}  // namespace

// Corner codes: a corner whose vertex has no entry yet makes a new one and has no code. Any other
// corner has code 0 when it makes a new entry for its vertex (a seam: the vertex takes a second
// coordinate pair), else k ≥ 1 for the k-th entry its vertex made. Without seams every code is 1,
// which zstd codes in a few bytes; the values of new entries are residuals of a prediction from
// the face's corners before them.
std::vector<uint8_t> serialize(const TextureCoordinatesChunk& chunk, const std::vector<uint32_t>& faces) {
  if (faces.size() != chunk.corners.size())
    throw std::invalid_argument("texture coordinates: not one entry per corner");
  ByteWriter codes, residuals;
  std::vector<std::vector<uint32_t>> vertex_entries;  // per vertex: the chunk entries it made, in order
  std::vector<uint32_t> corner_values(2 * chunk.corners.size());
  Predictor predictor(faces, corner_values, chunk.bits);
  uint32_t entry_count = 0;
  for (size_t c = 0; c < chunk.corners.size(); ++c) {
    const uint32_t v = faces[c], entry = chunk.corners[c];
    if (entry >= chunk.entry_count()) throw std::invalid_argument("texture coordinates: corner entry out of range");
    if (v >= vertex_entries.size()) vertex_entries.resize(size_t(v) + 1);
    std::vector<uint32_t>& made = vertex_entries[v];
    size_t k = 0;
    while (k < made.size() && made[k] != entry) ++k;
    corner_values[2 * c] = chunk.values[2 * entry];
    corner_values[2 * c + 1] = chunk.values[2 * entry + 1];
    if (!made.empty()) codes.varint(k < made.size() ? k + 1 : 0);
    if (k == made.size()) {
      made.push_back(entry);
      ++entry_count;
      int64_t prediction[2];
      predictor.predict(c, prediction);
      residuals.svarint(int64_t(corner_values[2 * c]) - prediction[0]);
      residuals.svarint(int64_t(corner_values[2 * c + 1]) - prediction[1]);
    }
    if (c % 3 == 2) predictor.face_done(c / 3);
  }
  ByteWriter w;
  w.u8(0);  // flags: all reserved
  w.u8(chunk.bits);
  w.f64(chunk.minimum[0]);
  w.f64(chunk.minimum[1]);
  w.f64(chunk.step[0]);
  w.f64(chunk.step[1]);
  w.varint(entry_count);
  write_block_field(w, codes.take());
  write_block_field(w, residuals.take());
  return w.take();
}

bool read_texture_coordinates_summary(const std::vector<uint8_t>& payload, uint8_t& bits, uint32_t& entry_count,
                                      std::string& error) {
  ByteReader r(payload.data(), payload.size());
  r.u8();
  bits = r.u8();
  for (int i = 0; i < 4; ++i) r.f64();
  const uint64_t count = r.varint();
  if (!r.ok() || bits < 1 || bits > kMaxTextureCoordinateBits || count == 0 || count > UINT32_MAX)
    return error = std::string(kChunkName) + ": fields cut short or out of range", false;
  entry_count = uint32_t(count);
  return true;
}

bool parse_texture_coordinates(const std::vector<uint8_t>& payload, const std::vector<uint32_t>& faces,
                               uint32_t vertex_count, TextureCoordinatesChunk& chunk, std::string& error) {
  auto fail = [&](const std::string& message) { return error = std::string(kChunkName) + ": " + message, false; };
  ByteReader r(payload.data(), payload.size());
  const uint8_t flags = r.u8();
  chunk.bits = r.u8();
  for (double& m : chunk.minimum) m = r.f64();
  for (double& s : chunk.step) s = r.f64();
  const uint64_t entry_count = r.varint();
  if (!r.ok()) return fail("the chunk ends inside its fields");
  if (flags != 0) return fail("reserved flag bits set");
  if (chunk.bits < 1 || chunk.bits > kMaxTextureCoordinateBits) return fail("bits out of range");
  for (int axis = 0; axis < 2; ++axis)
    if (!std::isfinite(chunk.minimum[axis]) || !std::isfinite(chunk.step[axis]) || !(chunk.step[axis] > 0))
      return fail("minimum or step not finite, or a step not above 0");
  const size_t corner_count = faces.size();
  if (entry_count == 0 || entry_count > corner_count) return fail("table size out of range");

  std::vector<uint8_t> raw_codes, raw_residuals;
  if (!read_block_field(r, kChunkName, "corner", "corner codes", 10 * corner_count, raw_codes, error)) return false;
  if (!read_block_field(r, kChunkName, "value", "values", size_t(20 * entry_count), raw_residuals, error)) return false;
  if (!r.at_end()) return fail("bytes after the last field");
  ByteReader codes(raw_codes.data(), raw_codes.size()), residuals(raw_residuals.data(), raw_residuals.size());
  // Each vertex's entries: the first in first_entry, any more (seams) in more_entries.
  constexpr uint32_t kNone = UINT32_MAX;
  std::vector<uint32_t> first_entry(vertex_count, kNone);
  std::map<uint32_t, std::vector<uint32_t>> more_entries;
  chunk.corners.assign(corner_count, 0);
  chunk.values.assign(size_t(2 * entry_count), 0);
  std::vector<uint32_t> corner_values(2 * corner_count);
  Predictor predictor(faces, corner_values, chunk.bits);
  const int64_t largest = (int64_t(1) << chunk.bits) - 1;
  uint32_t next_entry = 0;
  for (size_t c = 0; c < corner_count; ++c) {
    const uint32_t v = faces[c];
    if (v >= vertex_count) return fail("a face corner past the vertices");
    uint64_t code = 0;
    if (first_entry[v] != kNone) {
      code = codes.varint();
      if (!codes.ok()) return fail("corner block has the wrong length");
    }
    uint32_t entry;
    if (code == 0) {
      if (next_entry == entry_count) return fail("the corners make more table entries than the table holds");
      entry = next_entry++;
      int64_t prediction[2];
      predictor.predict(c, prediction);
      for (int axis = 0; axis < 2; ++axis) {
        const int64_t residual = residuals.svarint();
        if (!residuals.ok()) return fail("value block has the wrong length");
        if (residual < -largest || residual > largest || prediction[axis] + residual < 0 ||
            prediction[axis] + residual > largest)
          return fail("a value out of range");
        chunk.values[2 * size_t(entry) + axis] = uint32_t(prediction[axis] + residual);
      }
      if (first_entry[v] == kNone)
        first_entry[v] = entry;
      else
        more_entries[v].push_back(entry);
    } else {
      auto more = more_entries.find(v);
      const uint64_t made = 1 + (more == more_entries.end() ? 0 : more->second.size());
      if (code > made) return fail("a corner names an entry its vertex does not have");
      entry = code == 1 ? first_entry[v] : more->second[size_t(code - 2)];
    }
    chunk.corners[c] = entry;
    corner_values[2 * c] = chunk.values[2 * size_t(entry)];
    corner_values[2 * c + 1] = chunk.values[2 * size_t(entry) + 1];
    if (c % 3 == 2) predictor.face_done(c / 3);
  }
  if (!codes.at_end()) return fail("corner block has the wrong length");
  if (!residuals.at_end()) return fail("value block has the wrong length");
  if (next_entry != entry_count) return fail("the corners make fewer table entries than the table holds");
  return true;
}

}  // namespace ltmc::format
