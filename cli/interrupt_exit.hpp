// Interrupts that end the process, with a message: the command line's alone (the library only
// sets a flag that long runs poll, reports/interrupt.hpp; it neither writes nor exits).
#pragma once

namespace ejtune::cli {

/// For a run that cannot stop between steps (tune): Ctrl-C writes `message` (and `json`, when not
/// empty, to stdout) and ends the process with status 130 at once. Both strings must outlive the run.
void installInterruptExit(const char* message, const char* json);

/// For rank 0 of an MPI run: mpirun answers Ctrl-C, or a rank that died, with SIGTERM to every
/// rank (and SIGKILL soon after); on SIGTERM write `message` to stderr and end with status 130.
/// `message` must outlive the run.
void installTerminationNote(const char* message);

}  // namespace ejtune::cli
