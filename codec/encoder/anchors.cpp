#include "codec/encoder/anchors.h"

#include <algorithm>
#include <array>
#include <limits>
#include <map>
#include <numeric>
#include <utility>

#include "codec/common/disjoint_sets.h"

namespace ltmc {
namespace {

double distance2(const std::vector<double>& p, uint32_t a, uint32_t b) {
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    double d = p[3 * a + k] - p[3 * b + k];
    s += d * d;
  }
  return s;
}

}  // namespace

std::vector<uint32_t> choose_anchors(const std::vector<double>& positions, const std::vector<uint32_t>& faces,
                                     const std::vector<uint8_t>& face_used, uint32_t extra) {
  const uint32_t n = uint32_t(positions.size() / 3);
  const size_t face_count = faces.size() / 3;
  std::vector<uint8_t> is_anchor(n, 0), covered(n, 0);
  DisjointSets parts(n);
  // Undirected edges of the used faces with how many faces hold them: boundary edges are held once.
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> edge_faces;
  for (size_t j = 0; j < face_count; ++j) {
    if (!face_used[j]) continue;
    for (int r = 0; r < 3; ++r) {
      uint32_t a = faces[3 * j + r], b = faces[3 * j + (r + 1) % 3];
      covered[a] = 1;
      parts.unite(a, b);
      ++edge_faces[{std::min(a, b), std::max(a, b)}];
    }
  }
  for (uint32_t v = 0; v < n; ++v)
    if (!covered[v]) is_anchor[v] = 1;

  // One per part: the vertex nearest the part's centroid.
  std::map<uint32_t, std::array<double, 4>> centroid;  // root -> sum x, y, z, count
  for (uint32_t v = 0; v < n; ++v) {
    if (!covered[v]) continue;
    auto& c = centroid[parts.find(v)];
    for (int k = 0; k < 3; ++k) c[k] += positions[3 * v + k];
    c[3] += 1;
  }
  std::map<uint32_t, std::pair<double, uint32_t>> nearest;  // root -> (distance², vertex)
  for (uint32_t v = 0; v < n; ++v) {
    if (!covered[v]) continue;
    uint32_t root = parts.find(v);
    const auto& c = centroid[root];
    double d = 0;
    for (int k = 0; k < 3; ++k) d += (positions[3 * v + k] - c[k] / c[3]) * (positions[3 * v + k] - c[k] / c[3]);
    auto it = nearest.find(root);
    if (it == nearest.end() || d < it->second.first) nearest[root] = {d, v};
  }
  for (const auto& entry : nearest) is_anchor[entry.second.second] = 1;

  // Boundary loops: vertices joined by boundary edges.
  DisjointSets loops(n);
  std::vector<uint8_t> on_boundary(n, 0);
  for (const auto& [edge, count] : edge_faces) {
    if (count != 1) continue;
    on_boundary[edge.first] = on_boundary[edge.second] = 1;
    loops.unite(edge.first, edge.second);
  }
  std::map<uint32_t, std::vector<uint32_t>> loop_vertices;
  for (uint32_t v = 0; v < n; ++v)
    if (on_boundary[v]) loop_vertices[loops.find(v)].push_back(v);
  std::vector<std::vector<uint32_t>> loop_list;
  for (auto& entry : loop_vertices) loop_list.push_back(std::move(entry.second));
  std::stable_sort(loop_list.begin(), loop_list.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  if (loop_list.size() > 64) loop_list.resize(64);

  // Distance from every vertex to the nearest anchor, updated as anchors are added.
  std::vector<double> gap(n, std::numeric_limits<double>::infinity());
  auto add_anchor = [&](uint32_t a) {
    is_anchor[a] = 1;
    for (uint32_t v = 0; v < n; ++v) gap[v] = std::min(gap[v], distance2(positions, v, a));
  };
  for (uint32_t v = 0; v < n; ++v)
    if (is_anchor[v] && covered[v]) add_anchor(v);  // isolated vertices do not pin any surface
  for (const auto& loop : loop_list) {
    if (std::any_of(loop.begin(), loop.end(), [&](uint32_t v) { return is_anchor[v]; })) continue;
    uint32_t best = loop[0];
    for (uint32_t v : loop)
      if (gap[v] > gap[best]) best = v;
    add_anchor(best);
  }
  for (uint32_t e = 0; e < extra; ++e) {
    uint32_t best = n;
    for (uint32_t v = 0; v < n; ++v)
      if (covered[v] && !is_anchor[v] && (best == n || gap[v] > gap[best])) best = v;
    if (best == n || !(gap[best] > 0)) break;
    add_anchor(best);
  }
  std::vector<uint32_t> anchors;
  for (uint32_t v = 0; v < n; ++v)
    if (is_anchor[v]) anchors.push_back(v);
  return anchors;
}

}  // namespace ltmc
