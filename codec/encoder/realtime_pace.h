#pragma once
// Live encoding that keeps up with its input (ltmc-enc - --realtime FPS): the target search's
// effort for each GOP, from how long the GOPs before took against the time their frames took to
// arrive. With `coders` threads, a GOP of n frames may take n · coders / FPS thread-seconds (its
// seconds times the threads it had): the threads then finish GOPs as fast as the input fills them,
// whether GOPs are coded one at a time on all of them or several at once on one each. The effort is measured wall-clock
// time, so a realtime encode's bytes depend on the machine and its load; every other encode's do not.
#include <cstdint>
#include <optional>

#include "codec/encoder/search_effort.h"

namespace ltmc {

class RealtimePace {
 public:
  // A GOP over its budget moves the effort one step down (two when over this many times the
  // budget); one under kStepUpShare of it one step up, since the step up costs about twice as much
  // (crane at kg=0.5: a 60-frame GOP takes 7.7, 3.9, 2.7 and 1.8 s of one core at the four
  // efforts, on a loaded machine).
  static constexpr double kFarOver = 1.5;
  static constexpr double kStepUpShare = 0.4;
  // The first GOPs, with nothing measured yet (the second starts while the first is coded), start
  // two steps below the full search; the measures then move it.
  static constexpr SearchEffort kFirstEffort = SearchEffort::kStopWhenMet;

  RealtimePace(double frames_per_second, uint32_t coders);

  // The plan for the next GOP to be coded: the effort, and the last choice recorded as its start.
  SearchPlan next_plan() const;
  // The thread-seconds a GOP of `frames` frames may take; on one thread, also the seconds from its
  // last frame's arrival to its output that keep up with the input.
  double budget_seconds(uint32_t frames) const;
  // A GOP coded in `thread_seconds` with `effort`, and what its search chose (nothing without a
  // target).
  void record(uint32_t frames, double thread_seconds, SearchEffort effort, const std::optional<TargetChoice>& choice);

 private:
  double frames_per_second_;
  uint32_t coders_;
  SearchEffort effort_ = kFirstEffort;
  std::optional<TargetChoice> last_choice_;
};

}  // namespace ltmc
