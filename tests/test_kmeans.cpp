#include <catch2/catch.hpp>

#include "codec/kmeans.h"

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
