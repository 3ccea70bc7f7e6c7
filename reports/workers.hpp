// Runs `worker` on `count` threads and joins them. A worker pulls its own jobs (a shared counter),
// so when a thread cannot be created (a process or memory limit) the run goes on with the threads
// it has — the calling thread alone if none — instead of std::terminate (issue 15).
#pragma once

#include <functional>

#include "model/progress_line.hpp"

namespace ejtune {

/// Threads that could not be created are said to `on_note`, when set.
void startWorkers(int count, const std::function<void()>& worker, const ProgressLine& on_note = {});

}  // namespace ejtune
