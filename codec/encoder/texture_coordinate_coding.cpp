#include "codec/encoder/texture_coordinate_coding.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace ltmc {
namespace {

// A face as its corners from the lowest vertex on, in cyclic order: the same key for the same
// triangle however its corners are rotated.
std::array<uint32_t, 3> cyclic_key(const uint32_t* face) {
  const int r = face[0] <= face[1] && face[0] <= face[2] ? 0 : face[1] <= face[2] ? 1 : 2;
  return {face[r], face[(r + 1) % 3], face[(r + 2) % 3]};
}

}  // namespace

bool code_texture_coordinates(const std::vector<uint32_t>& input_faces, const std::vector<double>& corner_uvs,
                              const std::vector<uint32_t>& file_faces, int bits, format::TextureCoordinatesChunk& chunk,
                              std::string& error) {
  const size_t corners = input_faces.size();
  if (corner_uvs.size() != 2 * corners || file_faces.size() != corners)
    return error = "texture coordinates: not one (u, v) per face corner", false;
  if (bits < 1 || bits > format::kMaxTextureCoordinateBits)
    return error = "texture coordinates: bits must lie in 1 … " + std::to_string(format::kMaxTextureCoordinateBits),
           false;
  double low[2] = {INFINITY, INFINITY}, high[2] = {-INFINITY, -INFINITY};
  for (size_t i = 0; i < corner_uvs.size(); ++i) {
    if (!std::isfinite(corner_uvs[i]))
      return error = "texture coordinates: corner " + std::to_string(i / 2) + " of the first frame is not finite",
             false;
    low[i % 2] = std::min(low[i % 2], corner_uvs[i]);
    high[i % 2] = std::max(high[i % 2], corner_uvs[i]);
  }
  const double largest = std::ldexp(1.0, bits) - 1;
  chunk = {};
  chunk.bits = uint8_t(bits);
  for (int axis = 0; axis < 2; ++axis) {
    chunk.minimum[axis] = low[axis];
    chunk.step[axis] = high[axis] > low[axis] ? (high[axis] - low[axis]) / largest : 1.0;
  }

  // Each file face's input face, and how far its corners are rotated from it.
  std::map<std::array<uint32_t, 3>, std::vector<uint32_t>> faces_by_key;
  for (size_t f = corners / 3; f-- > 0;) faces_by_key[cyclic_key(&input_faces[3 * f])].push_back(uint32_t(f));
  // (vertex, quantised u v) → table entry: TEXC gives each vertex its own entries (one, or more on a seam).
  std::map<std::pair<uint32_t, uint64_t>, uint32_t> entry_of;
  chunk.corners.resize(corners);
  for (size_t j = 0; j < corners / 3; ++j) {
    const uint32_t* face = &file_faces[3 * j];
    auto found = faces_by_key.find(cyclic_key(face));
    if (found == faces_by_key.end() || found->second.empty())
      return error = "texture coordinates: face " + std::to_string(j) + " of the file is not one of the input's", false;
    const uint32_t f = found->second.back();  // the lowest input face left of that key
    found->second.pop_back();
    int rotation = 0;
    while (rotation < 2 &&
           !(input_faces[3 * f + rotation] == face[0] && input_faces[3 * f + (rotation + 1) % 3] == face[1]))
      ++rotation;
    for (int k = 0; k < 3; ++k) {
      const size_t corner = 3 * size_t(f) + (rotation + k) % 3;
      uint32_t q[2];
      for (int axis = 0; axis < 2; ++axis)
        q[axis] =
            uint32_t(std::clamp(std::llround((corner_uvs[2 * corner + axis] - chunk.minimum[axis]) / chunk.step[axis]),
                                0LL, (long long)largest));
      const uint64_t key = uint64_t(q[0]) << 32 | q[1];
      auto [it, added] = entry_of.emplace(std::make_pair(face[k], key), chunk.entry_count());
      if (added) chunk.values.insert(chunk.values.end(), {q[0], q[1]});
      chunk.corners[3 * j + k] = it->second;
    }
  }
  return true;
}

}  // namespace ltmc
