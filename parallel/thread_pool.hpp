// A small fixed pool of worker threads for the tuner's simulations: each scenario run is one
// task (the plant and arm are const and shared, every run builds its own controller). Callers
// that wait on their tasks are not workers, so several optimizer drivers can share one pool
// without deadlock.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

#include "model/progress_line.hpp"

namespace ejtune {

class ThreadPool {
 public:
  /// `threads` workers; 0 means std::thread::hardware_concurrency() (at least 1). Fewer than
  /// asked for (a thread that cannot be created) is said to `on_note`, when set.
  explicit ThreadPool(unsigned threads = 0, const ProgressLine& on_note = {});
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// The workers running: fewer than asked for when threads could not be created (said to on_note).
  unsigned size() const { return static_cast<unsigned>(workers_.size()); }
  unsigned requested() const { return requested_; }

  /// Queues a task; the future reports its completion (and rethrows what it threw).
  std::future<void> submit(std::function<void()> task);

  /// Runs body(0..count−1) on the pool and waits for all of them; rethrows the first exception.
  void parallelFor(std::size_t count, const std::function<void(std::size_t)>& body);

 private:
  void work();

  std::vector<std::thread> workers_;
  std::deque<std::packaged_task<void()>> queue_;
  std::mutex mutex_;
  std::condition_variable ready_;
  bool stopping_ = false;
  unsigned requested_ = 0;
};

/// More simulation threads than this per core only cost memory (the work is CPU-bound).
inline constexpr unsigned kThreadsPerCore = 4;
/// `requested` (a --threads value, 0 = all cores), at most kThreadsPerCore per core; a clamp is
/// said to `on_note` (when set), naming `flag`.
unsigned clampThreads(unsigned requested, const char* flag, const ProgressLine& on_note = {});

}  // namespace ejtune
