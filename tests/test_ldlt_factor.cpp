// The factor's panels (ldlt_factor.h): the solve over them gives the bits of a column-by-column
// solve, whatever the panels' widths and whichever arrays hold the factor.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "codec/common/ldlt_factor.h"

using namespace ltmc;

namespace {

// A unit lower triangular L by columns, made of runs of consecutive columns of random widths (1 to
// 12, so wider than a panel) whose rows below the run are shared, each column of a run also
// holding the rows of the run after it; runs of one column with rows of their own in between. The
// values are random and small enough for the solve to stay finite.
LdltFactor random_factor(uint32_t n, std::mt19937& random) {
  LdltFactor f;
  f.n = n;
  f.column_start.push_back(0);
  std::uniform_int_distribution<uint32_t> width_of(1, 12), count_of(0, 40);
  std::uniform_real_distribution<double> value_of(-0.3, 0.3), diagonal_of(0.5, 2.0);
  for (uint32_t j = 0; j < n;) {
    const uint32_t w = std::min(width_of(random), n - j);
    std::vector<uint32_t> below;  // ascending rows after the run
    for (uint32_t r = j + w; r < n; ++r)
      if (random() % (n - j) < count_of(random)) below.push_back(r);
    for (uint32_t c = 0; c < w; ++c) {
      for (uint32_t r = j + c + 1; r < j + w; ++r) f.row_index.push_back(r), f.value.push_back(value_of(random));
      for (uint32_t r : below) f.row_index.push_back(r), f.value.push_back(value_of(random));
      f.column_start.push_back(uint32_t(f.row_index.size()));
    }
    j += w;
  }
  for (uint32_t j = 0; j < n; ++j) f.diagonal.push_back(diagonal_of(random));
  for (uint32_t k = 0; k < n; ++k) f.permutation.push_back(k);
  std::shuffle(f.permutation.begin(), f.permutation.end(), random);
  return f;
}

// P A Pᵀ = L D Lᵀ solved one column at a time, on the column layout: the reference order of the
// arithmetic (each row's terms in column order forward, each column's rows ascending backward).
void solve_by_columns(const LdltFactor& f, double* b) {
  std::vector<double> y(size_t(f.n) * 3);
  for (uint32_t k = 0; k < f.n; ++k)
    for (int e = 0; e < 3; ++e) y[3 * k + e] = b[3 * size_t(f.permutation[k]) + e];
  for (uint32_t j = 0; j < f.n; ++j) {
    for (uint32_t p = f.column_start[j]; p < f.column_start[j + 1]; ++p)
      for (int e = 0; e < 3; ++e) y[3 * size_t(f.row_index[p]) + e] -= f.value[p] * y[3 * j + e];
    const double inverse = 1.0 / f.diagonal[j];
    for (int e = 0; e < 3; ++e) y[3 * j + e] = y[3 * j + e] * inverse;
  }
  for (uint32_t j = f.n; j-- > 0;)
    for (uint32_t p = f.column_start[j]; p < f.column_start[j + 1]; ++p)
      for (int e = 0; e < 3; ++e) y[3 * j + e] -= f.value[p] * y[3 * size_t(f.row_index[p]) + e];
  for (uint32_t k = 0; k < f.n; ++k)
    for (int e = 0; e < 3; ++e) b[3 * size_t(f.permutation[k]) + e] = y[3 * k + e];
}

}  // namespace

TEST_CASE("the solve over panels gives the bits of a column-by-column solve", "[codec]") {
  std::mt19937 random(20261225);
  for (uint32_t n : {1u, 2u, 7u, 8u, 9u, 40u, 300u, 2000u}) {
    INFO("n " << n);
    const LdltFactor columns = random_factor(n, random);
    LdltFactor panels = columns;
    panels.group_into_panels();
    // Panels of every width up to the limit, none wider, and the column layout gone.
    std::vector<uint32_t> widths(LdltFactor::kMaxPanelWidth + 1, 0);
    for (size_t p = 0; p + 1 < panels.panel_first_column.size(); ++p) {
      const uint32_t w = panels.panel_first_column[p + 1] - panels.panel_first_column[p];
      REQUIRE(w >= 1);
      REQUIRE(w <= LdltFactor::kMaxPanelWidth);
      ++widths[w];
    }
    REQUIRE(panels.panel_first_column.back() == n);
    REQUIRE(panels.panel_value_start.back() == columns.column_start.back());  // every value kept
    REQUIRE(panels.column_start.empty());
    if (n >= 2000)
      for (uint32_t w = 1; w <= LdltFactor::kMaxPanelWidth; ++w) REQUIRE(widths[w] > 0);

    std::uniform_real_distribution<double> value_of(-10, 10);
    std::vector<double> b(size_t(n) * 3);
    for (double& v : b) v = value_of(random);
    std::vector<double> expected = b, got = b, scratch;
    solve_by_columns(columns, expected.data());
    panels.solve3(got.data(), scratch);
    REQUIRE(std::memcmp(expected.data(), got.data(), expected.size() * sizeof(double)) == 0);
    for (double v : got) REQUIRE(std::isfinite(v));
  }
}

TEST_CASE("a factor read in a library's arrays is grouped into panels in place", "[codec]") {
  std::mt19937 random(7);
  const LdltFactor columns = random_factor(500, random);
  // The arrays as a backend hands them over: held by library_storage, read through the pointers.
  auto storage = std::make_shared<std::pair<std::vector<uint32_t>, std::vector<double>>>(columns.row_index, columns.value);
  LdltFactor in_place = columns;
  in_place.row_index.clear(), in_place.value.clear();
  in_place.library_rows = storage->first.data();
  in_place.library_values = storage->second.data();
  in_place.library_storage = storage;
  in_place.group_into_panels();
  LdltFactor owned = columns;
  owned.group_into_panels();
  REQUIRE(in_place.panel_first_column == owned.panel_first_column);
  REQUIRE(std::equal(owned.row_index.begin(), owned.row_index.end(), in_place.rows()));
  REQUIRE(std::equal(owned.value.begin(), owned.value.end(), in_place.values()));
  std::vector<double> b(1500, 1.0), c = b, scratch;
  in_place.solve3(b.data(), scratch);
  solve_by_columns(columns, c.data());
  REQUIRE(std::memcmp(b.data(), c.data(), b.size() * sizeof(double)) == 0);
}
