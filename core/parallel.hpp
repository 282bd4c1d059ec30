#pragma once
// Independent pieces of work on a few threads: the windowed NLP's runs, the NLP's starts,
// the routes' rows of shortest paths. One pool for all, so that every caller gets the same
// handling of failures (an exception in a call, a thread that cannot be started).
#include <cstddef>
#include <functional>

namespace cfplan {

/// The cores this process may run on: those of its CPU affinity mask (what `taskset` and a
/// container's cpuset allow, as `nproc` counts them), else every core the system reports.
unsigned availableCores();

/// The number of workers forEachIndex uses for `count` items on `threads` (0: one per
/// available core): at least 1, at most `count`. Fewer may run if threads cannot be started.
unsigned workerCount(std::size_t count, unsigned threads);

/// Calls `work(i)` once for every i in [0, count), on up to `threads` threads (0: one per
/// available core), and returns when all have returned. Each call must touch only its own data. The
/// first exception thrown is rethrown here, after every thread has stopped; indices not
/// started by then are skipped. A thread that cannot be started leaves its share to the
/// others (the calling thread always works).
void forEachIndex(std::size_t count, unsigned threads, const std::function<void(std::size_t)>& work);

/// forEachIndex with the worker making each call: `work(i, worker)`, worker in
/// [0, workerCount(count, threads)), one call at a time per worker, so state kept per
/// worker (counters, caches) needs no lock.
void forEachIndexOnWorkers(std::size_t count, unsigned threads, const std::function<void(std::size_t, unsigned)>& work);

}  // namespace cfplan
