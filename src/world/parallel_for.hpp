// Work of one step spread over threads, with results that cannot depend on
// how many: every index is independent and writes only its own slots.
#pragma once

#include <exception>
#include <functional>
#include <vector>

#include "world/worker_pool.hpp"

namespace flocksim {

namespace detail {

// Where a split would cost more than it saves (below a few indices per
// thread), or cannot be (inside another part): a plain loop instead.
inline bool plain_loop(int n, int threads) { return threads <= 1 || n < 4 * threads || WorkerPool::inside_a_part(); }

// Runs body(i) for i in [begin(t), begin(t + 1)) on part t of `threads`, and
// rethrows the exception of the lowest index (parts are index-ordered).
template <class Begin, class Body>
void run_ranges(int threads, Begin&& begin, Body&& body) {
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  const std::function<void(int)> part = [&](int t) {
    if (t >= threads) return;
    for (int i = begin(t), end = begin(t + 1); i < end; ++i) {
      try {
        body(i);
      } catch (...) {
        errors[static_cast<std::size_t>(t)] = std::current_exception();
        return;
      }
    }
  };
  WorkerPool::for_this_thread(threads - 1).run(part);
  for (int t = 0; t < threads; ++t)
    if (errors[static_cast<std::size_t>(t)]) std::rethrow_exception(errors[static_cast<std::size_t>(t)]);
}

}  // namespace detail

/// Calls body(i) for i in [0, n) on up to `threads` threads, index ranges split
/// evenly (static schedule), on the calling thread's WorkerPool. body must
/// touch only index i's state. An exception is rethrown after the loop, the one
/// of the lowest index, so a failing run reports the same error for any thread
/// count. With threads <= 1, or inside another parallel_for, it is a plain loop.
template <class Body>
void parallel_for(int n, int threads, Body&& body) {
  if (detail::plain_loop(n, threads)) {
    for (int i = 0; i < n; ++i) body(i);
    return;
  }
  detail::run_ranges(
      threads, [&](int t) { return static_cast<int>(static_cast<long long>(n) * t / threads); }, body);
}

/// Bounds that split [0, n) into one index range per thread of about equal
/// cost: range t is [b[t], b[t+1]), the i whose cost_before(i) lies in
/// [C·t/T, C·(t+1)/T), where cost_before(i) (nondecreasing, cost_before(0) = 0,
/// C = cost_before(n)) is the cost of the indices below i. For work that grows
/// along the index (an upper triangle's rows). {0, n} where parallel_for would
/// run a plain loop.
template <class CostBefore>
std::vector<int> cost_bounds(int n, int threads, CostBefore&& cost_before) {
  if (detail::plain_loop(n, threads)) return {0, n};
  const long long total = cost_before(n);
  std::vector<int> bounds(static_cast<std::size_t>(threads) + 1, n);
  bounds[0] = 0;
  for (int t = 1; t < threads; ++t) {
    // The first i with cost_before(i) >= C·t/T, by bisection (clang 14 cannot
    // compile libstdc++ 12's iota_view, which std::ranges::partition_point would need).
    const long long target = static_cast<long long>(static_cast<double>(total) * t / threads);
    int lo = bounds[static_cast<std::size_t>(t) - 1], hi = n;
    while (lo < hi) {
      const int mid = lo + (hi - lo) / 2;
      if (cost_before(mid) < target) lo = mid + 1; else hi = mid;
    }
    bounds[static_cast<std::size_t>(t)] = lo;
  }
  return bounds;
}

/// body(i) for i in each range [bounds[t], bounds[t+1]) (cost_bounds), range t
/// on part t, each range in ascending order on one thread; one range is a plain
/// loop. Errors as parallel_for's.
template <class Body>
void parallel_for_ranges(const std::vector<int>& bounds, Body&& body) {
  const int threads = static_cast<int>(bounds.size()) - 1;
  if (threads <= 1) {
    for (int i = bounds.front(); i < bounds.back(); ++i) body(i);
    return;
  }
  detail::run_ranges(threads, [&](int t) { return bounds[static_cast<std::size_t>(t)]; }, body);
}

}  // namespace flocksim
