#pragma once
// Wall-clock timing for the benchmarks: the median of several runs, robust to the odd slow one.
#include <algorithm>
#include <chrono>
#include <vector>

namespace impasto::bench {

// Runs fn() `runs` times and returns the median duration in seconds.
template <typename Fn>
double median_seconds(int runs, Fn&& fn) {
  std::vector<double> times;
  for (int i = 0; i < runs; ++i) {
    const auto start = std::chrono::steady_clock::now();
    fn();
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

}  // namespace impasto::bench
