#include "parallel/message_passing.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdlib>
#include <stdexcept>

#include "model/plugin.hpp"

#ifndef EJTUNE_MPI_PLUGIN_BUILD_PATH
#define EJTUNE_MPI_PLUGIN_BUILD_PATH ""
#endif

namespace ejtune {
namespace {

MessagePassing* current = nullptr;
bool finished = false;
int terminal_stderr = 2;  // a silenced rank keeps a copy of its stderr here

bool hasEnv(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0';
}

}  // namespace

bool launchedAsRank() {
#ifdef EJTUNE_HAVE_MPI
  return hasEnv("OMPI_COMM_WORLD_SIZE") || hasEnv("PMIX_RANK");
#else
  return false;
#endif
}

bool launchedAsRankSupported() {
#ifdef EJTUNE_HAVE_MPI
  return true;
#else
  return false;
#endif
}

void startMessagePassing(int* argc, char*** argv) {
  if (current != nullptr || !launchedAsRank()) return;
  static const PluginSpec spec{"libejtune_mpi.so", "EJTUNE_MPI_PLUGIN", EJTUNE_MPI_PLUGIN_BUILD_PATH,
                               "ejtune_message_passing", kMessagePassingPluginVersion,
                               "running under mpirun"};
  auto entry = reinterpret_cast<MessagePassingEntry>(pluginEntry(spec));
  std::string error;
  current = entry(argc, argv, &error);
  if (current == nullptr) throw std::runtime_error("cannot start MPI: " + error);
  if (current->rank() != 0) {
    terminal_stderr = ::dup(2);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) {
      ::dup2(null, 1);
      ::dup2(null, 2);
      ::close(null);
    }
  }
}

MessagePassing* messagePassing() { return finished ? nullptr : current; }

int processRank() { return current ? current->rank() : 0; }
int processRanks() { return current ? current->size() : 1; }

int localRanks() {
  if (current == nullptr) return 1;
  const char* v = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
  const int n = v ? std::atoi(v) : 0;
  return n > 0 ? n : 1;
}

int terminalStderr() { return terminal_stderr >= 0 ? terminal_stderr : 2; }

void finishMessagePassing() {
  if (current == nullptr || finished) return;
  finished = true;
  current->finalize();
}

}  // namespace ejtune
