/** \file parallel.h
 * \brief The threads of a stage: how many, and running work on them. Every
 * stage that splits its work (hull carving, thinning, its tables) starts and
 * joins its threads here, so that "0 threads" means the same everywhere.
 */
#pragma once

#include <cstddef>
#include <functional>

namespace topopose {

/** \brief The number of threads to use: `requested` when it is above 0,
 * else the machine's hardware threads; always at least 1. */
int threadCount(int requested);

/** \brief Runs work(t) for t = 0 .. n - 1 at the same time, work(0) on the
 * calling thread, and returns when every call has returned (n <= 1: work(0)
 * alone). When calls throw, every thread is still joined, then the
 * exception of the lowest t is rethrown.
 *
 * \code
 * std::vector<int> sums(topopose::threadCount(0));
 * topopose::runOnThreads(static_cast<int>(sums.size()), [&](int t) { sums[t] = t; });
 * \endcode */
void runOnThreads(int n, const std::function<void(int)>& work);

/** \brief Splits [0, count) into n chunks of ceil(count / n) indices (the
 * last ones shorter or empty) and runs work(t, begin, end) on chunk t as
 * runOnThreads does. The chunks depend on n and count only, so a result
 * that is the same for every chunking is the same for every n. */
void runOnChunks(int n, std::size_t count,
                 const std::function<void(int, std::size_t, std::size_t)>& work);

}  // namespace topopose
