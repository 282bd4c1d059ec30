#pragma once
// Independent pieces of work on a few threads (the windowed NLP's runs, the NLP's starts).
#include <cstddef>
#include <functional>

namespace cfplan::solvers {

/// Calls `work(i)` once for every i in [0, count), on up to `threads` threads (0: one per
/// core), and returns when all have returned. Each call must touch only its own data. The
/// first exception thrown is rethrown here, after every thread has stopped; indices not
/// started by then are skipped.
void forEachIndex(std::size_t count, unsigned threads, const std::function<void(std::size_t)>& work);

}  // namespace cfplan::solvers
