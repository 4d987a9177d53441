#pragma once
// The order in which a GOP's mode coefficients are sent and predicted (spec §3.3). Each is
// predicted from the coefficients of its neighbours that come before it, so the order decides how
// many a vertex has: in the input's vertex order (formats 1.2–1.6) a vertex whose neighbours all
// come later is predicted as 0, and horse-gallop has 447 such of 8431. A depth-first walk over the
// mesh (1.7, KEYF flag bit 5) gives every vertex but the first of each part an earlier neighbour,
// and its consecutive vertices are neighbours: at the defaults horse-gallop's RMOD takes 10 % fewer
// bytes, elephant-gallop's 17 %.
#include <cstdint>
#include <vector>

namespace ltmc {

// For each vertex, its neighbours (vertices sharing a face with it) of lower index, which the
// decoder has decoded before it: a coefficient is predicted from theirs (spec §3.3). Of the
// vertices renumbered by an order's positions, for CoefficientOrder::earlier.
struct LowerNeighbours {
  std::vector<uint32_t> start;  // vertex_count + 1 offsets into index
  std::vector<uint32_t> index;  // ascending within each vertex
  static LowerNeighbours of(const std::vector<uint32_t>& faces, uint32_t vertex_count);
};

// A coefficient's prediction (spec §3.3): the mean of its lower neighbours' quantised coefficients
// of mode i (q vertex by vertex, `modes` each), rounded half away from zero, in integers.
int64_t predicted_coefficient(const std::vector<int64_t>& q, uint32_t modes, const LowerNeighbours& n, uint32_t v,
                              uint32_t i);

struct CoefficientOrder {
  // Position → vertex; empty: the input's order, position = vertex.
  std::vector<uint32_t> vertex_at;
  // Per position, the positions of the vertex's neighbours that come before it, ascending.
  LowerNeighbours earlier;

  uint32_t vertex_count() const { return uint32_t(earlier.start.size() - 1); }
  uint32_t vertex(uint32_t position) const { return vertex_at.empty() ? position : vertex_at[position]; }

  // The input's order: `earlier` is each vertex's lower neighbours.
  static CoefficientOrder input(const std::vector<uint32_t>& faces, uint32_t vertex_count);
  // The depth-first walk of spec §3.3: from each vertex not yet visited, in ascending order, visit
  // it, then repeatedly the lowest unvisited neighbour of the latest visited vertex that has one.
  // Neighbours share a face (every face of the list, the skipped ones too).
  static CoefficientOrder depth_first(const std::vector<uint32_t>& faces, uint32_t vertex_count);
};

}  // namespace ltmc
