#pragma once
// How hard a target search tries, for a live encode that must keep up with its input (ltmc-enc
// --realtime, realtime_pace.h): fewer candidates, and a start from the settings a GOP before chose.
// The target itself is never lowered: every effort goes on to finer settings while it is missed.
#include <cstdint>
#include <optional>

namespace ltmc {

// The settings a target search chose for a GOP (its last piece's, if it was split), which the
// next GOP's search may start from.
struct TargetChoice {
  int level = 0;  // the index of its cluster count among the search's levels (target_search.cpp)
  int mode_coefficient_step_log2 = 0;
  uint32_t residual_modes = 0;
  int key_frame_qp = 0;
  uint32_t extra_anchors = 0;
};

// The efforts, from the whole search (what a whole-file encode and a live one without --realtime
// always do, so their bytes never depend on timing) to the fewest candidates.
enum class SearchEffort : int {
  // Two first cluster counts, then on while each is cheaper; the key frame's qp stepped while it
  // pays; three times the anchors.
  kFull = 0,
  // One first cluster count (the start's), then on while each is cheaper; the qp stepped from the
  // start's; the start's anchors, no more.
  kFromStart = 1,
  // As kFromStart, but a target met at the start's count is taken there: other counts are tried
  // only while it is missed (finer for a quality, coarser for a size); and the qp is stepped once
  // each way at most.
  kStopWhenMet = 2,
  // As kStopWhenMet, and the start's key frame qp, not stepped, and only its mode step.
  kFewest = 3,
};
constexpr int kSearchEffortCount = 4;

// One GOP's search: its effort, and the choice it starts from (none for the first GOP, whose
// search then starts where the whole search does).
struct SearchPlan {
  SearchEffort effort = SearchEffort::kFull;
  std::optional<TargetChoice> start;
};

}  // namespace ltmc
