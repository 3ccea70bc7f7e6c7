// Ctrl-C as a request to stop: the first SIGINT sets a flag that long runs poll (simulations
// through SimulationOptions::cancel, the region sampler between points), so that every finished
// point is kept. A second SIGINT falls back to the default action and ends the process.
#pragma once

#include <atomic>

namespace ejtune {

/// Installs the handler (idempotent) and returns the flag it sets.
const std::atomic<bool>& installInterruptFlag();

}  // namespace ejtune
