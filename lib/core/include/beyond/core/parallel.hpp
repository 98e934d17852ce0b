#pragma once
/// @file beyond's parallel loops. Every parallel loop of the project goes through these (users
/// link TBB::tbb).
///
/// In every build but ThreadSanitizer's they are tbb::parallel_for and nothing else. Under TSan
/// (`make tsan`) they run the same bodies on the same kind of pieces, concurrently, on threads of
/// their own (std::thread, as many as the current task arena allows): Debian's libtbb is not
/// instrumented, so TSan cannot see the synchronisation inside TBB's scheduler and would report
/// every hand-over from it as a race, while std::thread's start and join are visible to it. What
/// TSan checks is therefore our code under concurrency, with no suppression for TBB.
#include <beyond/core/sanitize.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#ifdef BEYOND_TSAN
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>
#endif

namespace beyond {

#ifndef BEYOND_TSAN

/// tbb::parallel_for(range, body, partitioner...).
template <class Range, class Body, class... Partitioner>
void parallel_for(const Range& range, const Body& body, const Partitioner&... partitioner) {
  tbb::parallel_for(range, body, partitioner...);
}

#else

/// The TSan build's loop: `range` split down to its grain, the pieces taken in turn by
/// max_concurrency() threads (this one included); the first exception is rethrown after all
/// threads ended, as tbb::parallel_for does.
template <class Range, class Body, class... Partitioner>
void parallel_for(const Range& range, const Body& body, const Partitioner&...) {
  std::vector<Range> pieces{range};
  for (size_t i = 0; i < pieces.size();) {
    if (pieces[i].is_divisible())
      pieces.push_back(Range(pieces[i], tbb::split()));
    else
      ++i;
  }
  std::atomic<size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    for (size_t i; (i = next.fetch_add(1)) < pieces.size();) {
      try {
        body(pieces[i]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = pieces.size();
      }
    }
  };
  const size_t threads = std::min(
      pieces.size(), static_cast<size_t>(std::max(1, tbb::this_task_arena::max_concurrency())));
  std::vector<std::thread> helpers;
  for (size_t t = 1; t < threads; ++t) helpers.emplace_back(work);
  work();
  for (std::thread& t : helpers) t.join();
  if (failure) std::rethrow_exception(failure);
}

#endif

/// f(i) for every i in [first, last), in parallel: tbb::parallel_for(first, last, f).
template <class Index, class Function>
void parallel_for_each_index(Index first, Index last, const Function& f) {
  beyond::parallel_for(tbb::blocked_range<Index>(first, last), [&f](const auto& r) {
    for (Index i = r.begin(); i != r.end(); ++i) f(i);
  });
}

}  // namespace beyond
