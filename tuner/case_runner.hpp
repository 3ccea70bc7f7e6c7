// Where tune's simulations run: this process's threads, or under mpirun every rank's threads,
// rank 0 deciding each batch (an optimizer's candidates under a budget) and the other ranks
// serving it (run_request.hpp: they hold the same plants, so a run crosses as a plant index, the
// gains, the scenario and the settings). Stage 2's batches, the feasible starts, the robust probe
// and tune's verification all go through one CaseRunner.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "analysis/gain_set.hpp"
#include "model/elastic_plant.hpp"
#include "tuner/scenario_run.hpp"
#include "parallel/task_executor.hpp"
#include "parallel/thread_pool.hpp"
#include "tuner/tuning_cases.hpp"

namespace ejtune {

struct CaseJob {
  const ElasticJointPlant* plant = nullptr;
  GainSet set;
  Scenario scenario;
  RunSettings settings;
  bool held_out = false;
};

/// One job per case (plant k / m, scenario k % m), all with `set` and `settings`.
std::vector<CaseJob> caseJobs(const TuningCases& cases, const GainSet& set, const RunSettings& settings);

class CaseRunner {
 public:
  /// Alone: the pool's threads (implicit, so a ThreadPool serves wherever a runner is asked for).
  CaseRunner(ThreadPool& pool) : pool_(pool) {}  // NOLINT(google-explicit-constructor)
  /// Across the executor's ranks: every plant a job names must be one of `served`, which the
  /// serving ranks hold in the same order.
  CaseRunner(ThreadPool& pool, TaskExecutor& executor, std::vector<const ElasticJointPlant*> served)
      : pool_(pool), executor_(&executor), served_(std::move(served)), batch_(std::make_shared<std::mutex>()) {}

  /// Runs every job, results in job order; thread-safe (across ranks, batches take turns). `skip` (may be empty) is asked before a job starts —
  /// across ranks once per batch, on rank 0 — and a skipped job has no result.
  std::vector<std::optional<ScenarioOutcome>> run(const std::vector<CaseJob>& jobs,
                                                  const std::function<bool()>& skip = {}) const;

  /// run() without a skip, every result present (a cancelled run is an empty outcome).
  std::vector<ScenarioOutcome> runAll(const std::vector<CaseJob>& jobs) const;

  ThreadPool& pool() const { return pool_; }
  unsigned threads() const { return pool_.size(); }
  bool distributed() const { return executor_ && executor_->ranks() > 1; }

 private:
  ThreadPool& pool_;
  TaskExecutor* executor_ = nullptr;
  std::vector<const ElasticJointPlant*> served_;
  /// A batch across ranks is collective: stage 2's two drivers take turns (each batch has every rank).
  std::shared_ptr<std::mutex> batch_;
};

}  // namespace ejtune
