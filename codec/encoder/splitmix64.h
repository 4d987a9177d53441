#pragma once
// splitmix64: a tiny generator whose output is the same on every platform (std:: distributions
// are not), so that k-means seeding and the fuzz targets' choices repeat exactly.
#include <cstdint>

namespace ltmc {

inline uint64_t splitmix64_next(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace ltmc
