#pragma once
// A sparse LDLᵀ factorisation, P A Pᵀ = L D Lᵀ, held in our own arrays whichever library computed
// it, and the solve the decoder runs for every frame. The right-hand side has three values per
// row (x, y, z of one vertex side by side), so every entry of L is read once for all three
// coordinates: the solve is bound by reading L, and this reads it a third as often as solving for
// x, y and z one after another.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace ltmc {

struct LdltFactor {
  uint32_t n = 0;
  // Row k of P A Pᵀ is row permutation[k] of A, whose values solve3 finds at b + 3·permutation[k].
  // A caller may renumber them into a longer b (the reconstruction: A's rows are the free vertices,
  // and b the positions of all of them, anchors' rows left alone).
  std::vector<uint32_t> permutation;
  std::vector<uint32_t> column_start;  // n + 1 offsets into row_index / value
  std::vector<uint32_t> row_index;     // strictly below the diagonal, ascending within a column
  std::vector<double> value;           // L's entries (its diagonal is 1 and not stored)
  std::vector<double> diagonal;        // D

  // A factor a library computed may be read in its own arrays instead of being copied into
  // row_index and value: the copy beside the library's factor was the decoder's peak memory.
  // `library_storage` keeps them alive; the two pointers then replace row_index and value.
  std::shared_ptr<const void> library_storage;
  const uint32_t* library_rows = nullptr;
  const double* library_values = nullptr;
  const uint32_t* rows() const { return library_storage ? library_rows : row_index.data(); }
  const double* values() const { return library_storage ? library_values : value.data(); }

  // Solves A X = B in place. b holds 3 values per row, at the offsets above. scratch is resized as needed.
  void solve3(double* b, std::vector<double>& scratch) const;
};

}  // namespace ltmc
