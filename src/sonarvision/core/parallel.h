#pragma once
// The one parallel loop of the library: f(i) for every i in [0, n) on a number of threads,
// each index handed out once, in order, to whichever thread is free. Results are the caller's
// to place by index, so a loop is as deterministic as f is, whatever the thread count.
//
// The calling thread works too (jobs = 1 runs everything on it, no thread started). The first
// exception thrown by f stops the hand-out and is rethrown once every thread has finished;
// `progress(done, n)`, when given, is called under a lock after each finished index.
//
// @code
//   std::vector<double> out(runs.size());
//   ParallelFor(static_cast<int>(runs.size()), jobs, [&](int i) { out[i] = Run(runs[i]); });
// @endcode

#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace sv {

/// Runs f(i) for i in [0, n) on `jobs` threads (at least 1, the caller's among them).
/// @throws whatever f threw first, after all threads stopped.
template <typename F>
void ParallelFor(int n, int jobs, F&& f, const std::function<void(int, int)>& progress = {}) {
  std::atomic<int> next{0}, done{0};
  std::mutex mu;
  std::exception_ptr error;
  auto worker = [&] {
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= n) return;
      try {
        f(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        next.store(n);
        return;
      }
      const int d = done.fetch_add(1) + 1;
      if (progress) {
        std::lock_guard<std::mutex> lock(mu);
        progress(d, n);
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs && j < n; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace sv
