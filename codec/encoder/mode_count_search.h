#pragma once
// The residual mode count a target search takes at one setting, given whether r modes meet the
// target (a quality reached, or a size not exceeded). Quality grows with r and so do the bytes,
// so the measure is taken as monotonic in r: the fewest modes that meet a quality target (all of
// them if none does), the most that fit a size (none if even that does not).
#include <algorithm>
#include <cstdint>

namespace ltmc {

// Of 0 .. most, by bisection.
template <typename Meets>
uint32_t choose_mode_count(bool size_target, uint32_t most, Meets meets) {
  if (!size_target) {
    if (!meets(most)) return most;
    uint32_t lo = 0, hi = most;  // hi meets it
    while (lo < hi) {
      const uint32_t mid = (lo + hi) / 2;
      if (meets(mid)) hi = mid; else lo = mid + 1;
    }
    return hi;
  }
  if (!meets(0)) return 0;
  uint32_t lo = 0, hi = most;  // lo fits
  while (lo < hi) {
    const uint32_t mid = (lo + hi + 1) / 2;
    if (meets(mid)) lo = mid; else hi = mid - 1;
  }
  return lo;
}

// The same answer, searched from a count near it (another draft's choice): from `hint` outwards
// by doubling steps, towards the side where meets() changes, until it does; then a bisection
// between the last count on the hint's side and the first past it.
template <typename Meets>
uint32_t choose_mode_count_near(bool size_target, uint32_t most, uint32_t hint, Meets meets) {
  hint = std::min(hint, most);
  const bool at_hint = meets(hint);
  // A quality met at the hint may be met with fewer, a size that fits may take more; and the
  // other way round.
  const bool down = at_hint != size_target;
  uint32_t inside = hint, step = 1;  // the last count found with the hint's result
  while (down ? inside > 0 : inside < most) {
    const uint32_t next = down ? (inside > step ? inside - step : 0) : std::min(most, inside + step);
    if (meets(next) != at_hint) {
      // Bracketed: inside and next differ, and so do two neighbours between them.
      uint32_t lo = std::min(inside, next), hi = std::max(inside, next);
      const bool at_lo = meets(lo);
      while (hi - lo > 1) {
        const uint32_t mid = lo + (hi - lo) / 2;
        if (meets(mid) == at_lo) lo = mid; else hi = mid;
      }
      // lo and hi are neighbours that differ: a quality takes the one that meets it (hi), a size
      // the one that fits (lo).
      return size_target ? lo : hi;
    }
    inside = next;
    step *= 2;
  }
  // The hint's result holds to the end: a quality met down to 0 modes (0) or missed up to all
  // (most); a size that fits up to all (most) or does not even with none (0).
  return inside;
}

}  // namespace ltmc
