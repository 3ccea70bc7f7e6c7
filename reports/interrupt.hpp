// Ctrl-C as a request to stop: the first SIGINT sets a flag that long runs poll (simulations
// through SimulationOptions::cancel, the region sampler between points), so that every finished
// point is kept. A second SIGINT falls back to the default action and ends the process. The
// handlers that write a message and exit are the command line's (cli/interrupt_exit.hpp).
#pragma once

#include <atomic>

namespace ejtune {

/// Installs the handler (idempotent) and returns the flag it sets.
const std::atomic<bool>& installInterruptFlag();

/// For every rank of an MPI run that can stop between steps (tune): SIGTERM, which mpirun sends
/// every rank when it is interrupted (and SIGKILL odls_base_sigkill_timeout later, 1 s by
/// default), sets the same flag as the first Ctrl-C. A second SIGTERM ends the process.
void interruptOnTermination();

/// True once Ctrl-C was pressed with the handler installed (false if it never was installed).
bool interruptRequested();

}  // namespace ejtune
