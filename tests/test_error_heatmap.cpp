// ltmc-eval --heatmap: the colour scale and the choice of frame.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "error_heatmap.h"
#include "mesh_file.h"

using namespace ltmc;

TEST_CASE("heat colours run from blue at 0 to red at 1 and clamp outside", "[heatmap]") {
  uint8_t low[3], high[3], over[3], nan[3];
  app::heat_colour(0, low);
  app::heat_colour(1, high);
  app::heat_colour(7, over);
  app::heat_colour(std::nan(""), nan);
  REQUIRE((low[2] > low[0] && low[2] > low[1]));
  REQUIRE((high[0] > high[1] && high[0] > high[2]));
  REQUIRE(std::equal(high, high + 3, over));
  REQUIRE(std::equal(high, high + 3, nan));  // a broken vertex shows as the worst
}

TEST_CASE("the heatmap shows the frame with the largest error unless one is chosen", "[heatmap]") {
  const std::vector<double> original = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  auto moved = [&](double by) {
    std::vector<double> d = original;
    d[0] += by;
    return d;
  };
  app::ErrorHeatmap worst, chosen(2);
  for (uint32_t t = 0; t < 4; ++t) {
    const double by[] = {0.1, 0.5, 0.2, 0.3};
    worst.offer(t, original, moved(by[t]));
    chosen.offer(t, original, moved(by[t]));
  }
  REQUIRE(worst.frame() == 1);
  REQUIRE(chosen.frame() == 2);

  const std::string path = (std::filesystem::temp_directory_path() / "ltmc_heatmap_test.ply").string();
  REQUIRE(worst.write_ply(path, {0, 1, 2}, 0.25) == Approx(2.0));  // 0.5 of a 0.25 edge
  meshio::MeshData mesh = meshio::read_mesh(path);
  std::remove(path.c_str());
  REQUIRE(mesh.colors.size() == 9);
  uint8_t red[3], blue[3];
  app::heat_colour(1, red);
  app::heat_colour(0, blue);
  REQUIRE(std::equal(red, red + 3, mesh.colors.begin()));        // the moved vertex
  REQUIRE(std::equal(blue, blue + 3, mesh.colors.begin() + 3));  // the others are exact
  REQUIRE(mesh.positions[0] == Approx(0.5));                     // the decoded frame is drawn
}
