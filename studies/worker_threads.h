// The studies' worker pool: `jobs` threads (at least one) each running `work` until it
// returns (the work takes its next item itself), joined before this returns.
#pragma once

#include <algorithm>
#include <thread>
#include <vector>

namespace spmtwin::studies {

template <typename Work>
void RunOnThreads(int jobs, Work work) {
  std::vector<std::thread> threads;
  for (int j = 0; j < std::max(1, jobs); ++j) threads.emplace_back(work);
  for (std::thread& t : threads) t.join();
}

}  // namespace spmtwin::studies
