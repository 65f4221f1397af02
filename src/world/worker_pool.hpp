// Persistent worker threads for the fork-join loops of one step.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <thread>
#include <vector>

namespace flocksim {

/// A fixed set of worker threads that run one task on every part, then idle.
///
/// Chosen over OpenMP: libgomp's idle workers spin for ~10⁵ iterations before
/// they sleep, so on a loaded machine (ctest -j, other jobs, a cluster node) a
/// step's handful of fork-joins each wait out a scheduler time slice for a
/// descheduled spinner: 100 Vicsek particles on 2 threads ran 60× slower than
/// on one. Here an idle worker spins briefly, then sleeps on a futex
/// (std::atomic::wait), so oversubscription costs a wake-up, not a time slice.
class WorkerPool {
 public:
  /// Starts `workers` threads (≥ 0); the caller of run() is one more.
  explicit WorkerPool(int workers);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Number of parts run() splits work into: the workers plus the caller.
  int parts() const { return static_cast<int>(threads_.size()) + 1; }

  /// Calls task(p) for every p in [0, parts()), part 0 on the calling thread,
  /// and returns when all are done. task must not throw.
  void run(const std::function<void(int)>& task);

  /// The pool of the calling thread with at least `workers` workers (grown on
  /// demand, kept until the thread exits), so loops need no pool of their own.
  static WorkerPool& for_this_thread(int workers);

  /// True on a thread that is running a part: a nested loop there runs
  /// serially rather than re-enter the busy pool (or start pools per worker).
  static bool inside_a_part();

 private:
  void work(int part);

  std::vector<std::thread> threads_;
  const std::function<void(int)>* task_ = nullptr;
  std::atomic<std::uint64_t> generation_{0};  // bumped once per run(); workers wait on it
  std::atomic<int> remaining_{0};             // workers still busy with this generation
  bool stop_ = false;
};

}  // namespace flocksim
