// One executor for "many independent simulations" (issue 14): `region`'s points, `verify`'s
// scenarios × plants, tune's verification. Tasks 0..count−1 are dealt out across the ranks of an
// MPI run (parallel/message_passing.hpp) and, inside each rank, across a ThreadPool's threads, to
// whoever is free next (a simulation costs milliseconds to seconds, so static shares would leave
// ranks idle); rank 0 gathers each result as it arrives (for a journal: a run killed mid-way loses
// no finished task) and at the end every rank has every result in task order. So the output is
// the same for any number of ranks and threads, apart from timings.
//
// A run under mpirun is SPMD: every rank runs the same command on the same input, reaches the same
// `run` calls with the same task lists, and gets the same results back; rank 0 alone writes files
// and progress. A result crosses between ranks as the bytes of a TaskCodec; with more than one
// rank every result goes through it (rank 0's own too), so where a task ran never shows.
//
// In a process of its own (no mpirun) nothing is encoded: the tasks run on the pool, as
// ThreadPool::parallelFor would run them.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "parallel/message_passing.hpp"
#include "parallel/thread_pool.hpp"

namespace ejtune {

/// A task failed on another rank (on every rank after the batch; the failing task's own rank,
/// when it is 0, rethrows the task's exception as it was).
class RankFailure : public std::runtime_error {
 public:
  RankFailure(int rank, long task, const std::string& what);
  int rank() const { return rank_; }
  long task() const { return task_; }  ///< −1: the rank failed outside a task
  const std::string& detail() const { return detail_; }  ///< the failure's own message

 private:
  int rank_;
  long task_;
  std::string detail_;
};

/// On ranks other than 0: rank 0 ended the run (its error is said there); end quietly with code().
class RunAborted : public std::runtime_error {
 public:
  explicit RunAborted(int code) : std::runtime_error("rank 0 ended the run"), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

/// How a result becomes bytes and back. Must be lossless (equal output for any number of ranks).
template <class Result>
struct TaskCodec {
  std::function<std::string(const Result&)> encode;
  std::function<Result(const std::string&)> decode;
};

class TaskExecutor {
 public:
  /// Threads: `pool`'s; ranks: `ranks` (the run's, messagePassing(), by default; nullptr alone).
  explicit TaskExecutor(ThreadPool& pool, MessagePassing* ranks = messagePassing());

  int rank() const { return ranks_ ? ranks_->rank() : 0; }
  int ranks() const { return ranks_ ? ranks_->size() : 1; }
  bool root() const { return rank() == 0; }
  unsigned threads() const { return pool_.size(); }

  /// Stop dealing once *cancel is set on rank 0 (Ctrl-C); a task should watch it too and return
  /// nullopt when it stopped unfinished.
  const std::atomic<bool>* cancel = nullptr;

  /// Runs task(0..count−1) and returns their results in task order on every rank; nullopt where a
  /// task returned nothing (cancelled) or was never started (interrupted). `on_result` is called
  /// on rank 0 alone, serialized, as each result arrives. `interrupted`, when given, is set on
  /// every rank alike: rank 0's cancel was set or some task returned nothing. Collective under
  /// mpirun: every rank calls it with the same count. A task's exception ends the batch (no new
  /// task starts; the running ones finish and are delivered) and is rethrown on its rank, and on
  /// every other rank as RankFailure.
  template <class Result>
  std::vector<std::optional<Result>> run(std::size_t count,
                                         const std::function<std::optional<Result>(std::size_t)>& task,
                                         const TaskCodec<Result>& codec,
                                         const std::function<void(std::size_t, const Result&)>& on_result = {},
                                         bool* interrupted = nullptr);

  /// Rank 0's `text` on every rank (collective): e.g. what rank 0 alone could read.
  std::string shareFromRoot(const std::string& text);

  /// For work that rank 0 alone decides (an optimizer's candidates, gains rank 0 tuned under a
  /// wall-clock budget): on rank 0, runs task(inputs[k]) for every input, the inputs crossing to
  /// the other ranks, which must be waiting in serve() with an equivalent task. Returns the results
  /// in input order (on rank 0; serve() discards them elsewhere). Alone it just runs them.
  template <class Input, class Result>
  std::vector<std::optional<Result>> runInputs(const std::vector<Input>& inputs,
                                               const std::function<std::optional<Result>(const Input&)>& task,
                                               const TaskCodec<Input>& input_codec, const TaskCodec<Result>& codec,
                                               const std::function<void(std::size_t, const Result&)>& on_result = {},
                                               bool* interrupted = nullptr);
  /// The other ranks' side of runInputs: runs every batch rank 0 sends until rank 0 calls
  /// endServing(). Returns at once on rank 0 and alone.
  template <class Input, class Result>
  void serve(const std::function<std::optional<Result>(const Input&)>& task, const TaskCodec<Input>& input_codec,
             const TaskCodec<Result>& codec);
  /// Rank 0: lets serve() return on every other rank.
  void endServing();

 private:
  static std::string packInputs(const std::vector<std::string>& inputs);
  static std::vector<std::string> unpackInputs(const std::string& message);
  using Payload = std::optional<std::string>;
  using BytesTask = std::function<Payload(std::size_t)>;
  using BytesSink = std::function<void(std::size_t, const std::string&)>;
  struct Batch {
    std::vector<Payload> payloads;
    bool interrupted = false;
  };
  /// Runs body(k) for every k that `take` gives, on every pool thread; returns when all are done.
  void dealLocally(const std::function<std::optional<std::size_t>()>& take,
                   const std::function<void(std::size_t)>& body, std::function<void()> on_idle = {});
  Batch runRoot(std::size_t count, const BytesTask& task, const BytesSink& sink);
  Batch runOther(std::size_t count, const BytesTask& task);
  bool cancelled() const { return cancel && cancel->load(); }

  ThreadPool& pool_;
  MessagePassing* ranks_;
};

/// The per-rank thread count for `--threads 0` (all cores): the cores shared among the ranks on
/// this machine (at least 1).
unsigned threadsPerRank();

/// Ends this rank's part of an MPI run (main(), once, with the exit status). When this rank failed
/// with an error of its own (`failure` not empty): rank 0 tells the others, which end with
/// RunAborted(status); another rank says so to `on_note` ("ejtune: rank 3: ...": the command line
/// writes it to terminalStderr()) and tells rank 0, whose batch ends with RankFailure. Then
/// MPI_Finalize. Does nothing in a process of its own.
void endRankRun(int status, const std::string& failure, const ProgressLine& on_note = {});

/// Stamps the number of ranks into a command's JSON output ("ranks": N).
inline constexpr const char* kRanksKey = "ranks";

template <class Result>
std::vector<std::optional<Result>> TaskExecutor::run(std::size_t count,
                                                     const std::function<std::optional<Result>(std::size_t)>& task,
                                                     const TaskCodec<Result>& codec,
                                                     const std::function<void(std::size_t, const Result&)>& on_result,
                                                     bool* interrupted) {
  std::vector<std::optional<Result>> results(count);
  if (ranks() == 1) {
    std::mutex lock;
    std::size_t next = 0;
    bool stop = false, missing = false;
    std::exception_ptr failure;
    dealLocally(
        [&]() -> std::optional<std::size_t> {
          std::lock_guard guard(lock);
          if (stop || cancelled() || next >= count) return std::nullopt;
          return next++;
        },
        [&](std::size_t k) {
          try {
            std::optional<Result> r = task(k);
            std::lock_guard guard(lock);
            if (!r) missing = true;
            else if (on_result) on_result(k, *r);
            results[k] = std::move(r);
          } catch (...) {
            std::lock_guard guard(lock);
            if (!failure) failure = std::current_exception();
            stop = true;
          }
        });
    if (failure) std::rethrow_exception(failure);
    if (interrupted) *interrupted = missing || cancelled() || next < count;
    return results;
  }
  const BytesTask bytes_task = [&](std::size_t k) -> Payload {
    std::optional<Result> r = task(k);
    if (!r) return std::nullopt;
    return codec.encode(*r);
  };
  Batch batch;
  if (root()) {
    batch = runRoot(count, bytes_task, [&](std::size_t k, const std::string& bytes) {
      if (on_result) on_result(k, codec.decode(bytes));
    });
  } else {
    batch = runOther(count, bytes_task);
  }
  for (std::size_t k = 0; k < count; ++k)
    if (batch.payloads[k]) results[k] = codec.decode(*batch.payloads[k]);
  if (interrupted) *interrupted = batch.interrupted;
  return results;
}

template <class Input, class Result>
std::vector<std::optional<Result>> TaskExecutor::runInputs(
    const std::vector<Input>& inputs, const std::function<std::optional<Result>(const Input&)>& task,
    const TaskCodec<Input>& input_codec, const TaskCodec<Result>& codec,
    const std::function<void(std::size_t, const Result&)>& on_result, bool* interrupted) {
  if (ranks() > 1) {
    std::vector<std::string> encoded;
    for (const Input& in : inputs) encoded.push_back(input_codec.encode(in));
    shareFromRoot(packInputs(encoded));
  }
  return run<Result>(
      inputs.size(), [&](std::size_t k) { return task(inputs[k]); }, codec, on_result, interrupted);
}

template <class Input, class Result>
void TaskExecutor::serve(const std::function<std::optional<Result>(const Input&)>& task,
                         const TaskCodec<Input>& input_codec, const TaskCodec<Result>& codec) {
  if (ranks() == 1 || root()) return;
  for (;;) {
    const std::string message = shareFromRoot(std::string());
    if (message.empty()) return;  // endServing()
    std::vector<Input> inputs;
    for (const std::string& bytes : unpackInputs(message)) inputs.push_back(input_codec.decode(bytes));
    run<Result>(inputs.size(), [&](std::size_t k) { return task(inputs[k]); }, codec);
  }
}

}  // namespace ejtune
