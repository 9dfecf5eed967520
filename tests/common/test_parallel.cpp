// The threads of a stage: every index of a range visited exactly once,
// whatever the thread count, and an exception in any thread reaching the
// caller after every thread has been joined.
#include "topopose/common/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

TEST(Parallel, ThreadCountIsTheRequestOrTheMachinesAndAtLeastOne) {
  EXPECT_EQ(topopose::threadCount(3), 3);
  EXPECT_GE(topopose::threadCount(0), 1);
  EXPECT_EQ(topopose::threadCount(0), topopose::threadCount(-1));
}

TEST(Parallel, EveryIndexIsVisitedOnceInChunksOfCeilCountOverN) {
  for (int n : {1, 2, 3, 7}) {
    for (std::size_t count : {0u, 1u, 5u, 100u}) {
      std::vector<int> seen(count, 0);
      std::vector<std::size_t> sizes(static_cast<std::size_t>(n), 0);
      topopose::runOnChunks(n, count, [&](int t, std::size_t a, std::size_t b) {
        sizes[static_cast<std::size_t>(t)] = b - a;
        for (std::size_t i = a; i < b; ++i) ++seen[i];  // disjoint chunks: no race
      });
      for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(seen[i], 1) << n << " " << count << " " << i;
      const std::size_t chunk = (count + static_cast<std::size_t>(n) - 1) / static_cast<std::size_t>(n);
      if (count > 0) {
        EXPECT_EQ(sizes[0], chunk) << n << " " << count;
      }
    }
  }
}

TEST(Parallel, AnExceptionInAThreadReachesTheCallerAfterEveryThreadEnds) {
  std::atomic<int> finished{0};
  try {
    topopose::runOnThreads(4, [&](int t) {
      if (t == 2) throw std::runtime_error("thread 2");
      if (t == 3) throw std::runtime_error("thread 3");
      ++finished;
    });
    ADD_FAILURE() << "expected the exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "thread 2");  // the lowest thread's
  }
  EXPECT_EQ(finished.load(), 2);  // threads 0 and 1 ran to their end
}
