// Message passing between the processes of one run under `mpirun` (issue 14): the few calls the
// task executor needs, behind the plug-in boundary of model/plugin.hpp. OpenMPI's libraries cost
// a process that never uses them ~2.6 ms of loading (hyperfine: a main() linked with libmpi,
// 4.0 ms, against 1.4 ms), and MPI_Init without mpirun (singleton mode) ~360 ms, because it
// starts a runtime daemon — against a ~10-ms `simulate`. So the plug-in (parallel/mpi/) is loaded,
// and MPI initialised, only when mpirun (or another PMIx launcher) started this process.
//
// Only the thread that called startMessagePassing calls into it (MPI_THREAD_FUNNELED): worker
// threads compute, the main thread talks.
#pragma once

#include <string>

namespace ejtune {

/// The plug-in's interface: plain data and virtual calls, no exception crosses it.
class MessagePassing {
 public:
  virtual ~MessagePassing() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// Sends `bytes` to `destination`; returns when the buffer could be reused. False on failure
  /// (then error() says why).
  virtual bool send(int destination, int tag, const std::string& bytes) = 0;
  /// Receives a message that is waiting from `source` (−1: from anyone), any tag; false when
  /// none is waiting (or on failure: error() is then not empty). Never blocks for long.
  virtual bool tryReceive(int source, int& from, int& tag, std::string& bytes) = 0;
  /// MPI_Finalize. Call once, at the end.
  virtual void finalize() = 0;
  /// MPI_Abort: ends every process of the run with `code`.
  virtual void abort(int code) = 0;
  virtual std::string error() const = 0;
};

/// The plug-in's entry point (`ejtune_message_passing`), its version and file.
inline constexpr int kMessagePassingPluginVersion = 1;
using MessagePassingEntry = MessagePassing* (*)(int* argc, char*** argv, std::string* error);

/// True when a launcher started this process as one rank of a run (OMPI_COMM_WORLD_SIZE or
/// PMIX_RANK in the environment) and ejtune was built with MPI.
bool launchedAsRank();

/// True when ejtune was built with MPI (EJTUNE_MPI).
bool launchedAsRankSupported();

/// Loads the plug-in and initialises MPI when launchedAsRank(), else does nothing. On every rank
/// but 0 it sends stdout and stderr to /dev/null (rank 0 alone prints; terminalStderr() still
/// reaches the terminal). This is the launch's plumbing, not output: it writes nothing itself. Throws std::runtime_error when the plug-in or MPI cannot start. Call once, from
/// main(), before any other thread starts.
void startMessagePassing(int* argc, char*** argv);

/// The run's message passing, or nullptr in a process of its own.
MessagePassing* messagePassing();

/// This process's rank (0 alone) and the number of ranks (1 alone).
int processRank();
int processRanks();
/// Ranks of the run on this machine (OMPI_COMM_WORLD_LOCAL_SIZE), 1 alone.
int localRanks();

/// The descriptor of the terminal's stderr, even on a silenced rank (a copy kept before the
/// silencing): where the command line says a rank's own failure. 2 in a process of its own.
int terminalStderr();

/// MPI_Finalize when it was started (idempotent).
void finishMessagePassing();

}  // namespace ejtune
