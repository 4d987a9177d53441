#pragma once
// A sparse LDLᵀ factorisation, P A Pᵀ = L D Lᵀ, held in our own arrays whichever library computed
// it, and the solve the decoder runs for every frame. The right-hand side has three values per
// row (x, y, z of one vertex side by side), so every entry of L is read once for all three
// coordinates.
//
// L is kept in panels: runs of consecutive columns whose rows below the run are the same (the
// supernodes of the factor, up to kMaxPanelWidth columns). A panel's rows are stored once and its
// values row by row, so that the solve reads and writes each of those rows once per panel rather
// than once per column: on a large mesh the rows are scattered over more memory than any cache
// holds, and reaching them, not the arithmetic, is what a frame's solve costs. The solve does the
// same arithmetic in the same order as one column at a time, so the frames are the same bits.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace ltmc {

struct LdltFactor {
  // A panel's columns share their rows below it; wider panels would need more registers than
  // an x86-64 core has for the solve's running sums.
  static constexpr uint32_t kMaxPanelWidth = 8;

  uint32_t n = 0;
  // Row k of P A Pᵀ is row permutation[k] of A, whose values solve3 finds at b + 3·permutation[k].
  // A caller may renumber them into a longer b (the reconstruction: A's rows are the free vertices,
  // and b the positions of all of them, anchors' rows left alone).
  std::vector<uint32_t> permutation;
  std::vector<double> diagonal;  // D

  // L by columns, as a backend fills it: column j's rows strictly below the diagonal, ascending,
  // at row_index[column_start[j] .. column_start[j + 1]) with their values (L's diagonal is 1 and
  // not stored). group_into_panels() then rearranges them in place into the panels below and
  // frees column_start.
  std::vector<uint32_t> column_start;  // n + 1 offsets into row_index / value
  std::vector<uint32_t> row_index;
  std::vector<double> value;

  // A factor a library computed may be read in its own arrays instead of being copied into
  // row_index and value: the copy beside the library's factor was the decoder's peak memory.
  // `library_storage` keeps them alive; the two pointers then replace row_index and value.
  std::shared_ptr<const void> library_storage;
  uint32_t* library_rows = nullptr;
  double* library_values = nullptr;
  const uint32_t* rows() const { return library_storage ? library_rows : row_index.data(); }
  const double* values() const { return library_storage ? library_values : value.data(); }

  // Panel p is columns panel_first_column[p] .. panel_first_column[p + 1] - 1 (w of them). Its
  // values start at panel_value_start[p]: first the entries of L within the panel (below its
  // diagonal), column by column, w(w - 1)/2 of them; then, for each row below the panel, that
  // row's w entries in column order. Those rows (ascending) are rows()[panel_row_start[p] ..
  // panel_row_start[p + 1]).
  std::vector<uint32_t> panel_first_column;  // panels + 1
  std::vector<uint32_t> panel_value_start;   // panels + 1
  std::vector<uint32_t> panel_row_start;     // panels + 1

  // Rearranges the column layout into panels, in place: no memory beyond the panels' offsets and
  // one panel's values. Called once, by the backend that filled the columns.
  void group_into_panels();

  // Solves A X = B in place. b holds 3 values per row, at the offsets above. scratch is resized
  // as needed. Needs group_into_panels() done.
  void solve3(double* b, std::vector<double>& scratch) const;

 private:
  uint32_t* mutable_rows() { return library_storage ? library_rows : row_index.data(); }
  double* mutable_values() { return library_storage ? library_values : value.data(); }
};

}  // namespace ltmc
