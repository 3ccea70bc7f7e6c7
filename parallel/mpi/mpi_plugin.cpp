// The OpenMPI side of parallel/message_passing.hpp, a plug-in (model/plugin.hpp): MPI's C API, from
// one thread (MPI_THREAD_FUNNELED), point-to-point messages of bytes on MPI_COMM_WORLD.
#include <mpi.h>

#include <climits>
#include <string>

#include "parallel/message_passing.hpp"

namespace {

class OpenMpi final : public ejtune::MessagePassing {
 public:
  bool start(int* argc, char*** argv, std::string* error) {
    int provided = 0;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
      *error = "MPI_Init_thread failed";
      return false;
    }
    // Errors come back as codes (said by error()), not as MPI's default abort of every rank.
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    return true;
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  bool send(int destination, int tag, const std::string& bytes) override {
    if (bytes.size() > static_cast<std::size_t>(INT_MAX)) return fail("a message over 2 GB");
    const int rc = MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, destination, tag, MPI_COMM_WORLD);
    return rc == MPI_SUCCESS || fail("MPI_Send to rank " + std::to_string(destination), rc);
  }

  bool tryReceive(int source, int& from, int& tag, std::string& bytes) override {
    int waiting = 0;
    MPI_Status status;
    int rc = MPI_Iprobe(source < 0 ? MPI_ANY_SOURCE : source, MPI_ANY_TAG, MPI_COMM_WORLD, &waiting, &status);
    if (rc != MPI_SUCCESS) return fail("MPI_Iprobe", rc);
    if (!waiting) return false;
    int count = 0;
    MPI_Get_count(&status, MPI_BYTE, &count);
    bytes.assign(static_cast<std::size_t>(count), '\0');
    rc = MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (rc != MPI_SUCCESS) return fail("MPI_Recv from rank " + std::to_string(status.MPI_SOURCE), rc);
    from = status.MPI_SOURCE;
    tag = status.MPI_TAG;
    return true;
  }

  void finalize() override {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Finalize();
  }
  void abort(int code) override { MPI_Abort(MPI_COMM_WORLD, code); }
  std::string error() const override { return error_; }

 private:
  bool fail(const std::string& what, int rc = MPI_SUCCESS) {
    error_ = what;
    if (rc != MPI_SUCCESS) {
      char text[MPI_MAX_ERROR_STRING];
      int length = 0;
      MPI_Error_string(rc, text, &length);
      error_ += ": " + std::string(text, static_cast<std::size_t>(length));
    }
    return false;
  }
  int rank_ = 0, size_ = 1;
  std::string error_;
};

}  // namespace

extern "C" {

int ejtune_message_passing_version() { return ejtune::kMessagePassingPluginVersion; }

ejtune::MessagePassing* ejtune_message_passing(int* argc, char*** argv, std::string* error) {
  try {
    static OpenMpi mpi;
    static const bool started = mpi.start(argc, argv, error);
    return started ? &mpi : nullptr;
  } catch (...) {
    *error = "the MPI plug-in failed to start";
    return nullptr;
  }
}

}
