#include "world/worker_pool.hpp"

#include <memory>

namespace flocksim {

namespace {

// Polls before sleeping: a fork-join a few microseconds after the last one
// (most steps) then costs no futex wake-up, and a loaded machine loses at most
// this much spinning, not a time slice.
constexpr int kSpinPolls = 4000;

thread_local bool t_inside_a_part = false;

template <class T>
T wait_change(const std::atomic<T>& value, T old) {
  for (int i = 0; i < kSpinPolls; ++i) {
    const T now = value.load(std::memory_order_acquire);
    if (now != old) return now;
  }
  value.wait(old, std::memory_order_acquire);
  return value.load(std::memory_order_acquire);
}

}  // namespace

WorkerPool::WorkerPool(int workers) {
  threads_.reserve(static_cast<std::size_t>(std::max(0, workers)));
  for (int w = 0; w < workers; ++w) threads_.emplace_back([this, w] { work(w + 1); });
}

WorkerPool::~WorkerPool() {
  stop_ = true;
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  for (std::thread& t : threads_) t.join();
}

bool WorkerPool::inside_a_part() { return t_inside_a_part; }

void WorkerPool::work(int part) {
  t_inside_a_part = true;
  std::uint64_t seen = 0;
  for (;;) {
    seen = wait_change(generation_, seen);
    if (stop_) return;
    (*task_)(part);
    if (remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1) remaining_.notify_one();
  }
}

void WorkerPool::run(const std::function<void(int)>& task) {
  if (threads_.empty()) {
    t_inside_a_part = true;
    task(0);
    t_inside_a_part = false;
    return;
  }
  task_ = &task;
  remaining_.store(static_cast<int>(threads_.size()), std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  t_inside_a_part = true;
  task(0);
  t_inside_a_part = false;
  for (int left = remaining_.load(std::memory_order_acquire); left != 0;)
    left = wait_change(remaining_, left);
}

WorkerPool& WorkerPool::for_this_thread(int workers) {
  thread_local std::unique_ptr<WorkerPool> pool;
  if (!pool || pool->parts() - 1 < workers) {
    pool.reset();  // joins the old workers before the new ones start
    pool = std::make_unique<WorkerPool>(workers);
  }
  return *pool;
}

}  // namespace flocksim
