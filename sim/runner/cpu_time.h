// The CPU time a thread has used, to report where a run's cost went.
#pragma once

#include <time.h>

namespace spmtwin::sim {

// The CPU time (user and system) of the calling thread, s.
inline double ThreadCpuSeconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

}  // namespace spmtwin::sim
