#include "tuner/run_request.hpp"

#include <stdexcept>
#include <string>

#include "tuner/verification.hpp"

namespace ejtune {
namespace {

nlohmann::json wire(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
Eigen::VectorXd vector(const nlohmann::json& j) {
  const auto v = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

std::optional<ScenarioOutcome> run(const std::vector<const ElasticJointPlant*>& plants, const RunRequest& request,
                                   const std::atomic<bool>* cancel) {
  if (request.plant >= plants.size())
    throw std::runtime_error("a run request names plant " + std::to_string(request.plant) + " of " +
                             std::to_string(plants.size()));
  RunSettings settings = request.settings;
  settings.cancel = cancel;
  ScenarioOutcome o = runScenario(*plants[request.plant], request.set, request.scenario, settings);
  o.held_out = request.held_out;
  return o;
}

}  // namespace

TaskCodec<RunRequest> runRequestCodec() {
  auto encode = [](const RunRequest& r) {
    const GainSet& g = r.set;
    const RunSettings& s = r.settings;
    const nlohmann::json j = {
        {"plant", r.plant},
        {"kp", wire(g.gains.kp)}, {"kd", wire(g.gains.kd)}, {"beta", g.gains.beta},
        {"gamma", g.gamma ? nlohmann::json(*g.gamma) : nlohmann::json()},
        {"trigger", static_cast<int>(g.trigger.kind)}, {"period", g.trigger.period},
        {"threshold", g.trigger.threshold}, {"min_dwell", g.trigger.min_dwell},
        {"ramp", g.ramp}, {"ramp_speed", wire(g.ramp_speed)},
        {"q0", wire(r.scenario.q0)}, {"qd", wire(r.scenario.qd)}, {"origin", r.scenario.origin},
        {"tolerance", s.tolerance}, {"torque_limit", wire(s.limits.torque)}, {"speed_limit", wire(s.limits.speed)},
        {"spring_torque_limit", wire(s.limits.spring_torque)}, {"stop_on_limit", s.stop_on_limit},
        {"min_horizon", s.min_horizon}, {"max_horizon", s.max_horizon}, {"adaptive", s.adaptive},
        {"absolute_tolerance", s.absolute_tolerance}, {"relative_tolerance", s.relative_tolerance},
        {"integrator", static_cast<int>(s.integrator)}, {"max_steps_per_second", s.max_steps_per_second},
        {"stop_when_converged", s.stop_when_converged}, {"converge_by", s.converge_by},
        {"max_seconds", s.max_seconds}, {"held_out", r.held_out},
        {"rate", s.sampling.rate}, {"delay", s.sampling.delay}, {"velocity_filter", s.sampling.velocity_filter},
        {"position_noise", s.sampling.position_noise}, {"quantization", s.sampling.quantization},
        {"noise_seed", s.sampling.noise_seed}};
    const std::vector<std::uint8_t> bytes = nlohmann::json::to_msgpack(j);
    return std::string(bytes.begin(), bytes.end());
  };
  auto decode = [](const std::string& bytes) {
    const nlohmann::json j = nlohmann::json::from_msgpack(bytes);
    RunRequest r;
    r.plant = j.at("plant").get<std::size_t>();
    GainSet& g = r.set;
    g.gains.kp = vector(j.at("kp"));
    g.gains.kd = vector(j.at("kd"));
    g.gains.beta = j.at("beta").get<double>();
    if (!j.at("gamma").is_null()) g.gamma = j.at("gamma").get<double>();
    g.trigger.kind = static_cast<UpdateTrigger::Kind>(j.at("trigger").get<int>());
    g.trigger.period = j.at("period").get<double>();
    g.trigger.threshold = j.at("threshold").get<double>();
    g.trigger.min_dwell = j.at("min_dwell").get<double>();
    g.ramp = j.at("ramp").get<double>();
    g.ramp_speed = vector(j.at("ramp_speed"));
    r.scenario.q0 = vector(j.at("q0"));
    r.scenario.qd = vector(j.at("qd"));
    r.scenario.origin = j.at("origin").get<std::string>();
    RunSettings& s = r.settings;
    s.tolerance = j.at("tolerance").get<double>();
    s.limits.torque = vector(j.at("torque_limit"));
    s.limits.speed = vector(j.at("speed_limit"));
    s.limits.spring_torque = vector(j.at("spring_torque_limit"));
    s.stop_on_limit = j.at("stop_on_limit").get<bool>();
    s.min_horizon = j.at("min_horizon").get<double>();
    s.max_horizon = j.at("max_horizon").get<double>();
    s.adaptive = j.at("adaptive").get<bool>();
    s.absolute_tolerance = j.at("absolute_tolerance").get<double>();
    s.relative_tolerance = j.at("relative_tolerance").get<double>();
    s.integrator = static_cast<Integrator>(j.at("integrator").get<int>());
    s.max_steps_per_second = j.at("max_steps_per_second").get<double>();
    s.stop_when_converged = j.at("stop_when_converged").get<bool>();
    s.converge_by = j.at("converge_by").get<double>();
    s.max_seconds = j.at("max_seconds").get<double>();
    r.held_out = j.at("held_out").get<bool>();
    s.sampling.rate = j.at("rate").get<double>();
    s.sampling.delay = j.at("delay").get<int>();
    s.sampling.velocity_filter = j.at("velocity_filter").get<double>();
    s.sampling.position_noise = j.at("position_noise").get<double>();
    s.sampling.quantization = j.at("quantization").get<double>();
    s.sampling.noise_seed = j.at("noise_seed").get<std::uint64_t>();
    return r;
  };
  return {encode, decode};
}

std::vector<std::optional<ScenarioOutcome>> runRequests(
    TaskExecutor& executor, const std::vector<const ElasticJointPlant*>& plants, const std::vector<RunRequest>& requests,
    const std::function<void(std::size_t, const ScenarioOutcome&)>& on_result, const std::atomic<bool>* cancel) {
  return executor.runInputs<RunRequest, ScenarioOutcome>(
      requests, [&](const RunRequest& r) { return run(plants, r, cancel); }, runRequestCodec(),
      scenarioOutcomeCodec(), on_result);
}

void serveRunRequests(TaskExecutor& executor, const std::vector<const ElasticJointPlant*>& plants,
                      const std::atomic<bool>* cancel) {
  executor.serve<RunRequest, ScenarioOutcome>([&](const RunRequest& r) { return run(plants, r, cancel); },
                                              runRequestCodec(), scenarioOutcomeCodec());
}

}  // namespace ejtune
