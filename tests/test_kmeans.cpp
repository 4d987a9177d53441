#include <catch2/catch.hpp>
#include <cmath>

#include "codec/encoder/kmeans.h"
#include "codec/encoder/principal_components.h"

using namespace ltmc;

namespace {

// Three tight groups of 2-D points far apart, interleaved in order.
std::vector<float> three_groups() {
  std::vector<float> p;
  const float centres[3][2] = {{0, 0}, {10, 0}, {0, 10}};
  for (int i = 0; i < 60; ++i) {
    const float* c = centres[i % 3];
    p.push_back(c[0] + 0.01f * float(i % 7));
    p.push_back(c[1] - 0.01f * float(i % 5));
  }
  return p;
}

}  // namespace

TEST_CASE("k-means separates well-separated groups", "[kmeans]") {
  KMeansResult r = kmeans(three_groups(), 2, 3, nullptr, 50, 1);
  REQUIRE(r.k == 3);
  for (size_t i = 3; i < r.labels.size(); ++i) REQUIRE(r.labels[i] == r.labels[i % 3]);
  REQUIRE(r.labels[0] != r.labels[1]);
  REQUIRE(r.labels[1] != r.labels[2]);
  REQUIRE(r.labels[0] != r.labels[2]);
}

TEST_CASE("k-means is deterministic for a fixed seed", "[kmeans]") {
  std::vector<float> p;
  for (int i = 0; i < 500; ++i) p.push_back(float((i * 7919) % 101) * 0.37f);
  KMeansResult a = kmeans(p, 1, 16, nullptr, 30, 42), b = kmeans(p, 1, 16, nullptr, 30, 42);
  REQUIRE(a.labels == b.labels);
  REQUIRE(a.centroids == b.centroids);
}

TEST_CASE("k-means caps k at the number of points and keeps every cluster in use", "[kmeans]") {
  std::vector<float> p = {0, 1, 2, 3, 4};
  KMeansResult r = kmeans(p, 1, 10, nullptr, 20, 3);
  REQUIRE(r.k == 5);
  std::vector<int> seen(5, 0);
  for (uint32_t label : r.labels) seen[label] = 1;
  REQUIRE(std::count(seen.begin(), seen.end(), 1) == 5);
}

TEST_CASE("points in a plane of a 10-dimensional space keep their distances on two principal components", "[kmeans]") {
  // Points p = o + a·u + b·w with orthogonal u, w: projected on two components, every distance stays.
  const size_t dim = 10, n = 500;
  std::vector<float> u(dim), w(dim), points(n * dim);
  for (size_t d = 0; d < dim; ++d) {
    u[d] = (d % 2 ? 1.0f : -1.0f) / std::sqrt(float(dim));
    w[d] = (d < dim / 2 ? 1.0f : -1.0f) / std::sqrt(float(dim));
  }
  for (size_t i = 0; i < n; ++i) {
    float a = float(i % 23) - 11, b = float(i % 17) * 0.5f;
    for (size_t d = 0; d < dim; ++d) points[i * dim + d] = 3.0f + a * u[d] + b * w[d];
  }
  std::vector<float> projected = project_on_principal_components(points, dim, 2, 64);
  REQUIRE(projected.size() == n * 2);
  for (size_t i = 0; i < n; i += 7)
    for (size_t j = i + 1; j < n; j += 11) {
      double full = 0, reduced = 0;
      for (size_t d = 0; d < dim; ++d) full += std::pow(points[i * dim + d] - points[j * dim + d], 2);
      for (size_t d = 0; d < 2; ++d) reduced += std::pow(projected[i * 2 + d] - projected[j * 2 + d], 2);
      REQUIRE(std::sqrt(reduced) == Approx(std::sqrt(full)).margin(1e-3));
    }
  // More components than dimensions: all of them, still the same distances.
  REQUIRE(project_on_principal_components(points, dim, 50).size() == n * dim);
}
