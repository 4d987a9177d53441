#pragma once
// Matching vertices to the points a codec gave back in its own order (Draco reorders, splits and
// drops vertices): for each vertex the nearest point within a radius, found through a grid.
#include <cstdint>
#include <vector>

namespace ltmc {

// positions: 3 per vertex; points: 3 per point (any order). Returns per vertex the nearest point's
// index + 1 within `radius`, or 0 when no point lies that close. Ties go to the lowest point index
// (determinism). Cells are no smaller than the radius, so keep it near the expected distance:
// a radius much larger than the point spacing makes the search slow, never wrong.
std::vector<uint32_t> match_points(const std::vector<double>& positions, const std::vector<float>& points,
                                   double radius);

}  // namespace ltmc
