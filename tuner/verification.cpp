#include "tuner/verification.hpp"

#include <chrono>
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
  TaskExecutor local(pool, nullptr);
  return verifyGains(plant, set, tuning, held_out, options, local);
}

VerificationResult verifyGains(const ElasticJointPlant& plant, const GainSet& set,
                               const std::vector<Scenario>& tuning, const std::vector<Scenario>& held_out,
                               const VerificationOptions& options, TaskExecutor& executor) {
  const auto start = std::chrono::steady_clock::now();
  VerificationResult result;
  result.limits = options.run.limits;
  result.tolerance = options.run.tolerance;
  std::vector<std::pair<Scenario, bool>> all;
  for (const auto& s : tuning) all.emplace_back(s, false);
  for (const auto& s : held_out) all.emplace_back(s, true);
  std::vector<std::optional<ScenarioOutcome>> outcomes = executor.run<ScenarioOutcome>(
      all.size(),
      [&](std::size_t k) -> std::optional<ScenarioOutcome> {
        ScenarioOutcome o = runScenario(plant, set, all[k].first, options.run);
        o.held_out = all[k].second;
        return o;
      },
      scenarioOutcomeCodec(),
      [&](std::size_t, const ScenarioOutcome& o) {  // serialized, on rank 0
        if (options.progress) sayLine(options.on_progress, "verify: " + o.briefReport());
      });
  for (auto& o : outcomes) result.outcomes.push_back(o ? std::move(*o) : ScenarioOutcome{});
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

namespace {

nlohmann::json vectorWire(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
Eigen::VectorXd vectorFromWire(const nlohmann::json& j) {
  const auto v = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
nlohmann::json optionalWire(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }
std::optional<double> optionalFromWire(const nlohmann::json& j) {
  return j.is_null() ? std::nullopt : std::optional<double>(j.get<double>());
}

}  // namespace

// Every field, so that a result that crossed between ranks equals the one that did not (the
// user-facing toJson() leaves some out). A field added to ScenarioOutcome must be added here.
TaskCodec<ScenarioOutcome> scenarioOutcomeCodec() {
  auto encode = [](const ScenarioOutcome& o) {
    const nlohmann::json j = {
        {"q0", vectorWire(o.scenario.q0)}, {"qd", vectorWire(o.scenario.qd)}, {"origin", o.scenario.origin},
        {"held_out", o.held_out}, {"converged", o.converged}, {"diverged", o.diverged},
        {"convergence_time", optionalWire(o.convergence_time)}, {"divergence_time", optionalWire(o.divergence_time)},
        {"divergence_reason", o.divergence_reason}, {"stop_reason", o.stop_reason}, {"cut_off", o.cut_off},
        {"iterations", o.iterations}, {"updates", o.updates}, {"peak_torque", vectorWire(o.peak_torque)},
        {"peak_demanded_torque", vectorWire(o.peak_demanded_torque)},
        {"peak_deflection", vectorWire(o.peak_deflection)}, {"peak_speed", vectorWire(o.peak_speed)},
        {"peak_spring_torque", vectorWire(o.peak_spring_torque)}, {"saturated_time", vectorWire(o.saturated_time)},
        {"within_torque_limit", o.within_torque_limit}, {"within_speed_limit", o.within_speed_limit},
        {"within_spring_torque_limit", o.within_spring_torque_limit}, {"limit_excess", o.limit_excess},
        {"limit_exceeded", o.limit_exceeded}, {"min_time", optionalWire(o.min_time)},
        {"final_error", o.final_error}, {"last_update_error", o.last_update_error}, {"horizon", o.horizon},
        {"steps", o.steps}};
    const std::vector<std::uint8_t> bytes = nlohmann::json::to_msgpack(j);
    return std::string(bytes.begin(), bytes.end());
  };
  auto decode = [](const std::string& bytes) {
    const nlohmann::json j = nlohmann::json::from_msgpack(bytes);
    ScenarioOutcome o;
    o.scenario.q0 = vectorFromWire(j.at("q0"));
    o.scenario.qd = vectorFromWire(j.at("qd"));
    o.scenario.origin = j.at("origin").get<std::string>();
    o.held_out = j.at("held_out").get<bool>();
    o.converged = j.at("converged").get<bool>();
    o.diverged = j.at("diverged").get<bool>();
    o.convergence_time = optionalFromWire(j.at("convergence_time"));
    o.divergence_time = optionalFromWire(j.at("divergence_time"));
    o.divergence_reason = j.at("divergence_reason").get<std::string>();
    o.stop_reason = j.at("stop_reason").get<std::string>();
    o.cut_off = j.at("cut_off").get<bool>();
    o.iterations = j.at("iterations").get<int>();
    o.updates = j.at("updates").get<long>();
    o.peak_torque = vectorFromWire(j.at("peak_torque"));
    o.peak_demanded_torque = vectorFromWire(j.at("peak_demanded_torque"));
    o.peak_deflection = vectorFromWire(j.at("peak_deflection"));
    o.peak_speed = vectorFromWire(j.at("peak_speed"));
    o.peak_spring_torque = vectorFromWire(j.at("peak_spring_torque"));
    o.saturated_time = vectorFromWire(j.at("saturated_time"));
    o.within_torque_limit = j.at("within_torque_limit").get<bool>();
    o.within_speed_limit = j.at("within_speed_limit").get<bool>();
    o.within_spring_torque_limit = j.at("within_spring_torque_limit").get<bool>();
    o.limit_excess = j.at("limit_excess").get<double>();
    o.limit_exceeded = j.at("limit_exceeded").get<std::string>();
    o.min_time = optionalFromWire(j.at("min_time"));
    o.final_error = j.at("final_error").get<double>();
    o.last_update_error = j.at("last_update_error").get<double>();
    o.horizon = j.at("horizon").get<double>();
    o.steps = j.at("steps").get<long>();
    return o;
  };
  return {encode, decode};
}

}  // namespace ejtune
