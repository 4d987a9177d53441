#pragma once
// Where the reconstruction is pinned. The solve only knows each face's transform, so every
// connected part needs one vertex held at a stored position; more anchors, well spread, also stop
// the low-frequency drift that the KG error punishes most.
#include <cstdint>
#include <vector>

namespace ltmc {

// Chooses anchors on a key frame, returned ascending:
//  - every vertex that no used face touches (its position could not be solved for);
//  - one per connected part of the used faces (its vertex nearest the part's centroid);
//  - one per open boundary loop that has none yet (up to 64 loops, largest first);
//  - then `extra` more by farthest-point sampling over all vertices, to spread them.
std::vector<uint32_t> choose_anchors(const std::vector<double>& positions, const std::vector<uint32_t>& faces,
                                     const std::vector<uint8_t>& face_used, uint32_t extra);

}  // namespace ltmc
