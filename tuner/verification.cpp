#include "tuner/verification.hpp"

#include <chrono>
#include <iostream>
#include <mutex>
#include <sstream>

#include "analysis/simulation_result.hpp"

namespace ejtune {

namespace {

nlohmann::json optionalJson(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }

VerificationSummary summarizeIf(const std::vector<ScenarioOutcome>& outcomes, int held_out) {
  std::vector<ScenarioOutcome> subset;
  for (const auto& o : outcomes)
    if (held_out < 0 || o.held_out == (held_out == 1)) subset.push_back(o);
  return summarize(subset);
}

}  // namespace

VerificationSummary summarize(const std::vector<ScenarioOutcome>& outcomes) {
  VerificationSummary s;
  s.scenarios = static_cast<int>(outcomes.size());
  double worst = 0.0, sum = 0.0;
  for (const auto& o : outcomes) {
    if (o.within_torque_limit) ++s.within_torque_limit;
    if (o.withinLimits()) ++s.within_limits;
    if (o.converged && o.min_time && *o.min_time > 0)
      s.worst_time_ratio = std::max(s.worst_time_ratio.value_or(0.0), *o.convergence_time / *o.min_time);
    if (!o.converged) continue;
    ++s.converged;
    worst = std::max(worst, *o.convergence_time);
    sum += *o.convergence_time;
  }
  if (s.allConverged()) {
    s.worst_time = worst;
    s.mean_time = sum / s.scenarios;
  } else {
    s.worst_time_ratio.reset();
  }
  return s;
}

nlohmann::json VerificationSummary::toJson() const {
  return {{"scenarios", scenarios},
          {"converged", converged},
          {"worst_time", optionalJson(worst_time)},
          {"mean_time", optionalJson(mean_time)},
          {"within_torque_limit", within_torque_limit},
          {"within_limits", within_limits},
          {"worst_time_ratio", optionalJson(worst_time_ratio)}};
}

VerificationSummary VerificationResult::tuning() const { return summarizeIf(outcomes, 0); }
VerificationSummary VerificationResult::heldOut() const { return summarizeIf(outcomes, 1); }

nlohmann::json VerificationResult::toJson() const {
  nlohmann::json j = all().toJson();
  j["all_converged"] = all().allConverged();
  j["tolerance"] = tolerance;
  j["torque_limit"] = limits.torque.size() ? toJsonArray(limits.torque) : nlohmann::json();
  j["limits"] = limitsJson(limits);
  j["tuning"] = tuning().toJson();
  j["held_out"] = heldOut().toJson();
  j["per_scenario"] = nlohmann::json::array();
  for (const auto& o : outcomes) j["per_scenario"].push_back(o.toJson());
  j["seconds"] = seconds;
  return j;
}

std::string VerificationResult::briefReport() const {
  const VerificationSummary s = all(), h = heldOut();
  std::ostringstream out;
  out << "verification: " << s.converged << "/" << s.scenarios << " scenarios converged";
  if (h.scenarios) out << " (held-out " << h.converged << "/" << h.scenarios << ")";
  if (s.worst_time) out << ", worst " << *s.worst_time << " s, mean " << *s.mean_time << " s";
  if (limits.any()) out << ", " << s.within_limits << "/" << s.scenarios << " within the limits";
  if (s.worst_time_ratio) out << ", worst t_c/t_min " << *s.worst_time_ratio;
  return out.str();
}

std::string VerificationResult::fullReport() const {
  std::ostringstream out;
  out << briefReport() << "\n";
  for (const auto& o : outcomes) out << "  " << o.briefReport() << "\n";
  out << "  (" << seconds << " s wall time)";
  return out.str();
}

VerificationResult verifyGains(const ElasticJointPlant& plant, const GainSet& set,
                               const std::vector<Scenario>& tuning, const std::vector<Scenario>& held_out,
                               const VerificationOptions& options, ThreadPool& pool) {
  const auto start = std::chrono::steady_clock::now();
  VerificationResult result;
  result.limits = options.run.limits;
  result.tolerance = options.run.tolerance;
  std::vector<std::pair<Scenario, bool>> all;
  for (const auto& s : tuning) all.emplace_back(s, false);
  for (const auto& s : held_out) all.emplace_back(s, true);
  result.outcomes.resize(all.size());
  std::mutex progress_mutex;
  pool.parallelFor(all.size(), [&](std::size_t k) {
    ScenarioOutcome o = runScenario(plant, set, all[k].first, options.run);
    o.held_out = all[k].second;
    if (options.progress) {
      std::lock_guard lock(progress_mutex);
      if (options.on_progress) options.on_progress(o.briefReport());
      else std::cerr << "verify: " << o.briefReport() << "\n";
    }
    result.outcomes[k] = std::move(o);
  });
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace ejtune
