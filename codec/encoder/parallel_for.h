#pragma once
// Work inside one GOP shared out over a few threads (issue 24): a loop over items whose results
// are written per item, so that they do not depend on which thread took which item or on how
// many threads there are. No pool: each call starts its threads and joins them, which costs tens
// of microseconds, and every loop it is used for takes milliseconds at least.
#include <cstddef>
#include <cstdint>
#include <functional>

namespace ltmc {

// Calls body(i) for every i in [0, count), on up to `threads` threads (the caller's among them),
// and returns when all calls have. Items are taken in ascending order, one at a time. The body
// must write only what item i owns. An exception thrown by a body is rethrown here (the first one
// caught) once every thread has stopped.
void parallel_for(size_t count, uint32_t threads, const std::function<void(size_t)>& body);

// The threads each of `tasks` tasks run at once may use inside them, out of `threads`: at least 1.
inline uint32_t threads_per_task(uint32_t threads, size_t tasks) {
  if (tasks <= 1) return threads < 1 ? 1 : threads;
  const size_t share = threads / tasks;
  return share < 1 ? 1 : uint32_t(share);
}

}  // namespace ltmc
