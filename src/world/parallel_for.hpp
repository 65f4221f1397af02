// Work of one step spread over threads, with results that cannot depend on
// how many: every index is independent and writes only its own slots.
#pragma once

#include <exception>
#include <functional>
#include <vector>

#include "world/worker_pool.hpp"

namespace flocksim {

/// Calls body(i) for i in [0, n) on up to `threads` threads, index ranges split
/// evenly (static schedule), on the calling thread's WorkerPool. body must
/// touch only index i's state. An exception is rethrown after the loop, the one
/// of the lowest index, so a failing run reports the same error for any thread
/// count. With threads <= 1, or inside another parallel_for, it is a plain loop.
template <class Body>
void parallel_for(int n, int threads, Body&& body) {
  // Below a few indices per thread the fork costs more than it saves.
  if (threads <= 1 || n < 4 * threads || WorkerPool::inside_a_part()) {
    for (int i = 0; i < n; ++i) body(i);
    return;
  }
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  const std::function<void(int)> part = [&](int t) {
    if (t >= threads) return;
    const int begin = static_cast<int>(static_cast<long long>(n) * t / threads);
    const int end = static_cast<int>(static_cast<long long>(n) * (t + 1) / threads);
    for (int i = begin; i < end; ++i) {
      try {
        body(i);
      } catch (...) {
        errors[static_cast<std::size_t>(t)] = std::current_exception();
        return;
      }
    }
  };
  WorkerPool::for_this_thread(threads - 1).run(part);
  // Parts are index-ordered, so the first failing part holds the lowest index.
  for (int t = 0; t < threads; ++t)
    if (errors[static_cast<std::size_t>(t)]) std::rethrow_exception(errors[static_cast<std::size_t>(t)]);
}

}  // namespace flocksim
