// SPDX-License-Identifier: MIT
// Internal: the one way the library spreads work over threads, so that
// every stage follows the same rules: the work is cut the same way whatever
// the thread count (outputs are identical for any), and a worker's
// exception reaches the caller (oneTBB rethrows it there).
//
// oneTBB rather than OpenMP: its idle workers go to sleep within
// microseconds, whereas libgomp's spin for milliseconds between parallel
// regions, and between the bands of a streaming pass that took a core from
// the thread decoding the next band (2 threads ran 2.5x slower than 1 on a
// loaded 2-core machine). Work stealing also lets a batch of files and the
// rows inside each file share one pool without oversubscribing it.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace wardtone::parallel {

// Upper bound of the thread numbers that for_each_index hands out: size
// per-thread scratch space with it.
inline int thread_count() { return tbb::this_task_arena::max_concurrency(); }

// The threads that can run at once (--threads): oneTBB's limit, which
// max_concurrency alone does not reflect. A path that pays for spreading
// work (another handle, a scan ahead) takes it only when this is above 1.
inline int usable_threads() {
  const auto allowed = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  return static_cast<int>(std::min<std::size_t>(allowed, static_cast<std::size_t>(thread_count())));
}

// Calls body(index, thread) for every index in [0, count), thread being the
// calling thread's number in [0, thread_count()), the same for every call
// on that thread during this loop. Below `min_count` items it stays on the
// calling thread: handing out tiny work costs more than it saves.
template <typename Body>
void for_each_index(std::int64_t count, Body&& body, std::int64_t min_count = 2) {
  if (count < min_count || thread_count() <= 1) {
    for (std::int64_t index = 0; index < count; ++index) body(index, 0);
    return;
  }
  tbb::parallel_for(
      tbb::blocked_range<std::int64_t>(0, count, 1),
      [&body](const tbb::blocked_range<std::int64_t>& range) {
        const int thread = tbb::this_task_arena::current_thread_index();
        for (std::int64_t index = range.begin(); index < range.end(); ++index) body(index, thread);
      },
      tbb::simple_partitioner());
}

}  // namespace wardtone::parallel
