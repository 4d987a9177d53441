#include "codec/common/vertex_map_neighbours.h"

#include <algorithm>
#include <cstdint>

namespace ltmc {
namespace {

// How many earlier input vertices' points give candidates, and how many neighbours of a point are
// looked at: the cap bounds the work per vertex on a hostile mesh (a point with thousands of
// neighbours), and meshes that animate have far fewer (spec §3.3).
constexpr int kRecentVertices = 6;
constexpr uint32_t kNeighbourScan = 32;

// Each point's distinct neighbours (points sharing a face with it, itself excluded), ascending.
struct PointNeighbours {
  std::vector<uint32_t> start;  // point_count + 1 offsets into `list`
  std::vector<uint32_t> list;

  PointNeighbours(const std::vector<uint32_t>& faces, uint32_t point_count) : start(size_t(point_count) + 1, 0) {
    auto each_pair = [&](auto&& visit) {
      for (size_t f = 0; f + 2 < faces.size(); f += 3)
        for (int c = 0; c < 3; ++c) {
          const uint32_t a = faces[f + c], b = faces[f + (c + 1) % 3];
          if (a != b && a < point_count && b < point_count) visit(a, b), visit(b, a);
        }
    };
    each_pair([&](uint32_t a, uint32_t) { ++start[a + 1]; });
    for (uint32_t p = 0; p < point_count; ++p) start[p + 1] += start[p];
    list.resize(start[point_count]);
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    each_pair([&](uint32_t a, uint32_t b) { list[fill[a]++] = b; });
    // Sorted and deduplicated in place, each point's run then moved down to close the gaps.
    uint32_t out = 0;
    for (uint32_t p = 0; p < point_count; ++p) {
      auto first = list.begin() + start[p], last = list.begin() + start[p + 1];
      std::sort(first, last);
      last = std::unique(first, last);
      start[p] = out;
      for (auto it = first; it != last; ++it) list[out++] = *it;
    }
    start[point_count] = out;
    list.resize(out);
  }
  // The first kNeighbourScan neighbours of p.
  const uint32_t* begin(uint32_t p) const { return list.data() + start[p]; }
  const uint32_t* end(uint32_t p) const { return list.data() + std::min(start[p + 1], start[p] + kNeighbourScan); }
};

// The candidate list of spec §3.3 for the next input vertex, given the points of the vertices before
// it. `named` marks the points already taken; `listed` and `shared` are scratch marks per point,
// distinct stamps for each call.
class CandidateLists {
 public:
  CandidateLists(const std::vector<uint32_t>& faces, uint32_t point_count)
      : neighbours_(faces, point_count), named_(point_count, 0), listed_(point_count, 0), shared_(point_count, 0) {}

  // `map` holds the entries of the vertices before `vertex`. The list stops once it holds `enough`
  // points: a decoder needs only those up to its symbol's, mostly among the first few.
  const std::vector<uint32_t>& candidates(const std::vector<uint32_t>& map, size_t vertex,
                                          size_t enough = SIZE_MAX) {
    candidates_up_to(map, vertex, enough);
    return list_;
  }
  void name(uint32_t entry) {
    if (entry != 0) named_[entry - 1] = 1;
  }

 private:
  void candidates_up_to(const std::vector<uint32_t>& map, size_t vertex, size_t enough) {
    ++stamp_;
    list_.clear();
    uint32_t recent[kRecentVertices];
    int recent_count = 0;
    for (size_t j = vertex; j-- > 0 && vertex - j <= kRecentVertices;)
      if (map[j] != 0) recent[recent_count++] = map[j] - 1;
    if (recent_count >= 2) {  // first the points that make a triangle with the last two
      for (const uint32_t* q = neighbours_.begin(recent[1]); q != neighbours_.end(recent[1]); ++q) shared_[*q] = stamp_;
      for (const uint32_t* q = neighbours_.begin(recent[0]); q != neighbours_.end(recent[0]); ++q)
        if (shared_[*q] == stamp_ && add(*q) >= enough) return;
    }
    for (int r = 0; r < recent_count; ++r)
      for (const uint32_t* q = neighbours_.begin(recent[r]); q != neighbours_.end(recent[r]); ++q)
        if (add(*q) >= enough) return;
    if (recent_count >= 1)  // then the second ring of the last point
      for (const uint32_t* q = neighbours_.begin(recent[0]); q != neighbours_.end(recent[0]); ++q)
        for (const uint32_t* t = neighbours_.begin(*q); t != neighbours_.end(*q); ++t)
          if (add(*t) >= enough) return;
  }
  // Appends the point if it may be a candidate; returns the list's length.
  size_t add(uint32_t point) {
    if (named_[point] || listed_[point] == stamp_) return list_.size();
    listed_[point] = stamp_;
    list_.push_back(point);
    return list_.size();
  }

  PointNeighbours neighbours_;
  std::vector<uint8_t> named_;
  std::vector<uint32_t> listed_, shared_;
  uint32_t stamp_ = 0;
  std::vector<uint32_t> list_;
};

}  // namespace

format::VertexMapNeighbourCode code_vertex_map_by_neighbours(const std::vector<uint32_t>& vertex_map,
                                                             const std::vector<uint32_t>& draco_faces,
                                                             uint32_t point_count) {
  format::VertexMapNeighbourCode code;
  code.symbols.reserve(vertex_map.size());
  CandidateLists lists(draco_faces, point_count);
  for (size_t i = 0; i < vertex_map.size(); ++i) {
    const std::vector<uint32_t>& candidates = lists.candidates(vertex_map, i);
    const auto found = vertex_map[i] == 0 ? candidates.end()
                                          : std::find(candidates.begin(), candidates.end(), vertex_map[i] - 1);
    if (found != candidates.end()) {
      code.symbols.push_back(uint32_t(found - candidates.begin()) + 1);
    } else {
      code.symbols.push_back(0);
      code.escapes.push_back(int32_t(int64_t(vertex_map[i]) - (i > 0 ? int64_t(vertex_map[i - 1]) : 0)));
    }
    lists.name(vertex_map[i]);
  }
  return code;
}

bool vertex_map_from_neighbours(const format::VertexMapNeighbourCode& code, const std::vector<uint32_t>& draco_faces,
                                uint32_t point_count, std::vector<uint32_t>& vertex_map, std::string& error) {
  vertex_map.assign(code.symbols.size(), 0);
  CandidateLists lists(draco_faces, point_count);
  size_t escapes = 0;
  for (size_t i = 0; i < vertex_map.size(); ++i) {
    const uint32_t symbol = code.symbols[i];
    int64_t entry;
    if (symbol == 0) {
      if (escapes == code.escapes.size()) return error = "key frame: vertex map has fewer escapes than zero symbols", false;
      entry = (i > 0 ? int64_t(vertex_map[i - 1]) : 0) + code.escapes[escapes++];
      if (entry < 0 || entry > int64_t(point_count)) return error = "key frame: vertex map entry out of range", false;
    } else {
      const std::vector<uint32_t>& candidates = lists.candidates(vertex_map, i, symbol);
      if (symbol > candidates.size()) return error = "key frame: vertex map symbol past its candidate list", false;
      entry = int64_t(candidates[symbol - 1]) + 1;
    }
    vertex_map[i] = uint32_t(entry);
    lists.name(vertex_map[i]);
  }
  if (escapes != code.escapes.size()) return error = "key frame: vertex map has more escapes than zero symbols", false;
  return true;
}

}  // namespace ltmc
