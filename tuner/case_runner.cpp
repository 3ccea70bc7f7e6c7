#include "tuner/case_runner.hpp"

#include <algorithm>
#include <stdexcept>

#include "tuner/run_request.hpp"

namespace ejtune {

std::vector<CaseJob> caseJobs(const TuningCases& cases, const GainSet& set, const RunSettings& settings) {
  std::vector<CaseJob> jobs;
  jobs.reserve(cases.size());
  for (std::size_t k = 0; k < cases.size(); ++k) jobs.push_back({&cases.plant(k), set, cases.scenario(k), settings});
  return jobs;
}

std::vector<ScenarioOutcome> CaseRunner::runAll(const std::vector<CaseJob>& jobs) const {
  std::vector<ScenarioOutcome> outcomes;
  outcomes.reserve(jobs.size());
  for (auto& o : run(jobs)) outcomes.push_back(o ? std::move(*o) : ScenarioOutcome{});
  return outcomes;
}

std::vector<std::optional<ScenarioOutcome>> CaseRunner::run(const std::vector<CaseJob>& jobs,
                                                            const std::function<bool()>& skip) const {
  std::vector<std::optional<ScenarioOutcome>> outcomes(jobs.size());
  if (!distributed()) {
    pool_.parallelFor(jobs.size(), [&](std::size_t k) {
      if (skip && skip()) return;
      ScenarioOutcome o = runScenario(*jobs[k].plant, jobs[k].set, jobs[k].scenario, jobs[k].settings);
      o.held_out = jobs[k].held_out;
      outcomes[k] = std::move(o);
    });
    return outcomes;
  }
  std::lock_guard turn(*batch_);
  if (skip && skip()) return outcomes;
  std::vector<RunRequest> requests;
  requests.reserve(jobs.size());
  for (const CaseJob& job : jobs) {
    const auto at = std::find(served_.begin(), served_.end(), job.plant);
    if (at == served_.end()) throw std::logic_error("CaseRunner: a job's plant is not one the ranks serve");
    requests.push_back({static_cast<std::size_t>(at - served_.begin()), job.set, job.scenario, job.settings, job.held_out});
  }
  const std::atomic<bool>* cancel = jobs.empty() ? nullptr : jobs.front().settings.cancel;
  return runRequests(*executor_, served_, requests, {}, cancel);
}

}  // namespace ejtune
