#pragma once
// The order in which a mesh's vertices are eliminated when a key frame's system is factored: it
// decides how much the factor fills in, so the factorisation's time and memory and each frame's
// solve, which reads the factor twice.
#include <cstdint>
#include <vector>

namespace ltmc {

// Meshes of at least this many vertices are ordered by nested dissection of their faces' graph
// (METIS), which CHOLMOD's own choice for a system passes over for minimum degree (AMD). On
// elephant-gallop midpoint-subdivided twice, 677 k vertices, nested dissection leaves 25 % fewer
// entries in L (30.5 M against 40.6 M: each frame's solve reads L twice) and takes half the
// flops to factor (3.2 s against 7.0 s), but computing it takes 3.5-4 s, against AMD's 0.4 s:
// it pays from the second factorisation on. At 169 k it saves 0.1 s a factorisation and 13 % of
// L for METIS's 0.75 s; at 42 k it changes nothing (tests/bench/factorisation.sh).
constexpr uint32_t kNestedDissectionVertices = 250000;

// A fill-reducing order of a mesh's vertices from its faces alone, so that every key frame's
// system (whatever its anchors and degenerate faces) is ordered alike, and the same in any
// decoder, whatever it decoded before: each system takes its free vertices in this order
// (ReconstructionSystem::order_by). Nested dissection (METIS, through CHOLMOD) for meshes of at least
// kNestedDissectionVertices vertices; empty below that, and in builds without CHOLMOD, where the
// library orders each system itself.
std::vector<uint32_t> fill_reducing_vertex_order(const std::vector<uint32_t>& faces, uint32_t vertex_count);
// The nested dissection itself (vertex_order_cholmod.cpp, in CHOLMOD builds only).
std::vector<uint32_t> cholmod_vertex_order(const std::vector<uint32_t>& faces, uint32_t vertex_count);

}  // namespace ltmc
