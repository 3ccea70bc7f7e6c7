#include "parallel/thread_pool.hpp"

#include <string>

namespace ejtune {

ThreadPool::ThreadPool(unsigned threads, const ProgressLine& on_note) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  requested_ = threads;
  // A thread that cannot be created (a process or memory limit) must not end the run: the pool
  // degrades to the workers it has, and with none the caller's thread runs each task (submit).
  try {
    workers_.reserve(threads);
  } catch (const std::bad_alloc&) {
  }
  for (unsigned i = 0; i < threads; ++i) {
    try {
      workers_.emplace_back([this] { work(); });
    } catch (const std::exception&) {  // std::system_error (EAGAIN), or bad_alloc for its stack
      break;
    }
  }
  if (workers_.size() < threads)
    sayLine(on_note, "ejtune: note: could start only " + std::to_string(workers_.size()) + " of " +
                         std::to_string(threads) + " threads (a process or memory limit); running on " +
                         (workers_.empty() ? "the main thread alone" : std::to_string(workers_.size()) + " threads"));
}

unsigned clampThreads(unsigned requested, const char* flag, const ProgressLine& on_note) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const unsigned most = kThreadsPerCore * cores;
  if (requested <= most) return requested;
  sayLine(on_note, "ejtune: note: " + std::string(flag) + " " + std::to_string(requested) + " clamped to " +
                       std::to_string(most) + " (" + std::to_string(kThreadsPerCore) + " per core on " +
                       std::to_string(cores) + " cores): the simulations are CPU-bound, more threads only add memory");
  return most;
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  ready_.notify_all();
  for (auto& worker : workers_) worker.join();
}

std::future<void> ThreadPool::submit(std::function<void()> task) {
  std::packaged_task<void()> packaged(std::move(task));
  auto future = packaged.get_future();
  if (workers_.empty()) {  // not a single worker could be started: run it here
    packaged();
    return future;
  }
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(packaged));
  }
  ready_.notify_one();
  return future;
}

void ThreadPool::parallelFor(std::size_t count, const std::function<void(std::size_t)>& body) {
  std::vector<std::future<void>> pending;
  pending.reserve(count);
  for (std::size_t i = 0; i < count; ++i) pending.push_back(submit([&body, i] { body(i); }));
  for (auto& f : pending) f.wait();
  for (auto& f : pending) f.get();  // rethrows the first failure, after every task has finished
}

void ThreadPool::work() {
  for (;;) {
    std::packaged_task<void()> task;
    {
      std::unique_lock lock(mutex_);
      ready_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping and drained
      task = std::move(queue_.front());
      queue_.pop_front();
    }
    task();
  }
}

}  // namespace ejtune
