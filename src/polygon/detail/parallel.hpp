#pragma once
// The polygon module's parallel loops (oneTBB; kept out of the public headers). Deterministic by
// construction: every index writes only its own result slot, and the caller gathers the slots in
// index order, so the output is the serial loop's for any thread count.
#include <algorithm>
#include <cstddef>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/partitioner.h>
#include <oneapi/tbb/task_arena.h>

namespace facet::polygon::detail {

// How a call runs its loops: `serial` = plain loops on the calling thread (no TBB at all).
struct Parallel {
  bool serial = true;
};

// Runs body(Parallel) with `threads` (OutlineConfig::threads, ModelMeshConfig::threads):
// 1 → serial; 0, or the current arena's concurrency → in the caller's current task arena (TBB's
// default, or what a caller's tbb::task_arena allows; serial when that is 1); another N > 1 → in a
// task_arena of N made for the call. (Measured, session 16: TBB's workers join a fresh arena too
// late to help a call of about a millisecond, so the current arena is used whenever it fits.)
template <class Body>
void RunWithThreads(int threads, Body&& body) {
  if (threads == 1) return body(Parallel{true});
  const int current = oneapi::tbb::this_task_arena::max_concurrency();
  if (threads <= 0 || threads == current) return body(Parallel{current <= 1});
  oneapi::tbb::task_arena arena(threads);
  arena.execute([&] { body(Parallel{false}); });
}

// How many row bands the label grid's trace is split into (TraceCornerRings): 1 when serial, else
// the arena's concurrency, with bands of at least kMinBandRows rows (a ring that crosses a band's
// top edge is walked again by that band and dropped there, so thin bands repeat the long rings'
// walks: with TBB's own cost, a 640×480 frame's parallel run took +11 to +13 % instructions in all
// with 2 bands, +19 to +23 % with 4, session 16).
inline std::size_t TraceBands(const Parallel& p, std::size_t height) {
  constexpr std::size_t kMinBandRows = 64;
  if (p.serial) return 1;
  const auto workers = static_cast<std::size_t>(oneapi::tbb::this_task_arena::max_concurrency());
  return std::max<std::size_t>(1, std::min(workers, height / kMinBandRows));
}

// fn(i) for every i in [0, n): in order when serial, else one task per index (the items are few
// and of very uneven cost: a frame's regions, a region's parts, a frame's polygons).
template <class Fn>
void ForEachIndex(const Parallel& p, std::size_t n, Fn&& fn) {
  if (p.serial || n < 2) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  oneapi::tbb::parallel_for(
      oneapi::tbb::blocked_range<std::size_t>(0, n, 1),
      [&](const oneapi::tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) fn(i);
      },
      oneapi::tbb::simple_partitioner());
}

}  // namespace facet::polygon::detail
