#include "codec/common/coefficient_order.h"

#include <algorithm>
#include <cstdint>

namespace ltmc {

// The neighbours' mean, rounded half away from zero, in integers so that every decoder forms the
// same prediction.
int64_t predicted_coefficient(const std::vector<int64_t>& q, uint32_t modes, const LowerNeighbours& n, uint32_t v, uint32_t i) {
  const uint32_t begin = n.start[v], end = n.start[v + 1];
  if (begin == end) return 0;
  // |q| ≤ 2^40 and a vertex may have up to 2^25 neighbours: the sum needs more than 64 bits.
  __int128 sum = 0;
  for (uint32_t e = begin; e < end; ++e) sum += q[size_t(n.index[e]) * modes + i];
  const __int128 count = end - begin;
  if (sum > -(__int128(1) << 62) && sum < (__int128(1) << 62)) {  // as always in practice: a 64-bit division,
    const int64_t s = int64_t(sum), c = int64_t(count);           // far cheaper than a 128-bit one, same result
    return s >= 0 ? (s + c / 2) / c : -((-s + c / 2) / c);
  }
  return int64_t(sum >= 0 ? (sum + count / 2) / count : -((-sum + count / 2) / count));
}

LowerNeighbours LowerNeighbours::of(const std::vector<uint32_t>& faces, uint32_t vertex_count) {
  // Each corner pair once per face, as (higher, lower); sorted and deduplicated.
  std::vector<uint64_t> pairs;
  pairs.reserve(faces.size() * 2);
  for (size_t f = 0; f + 2 < faces.size(); f += 3)
    for (int c = 0; c < 3; ++c) {
      uint32_t a = faces[f + c], b = faces[f + (c + 1) % 3];
      if (a == b || a >= vertex_count || b >= vertex_count) continue;
      pairs.push_back(uint64_t(std::max(a, b)) << 32 | std::min(a, b));
    }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  LowerNeighbours n;
  n.start.assign(size_t(vertex_count) + 1, 0);
  n.index.reserve(pairs.size());
  for (uint64_t p : pairs) {
    ++n.start[(p >> 32) + 1];
    n.index.push_back(uint32_t(p));
  }
  for (uint32_t v = 0; v < vertex_count; ++v) n.start[v + 1] += n.start[v];
  return n;
}

CoefficientOrder CoefficientOrder::input(const std::vector<uint32_t>& faces, uint32_t vertex_count) {
  CoefficientOrder order;
  order.earlier = LowerNeighbours::of(faces, vertex_count);
  return order;
}

CoefficientOrder CoefficientOrder::depth_first(const std::vector<uint32_t>& faces, uint32_t vertex_count) {
  // Every vertex's neighbours, ascending: the lower ones and, from them, the higher ones.
  const LowerNeighbours lower = LowerNeighbours::of(faces, vertex_count);
  std::vector<uint32_t> start(size_t(vertex_count) + 1, 0);
  for (uint32_t v = 0; v < vertex_count; ++v) {
    start[v + 1] += lower.start[v + 1] - lower.start[v];
    for (uint32_t e = lower.start[v]; e < lower.start[v + 1]; ++e) ++start[lower.index[e] + 1];
  }
  for (uint32_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  std::vector<uint32_t> neighbours(start.back());
  std::vector<uint32_t> filled(start.begin(), start.end() - 1);
  for (uint32_t v = 0; v < vertex_count; ++v)  // v's lower ones first, then (v ascending) its higher ones
    for (uint32_t e = lower.start[v]; e < lower.start[v + 1]; ++e) neighbours[filled[v]++] = lower.index[e];
  for (uint32_t v = 0; v < vertex_count; ++v)
    for (uint32_t e = lower.start[v]; e < lower.start[v + 1]; ++e) neighbours[filled[lower.index[e]]++] = v;

  // The walk: a stack of visited vertices, each with a cursor to its next neighbour to look at.
  // Neighbours before the cursor are visited, so each list is read once: O(V + E).
  CoefficientOrder order;
  order.vertex_at.reserve(vertex_count);
  std::vector<uint32_t> position(vertex_count, UINT32_MAX);
  std::vector<uint32_t> cursor(start.begin(), start.end() - 1);
  std::vector<uint32_t> stack;
  auto visit = [&](uint32_t v) {
    position[v] = uint32_t(order.vertex_at.size());
    order.vertex_at.push_back(v);
    stack.push_back(v);
  };
  for (uint32_t root = 0; root < vertex_count; ++root) {
    if (position[root] != UINT32_MAX) continue;
    visit(root);
    while (!stack.empty()) {
      const uint32_t v = stack.back();
      while (cursor[v] < start[v + 1] && position[neighbours[cursor[v]]] != UINT32_MAX) ++cursor[v];
      if (cursor[v] == start[v + 1])
        stack.pop_back();
      else
        visit(neighbours[cursor[v]]);
    }
  }
  // The faces in positions: a vertex's earlier neighbours are then its lower ones there.
  std::vector<uint32_t> relabelled(faces.size());
  for (size_t i = 0; i < faces.size(); ++i)
    relabelled[i] = faces[i] < vertex_count ? position[faces[i]] : faces[i];
  order.earlier = LowerNeighbours::of(relabelled, vertex_count);
  return order;
}

}  // namespace ltmc
