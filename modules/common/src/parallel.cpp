#include "topopose/common/parallel.h"

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace topopose {

int threadCount(int requested) {
  if (requested > 0) return requested;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

void runOnThreads(int n, const std::function<void(int)>& work) {
  // An exception leaving a thread would end the process: each is caught,
  // every thread joined, then the first one (by thread index) rethrown.
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(std::max(1, n)));
  auto guarded = [&](int t) {
    try {
      work(t);
    } catch (...) {
      errors[static_cast<std::size_t>(t)] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(guarded, t);
  guarded(0);
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

void runOnChunks(int n, std::size_t count,
                 const std::function<void(int, std::size_t, std::size_t)>& work) {
  n = std::max(1, n);
  const std::size_t chunk = (count + static_cast<std::size_t>(n) - 1) / static_cast<std::size_t>(n);
  runOnThreads(n, [&](int t) {
    const std::size_t a = std::min(count, static_cast<std::size_t>(t) * chunk);
    work(t, a, std::min(count, a + chunk));
  });
}

}  // namespace topopose
