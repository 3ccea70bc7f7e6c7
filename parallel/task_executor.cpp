#include "parallel/task_executor.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <deque>
#include <future>
#include <thread>

namespace ejtune {
namespace {

// Message tags. A batch: each rank other than 0 says how many tasks it takes at once (ready),
// rank 0 answers with that many assignments (a task index, or empty: no more), each result goes
// back with the next assignment as its answer, and once every dealt task is back rank 0 sends
// every rank the whole batch. abort and failed end a run from outside a batch (main()).
enum Tag : int { kReady = 1, kAssign = 2, kResult = 3, kBatch = 4, kShare = 5, kAbort = 6, kFailed = 7 };

// A result message's kind.
enum : char { kHasResult = 'r', kNoResult = 'n', kTaskFailed = 'f' };

// Tasks a rank holds beyond one per thread: the next one is there when a thread finishes, not a
// round trip to rank 0 later.
constexpr std::size_t kPrefetch = 1;

// Waiting on another rank polls with a growing sleep: a blocking MPI receive spins on its core,
// which on a machine running as many ranks as cores takes the core from a simulation.
constexpr auto kFirstWait = std::chrono::microseconds(20);
constexpr auto kLongestWait = std::chrono::microseconds(1000);

class Writer {
 public:
  void u64(std::uint64_t v) { bytes_.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void byte(char c) { bytes_.push_back(c); }
  void text(const std::string& s) {
    u64(s.size());
    bytes_ += s;
  }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  std::uint64_t u64() {
    need(sizeof(std::uint64_t));
    std::uint64_t v;
    std::memcpy(&v, bytes_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  char byte() {
    need(1);
    return bytes_[at_++];
  }
  std::string text() {
    const std::uint64_t n = u64();
    need(n);
    std::string s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }
  std::string rest() const { return bytes_.substr(at_); }

 private:
  void need(std::uint64_t n) const {
    if (at_ + n > bytes_.size()) throw std::runtime_error("task executor: a message from another rank is cut short");
  }
  const std::string& bytes_;
  std::size_t at_ = 0;
};

std::string indexMessage(std::size_t k) {
  Writer w;
  w.u64(k);
  return w.take();
}

void sendOrThrow(MessagePassing& mp, int to, int tag, const std::string& bytes) {
  if (!mp.send(to, tag, bytes)) throw std::runtime_error(mp.error());
}

// A message from `source` (−1: anyone), or nullopt when none is waiting.
struct Message {
  int from = 0, tag = 0;
  std::string bytes;
};
std::optional<Message> poll(MessagePassing& mp, int source) {
  Message m;
  if (mp.tryReceive(source, m.from, m.tag, m.bytes)) return m;
  if (!mp.error().empty()) throw std::runtime_error(mp.error());
  return std::nullopt;
}

// The next message from `source`, waiting politely for it.
Message waitFor(MessagePassing& mp, int source) {
  auto wait = kFirstWait;
  for (;;) {
    if (auto m = poll(mp, source)) return *m;
    std::this_thread::sleep_for(wait);
    wait = std::min(wait * 2, kLongestWait);
  }
}

// A rank's own message when rank 0 ended the run: end quietly.
[[noreturn]] void aborted(const Message& m) {
  Reader r(m.bytes);
  throw RunAborted(static_cast<int>(r.u64()));
}

}  // namespace

RankFailure::RankFailure(int rank, long task, const std::string& what)
    : std::runtime_error("rank " + std::to_string(rank) + " failed" +
                         (task >= 0 ? " on task " + std::to_string(task) : std::string()) + ": " + what),
      rank_(rank),
      task_(task),
      detail_(what) {}

unsigned threadsPerRank() {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  return std::max(1u, cores / static_cast<unsigned>(localRanks()));
}

TaskExecutor::TaskExecutor(ThreadPool& pool, MessagePassing* ranks) : pool_(pool), ranks_(ranks) {
  if (ranks_ != nullptr && ranks_->size() <= 1) ranks_ = nullptr;  // mpirun -n 1: a process of its own
}

void TaskExecutor::dealLocally(const std::function<std::optional<std::size_t>()>& take,
                               const std::function<void(std::size_t)>& body, std::function<void()> on_idle) {
  const unsigned loops = std::max(1u, pool_.size());
  std::vector<std::future<void>> running;
  running.reserve(loops);
  for (unsigned t = 0; t < loops; ++t)
    running.push_back(pool_.submit([&] {
      while (auto k = take()) body(*k);
    }));
  if (on_idle) on_idle();  // the caller's own loop (rank 0's dealing) until it is done
  for (auto& f : running) f.wait();
  for (auto& f : running) f.get();
}

// Rank 0: its threads take tasks from the same counter as the other ranks' assignments.
TaskExecutor::Batch TaskExecutor::runRoot(std::size_t count, const BytesTask& task, const BytesSink& sink) {
  MessagePassing& mp = *ranks_;
  const int size = mp.size();
  std::mutex lock;
  std::condition_variable delivered_signal;
  std::size_t next = 0, dealt = 0, delivered = 0;
  bool stop = false, missing = false;
  struct Failure {
    int rank;
    long task;
    std::string what;
  };
  std::optional<Failure> remote_failure;
  std::exception_ptr own_failure;
  Batch batch;
  batch.payloads.resize(count);

  auto take = [&]() -> std::optional<std::size_t> {  // under the lock
    if (stop || cancelled() || next >= count) return std::nullopt;
    ++dealt;
    return next++;
  };
  auto deliver = [&](std::size_t k, Payload& payload) {  // under the lock
    if (payload) {
      sink(k, *payload);
      batch.payloads[k] = std::move(*payload);
    } else {
      missing = true;
    }
    ++delivered;
    delivered_signal.notify_all();
  };
  auto assignment = [&]() {  // under the lock
    const auto k = take();
    return k ? indexMessage(*k) : std::string();
  };

  std::vector<bool> ready(static_cast<std::size_t>(size), false);
  int readies = 1;
  auto dealRemote = [&] {
    auto wait = kFirstWait;
    for (;;) {
      bool progressed = false;
      while (auto m = poll(mp, -1)) {
        progressed = true;
        std::unique_lock guard(lock);
        if (m->tag == kReady) {
          if (!ready[m->from]) ready[m->from] = true, ++readies;
          const std::uint64_t slots = Reader(m->bytes).u64();
          std::vector<std::string> answers;
          for (std::uint64_t s = 0; s < slots; ++s) answers.push_back(assignment());
          guard.unlock();
          for (const auto& a : answers) sendOrThrow(mp, m->from, kAssign, a);
        } else if (m->tag == kResult) {
          Reader r(m->bytes);
          const std::size_t k = r.u64();
          const char kind = r.byte();
          if (k >= count) throw std::runtime_error("task executor: rank " + std::to_string(m->from) + " sent task " +
                                                   std::to_string(k) + " of a batch of " + std::to_string(count));
          if (kind == kHasResult || kind == kNoResult) {
            Payload payload;
            if (kind == kHasResult) payload = r.rest();
            deliver(k, payload);
          } else {
            if (!remote_failure && !own_failure) remote_failure = Failure{m->from, static_cast<long>(k), r.rest()};
            stop = true;
            ++delivered;
          }
          const std::string a = assignment();
          guard.unlock();
          sendOrThrow(mp, m->from, kAssign, a);
        } else if (m->tag == kFailed) {  // that rank failed outside the batch and has left
          if (!remote_failure && !own_failure) remote_failure = Failure{m->from, -1L, m->bytes};
          stop = true;
          if (!ready[m->from]) ready[m->from] = true, ++readies;
        }
      }
      std::unique_lock guard(lock);
      const bool dealing_over = stop || cancelled() || next >= count;
      if (readies == size && dealing_over && delivered == dealt) return;
      if (progressed) wait = kFirstWait;
      delivered_signal.wait_for(guard, wait);
      wait = std::min(wait * 2, kLongestWait);
    }
  };

  dealLocally(
      [&] {
        std::lock_guard guard(lock);
        return take();
      },
      [&](std::size_t k) {
        try {
          Payload p = task(k);
          std::lock_guard guard(lock);
          deliver(k, p);
        } catch (const std::exception&) {
          std::lock_guard guard(lock);
          if (!own_failure && !remote_failure) own_failure = std::current_exception();
          stop = true;
          ++delivered;
        }
      },
      dealRemote);

  batch.interrupted = missing || cancelled() || next < count || stop;
  Writer w;
  w.byte(batch.interrupted ? 1 : 0);
  std::string failure_text;
  int failure_rank = 0;
  long failure_task = -1;
  if (remote_failure) {
    failure_rank = remote_failure->rank, failure_task = remote_failure->task;
    failure_text = remote_failure->what;
  } else if (own_failure) {
    try {
      std::rethrow_exception(own_failure);
    } catch (const std::exception& e) {
      failure_text = e.what();
    }
  }
  w.byte(remote_failure || own_failure ? 1 : 0);
  w.u64(static_cast<std::uint64_t>(failure_rank));
  w.u64(static_cast<std::uint64_t>(failure_task));
  w.text(failure_text);
  w.u64(count);
  for (const Payload& p : batch.payloads) {
    w.byte(p ? 1 : 0);
    w.text(p ? *p : std::string());
  }
  const std::string message = w.take();
  for (int r = 1; r < size; ++r) sendOrThrow(mp, r, kBatch, message);
  if (own_failure) std::rethrow_exception(own_failure);
  if (remote_failure) throw RankFailure(remote_failure->rank, remote_failure->task, remote_failure->what);
  return batch;
}

// Another rank: asks for tasks, runs them on its threads, sends each result back as it finishes.
TaskExecutor::Batch TaskExecutor::runOther(std::size_t count, const BytesTask& task) {
  MessagePassing& mp = *ranks_;
  if (pool_.size() == 0)  // its tasks would run inline and wait for assignments no one receives
    throw std::runtime_error("no worker thread could be started (a process or memory limit)");
  const std::size_t slots = pool_.size() + kPrefetch;
  std::mutex lock;
  std::condition_variable changed;
  std::deque<std::size_t> queue;
  std::deque<std::string> finished;  // result messages to send
  bool open = true;
  Batch batch;

  {
    Writer w;
    w.u64(slots);
    sendOrThrow(mp, 0, kReady, w.take());
  }
  auto take = [&]() -> std::optional<std::size_t> {
    std::unique_lock guard(lock);
    changed.wait(guard, [&] { return !queue.empty() || !open; });
    if (queue.empty()) return std::nullopt;
    const std::size_t k = queue.front();
    queue.pop_front();
    return k;
  };
  auto run = [&](std::size_t k) {
    std::string message;
    try {
      Payload p = task(k);
      Writer head;
      head.u64(k);
      head.byte(p ? kHasResult : kNoResult);
      message = head.take();
      if (p) message += *p;  // the payload is the rest of the message
    } catch (const std::exception& e) {
      Writer head;
      head.u64(k);
      head.byte(kTaskFailed);
      message = head.take() + e.what();
    }
    {
      std::lock_guard guard(lock);
      finished.push_back(std::move(message));
    }
    changed.notify_all();
  };
  std::optional<RunAborted> abort;
  std::string batch_message;
  auto talk = [&] {
    auto wait = kFirstWait;
    for (;;) {
      bool progressed = false;
      std::deque<std::string> outgoing;
      {
        std::lock_guard guard(lock);
        outgoing.swap(finished);
      }
      for (const auto& m : outgoing) sendOrThrow(mp, 0, kResult, m), progressed = true;
      while (auto m = poll(mp, 0)) {
        progressed = true;
        if (m->tag == kAssign) {
          if (!m->bytes.empty()) {
            std::lock_guard guard(lock);
            queue.push_back(Reader(m->bytes).u64());
          }
          changed.notify_all();
        } else if (m->tag == kBatch || m->tag == kAbort) {
          if (m->tag == kAbort) abort.emplace(static_cast<int>(Reader(m->bytes).u64()));
          else batch_message = std::move(m->bytes);
          {
            std::lock_guard guard(lock);
            open = false;
          }
          changed.notify_all();
          return;
        }
      }
      std::unique_lock guard(lock);
      if (progressed) wait = kFirstWait;
      if (finished.empty()) changed.wait_for(guard, wait);
      wait = std::min(wait * 2, kLongestWait);
    }
  };
  dealLocally(take, run, talk);
  if (abort) throw *abort;

  Reader r(batch_message);
  batch.interrupted = r.byte() != 0;
  const bool failed = r.byte() != 0;
  const int failure_rank = static_cast<int>(r.u64());
  const long failure_task = static_cast<long>(r.u64());
  const std::string failure_text = r.text();
  if (r.u64() != count) throw std::runtime_error("task executor: rank 0 ran a batch of another size");
  batch.payloads.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    const bool has = r.byte() != 0;
    std::string bytes = r.text();
    if (has) batch.payloads[k] = std::move(bytes);
  }
  if (failed) throw RankFailure(failure_rank, failure_task, failure_text);
  return batch;
}

std::string TaskExecutor::packInputs(const std::vector<std::string>& inputs) {
  Writer w;
  w.byte('b');  // never empty: an empty message is endServing()
  w.u64(inputs.size());
  for (const auto& in : inputs) w.text(in);
  return w.take();
}

std::vector<std::string> TaskExecutor::unpackInputs(const std::string& message) {
  Reader r(message);
  r.byte();
  std::vector<std::string> inputs(r.u64());
  for (auto& in : inputs) in = r.text();
  return inputs;
}

void TaskExecutor::endServing() {
  if (ranks() > 1 && root()) shareFromRoot(std::string());
}

std::string TaskExecutor::shareFromRoot(const std::string& text) {
  if (ranks() == 1) return text;
  MessagePassing& mp = *ranks_;
  if (root()) {
    for (int r = 1; r < mp.size(); ++r) sendOrThrow(mp, r, kShare, text);
    return text;
  }
  for (;;) {
    Message m = waitFor(mp, 0);
    if (m.tag == kShare) return m.bytes;
    if (m.tag == kAbort) aborted(m);
  }
}

}  // namespace ejtune

namespace ejtune {

void endRankRun(int status, const std::string& failure, const ProgressLine& on_note) {
  MessagePassing* mp = messagePassing();
  if (mp == nullptr) return;
  if (!failure.empty() && mp->size() > 1) {
    if (mp->rank() == 0) {
      // The others may be waiting for rank 0's next batch: they end with this status, quietly.
      Writer w;
      w.u64(static_cast<std::uint64_t>(status));
      const std::string message = w.take();
      for (int r = 1; r < mp->size(); ++r) mp->send(r, kAbort, message);
    } else {
      sayLine(on_note, "ejtune: rank " + std::to_string(mp->rank()) + ": " + failure);
      mp->send(0, kFailed, failure);  // rank 0's next batch ends with it
    }
  }
  finishMessagePassing();
}

}  // namespace ejtune
