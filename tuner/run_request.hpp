// A scenario run that rank 0 alone decides (issue 14): which plant, the gains, the scenario and
// the run's settings, as the input of TaskExecutor::runInputs. For work whose batches come from
// one process's decisions — tune's stage-2 candidate batches (an optimizer under a wall-clock
// budget) and the verification of the gains it found — so that the other ranks need not repeat
// the tuning in step: they build the same plants and serve the runs rank 0 asks for.
//
//   rank 0:              runRequests(executor, plants, requests) ... executor.endServing();
//   every other rank:    serveRunRequests(executor, plants);
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "analysis/gain_set.hpp"
#include "model/elastic_plant.hpp"
#include "tuner/scenario_run.hpp"
#include "parallel/task_executor.hpp"

namespace ejtune {

struct RunRequest {
  std::size_t plant = 0;  ///< index into the plants both sides hold (0: the nominal one)
  GainSet set;
  Scenario scenario;
  RunSettings settings;   ///< every field crosses but `cancel`: each rank watches its own
  bool held_out = false;  ///< copied into the outcome
};

/// Every field (MessagePack), losslessly.
TaskCodec<RunRequest> runRequestCodec();

/// On rank 0 (or alone): runScenario for every request on the executor's ranks and threads, in
/// request order; on_result on rank 0 as each arrives. `cancel` is each request's (rank 0's).
std::vector<std::optional<ScenarioOutcome>> runRequests(
    TaskExecutor& executor, const std::vector<const ElasticJointPlant*>& plants,
    const std::vector<RunRequest>& requests,
    const std::function<void(std::size_t, const ScenarioOutcome&)>& on_result = {},
    const std::atomic<bool>* cancel = nullptr);

/// On every other rank: serves runRequests until rank 0 calls executor.endServing().
void serveRunRequests(TaskExecutor& executor, const std::vector<const ElasticJointPlant*>& plants,
                      const std::atomic<bool>* cancel = nullptr);

}  // namespace ejtune
