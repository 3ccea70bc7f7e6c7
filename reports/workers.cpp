#include "reports/workers.hpp"

#include <string>
#include <thread>
#include <vector>

namespace ejtune {

void startWorkers(int count, const std::function<void()>& worker, const ProgressLine& on_note) {
  std::vector<std::thread> threads;
  try {
    threads.reserve(static_cast<std::size_t>(count));
    for (int k = 0; k < count; ++k) threads.emplace_back(worker);
  } catch (const std::exception&) {  // std::system_error (EAGAIN) or bad_alloc
    sayLine(on_note, "ejtune: note: could start only " + std::to_string(threads.size()) + " of " +
                         std::to_string(count) + " threads (a process or memory limit); going on with " +
                         (threads.empty() ? "the main thread" : std::to_string(threads.size()) + " threads"));
  }
  if (threads.empty()) worker();
  for (auto& t : threads) t.join();
}

}  // namespace ejtune
