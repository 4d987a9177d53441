// The mode count searches of a target (codec/encoder/mode_count_search.h), against every monotonic
// outcome on small ranges.
#include <catch2/catch.hpp>
#include <set>

#include "codec/encoder/mode_count_search.h"

using namespace ltmc;

TEST_CASE("the mode count search from a hint gives the bisection's answer", "[codec]") {
  for (bool size_target : {false, true})
    for (uint32_t most : {0u, 1u, 2u, 5u, 17u, 64u})
      // The outcome changes at `edge`: a quality is met from `edge` modes on, a size fits up to
      // edge - 1 modes (edge 0: met by all, or fits none; edge most + 1: by none, or fits all).
      for (uint32_t edge = 0; edge <= most + 1; ++edge) {
        auto meets = [&](uint32_t r) { return size_target ? r < edge : r >= edge; };
        uint32_t expected = size_target ? (edge == 0 ? 0 : edge - 1) : std::min(edge, most);
        REQUIRE(choose_mode_count(size_target, most, meets) == expected);
        for (uint32_t hint = 0; hint <= most + 2; ++hint) {
          std::set<uint32_t> looked;  // the target search measures each count once
          auto counted = [&](uint32_t r) {
            REQUIRE(r <= most);
            looked.insert(r);
            return meets(r);
          };
          INFO("size " << size_target << " most " << most << " edge " << edge << " hint " << hint);
          REQUIRE(choose_mode_count_near(size_target, most, hint, counted) == expected);
          // Near the answer, a few counts measured: within one of it, at most four.
          const uint32_t distance = hint > expected ? hint - expected : expected - hint;
          if (distance <= 1 && hint <= most) REQUIRE(looked.size() <= 4);
        }
      }
}
