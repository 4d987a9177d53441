#pragma once
// Disjoint sets of vertices (union-find with path halving): the connected parts of a mesh, for
// choosing one anchor per part and for checking that every part has one. A set's root is its
// lowest vertex, so the roots do not depend on the order of the unions.
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

namespace ltmc {

struct DisjointSets {
  std::vector<uint32_t> parent;
  explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

}  // namespace ltmc
