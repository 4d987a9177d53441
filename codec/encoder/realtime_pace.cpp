#include "codec/encoder/realtime_pace.h"

#include <algorithm>

namespace ltmc {

RealtimePace::RealtimePace(double frames_per_second, uint32_t coders)
    : frames_per_second_(frames_per_second), coders_(std::max<uint32_t>(1, coders)) {}

SearchPlan RealtimePace::next_plan() const { return SearchPlan{effort_, last_choice_}; }

double RealtimePace::budget_seconds(uint32_t frames) const { return double(frames) * coders_ / frames_per_second_; }

void RealtimePace::record(uint32_t frames, double thread_seconds, SearchEffort effort,
                          const std::optional<TargetChoice>& choice) {
  if (choice) last_choice_ = choice;
  // GOPs are coded at once, so one may finish after a later one that already moved the effort:
  // each steps from the effort it was coded with.
  const double budget = budget_seconds(frames);
  int next = int(effort);
  if (thread_seconds > budget)
    next += thread_seconds > kFarOver * budget ? 2 : 1;
  else if (thread_seconds < kStepUpShare * budget)
    next -= 1;
  effort_ = SearchEffort(std::clamp(next, int(SearchEffort::kFull), kSearchEffortCount - 1));
}

}  // namespace ltmc
