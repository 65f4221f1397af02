// Work of one step spread over threads, with results that cannot depend on
// how many: every index is independent and writes only its own slots.
#pragma once

#include <exception>
#include <vector>

#ifdef FLOCKSIM_HAVE_OPENMP
#include <omp.h>
#endif

namespace flocksim {

/// Calls body(i) for i in [0, n) on up to `threads` threads (static schedule).
/// body must touch only index i's state. An exception is rethrown after the
/// loop, the one of the lowest index, so a failing run reports the same error
/// for any thread count. Without OpenMP (or with threads <= 1) it is a plain loop.
template <class Body>
void parallel_for(int n, int threads, Body&& body) {
#ifdef FLOCKSIM_HAVE_OPENMP
  // Below a few indices per thread the fork costs more than it saves.
  if (threads > 1 && n >= 4 * threads) {
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
    std::vector<int> first(static_cast<std::size_t>(threads), n);
#pragma omp parallel num_threads(threads)
    {
      const int t = omp_get_thread_num();
#pragma omp for schedule(static)
      for (int i = 0; i < n; ++i) {
        if (errors[static_cast<std::size_t>(t)]) continue;
        try {
          body(i);
        } catch (...) {
          errors[static_cast<std::size_t>(t)] = std::current_exception();
          first[static_cast<std::size_t>(t)] = i;
        }
      }
    }
    int best = -1;
    for (int t = 0; t < threads; ++t)
      if (errors[static_cast<std::size_t>(t)] && (best < 0 || first[static_cast<std::size_t>(t)] < first[static_cast<std::size_t>(best)]))
        best = t;
    if (best >= 0) std::rethrow_exception(errors[static_cast<std::size_t>(best)]);
    return;
  }
#else
  (void)threads;
#endif
  for (int i = 0; i < n; ++i) body(i);
}

}  // namespace flocksim
