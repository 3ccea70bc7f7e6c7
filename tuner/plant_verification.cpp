#include "tuner/plant_verification.hpp"

#include <chrono>
#include <cstring>
#include <memory>
#include <random>
#include <sstream>

#include "model/uncertain_plant.hpp"

namespace ejtune {

std::vector<NamedPlant> plantSet(const Arm& arm, int count, std::uint64_t seed) {
  std::vector<NamedPlant> plants;
  if (count >= 1) plants.push_back({"heaviest+softest", heaviestSoftestCorner(arm)});
  if (count >= 2) plants.push_back({"lightest+stiffest", lightestStiffestCorner(arm)});
  std::mt19937_64 rng(seed);
  for (int k = 2; k < count; ++k)
    plants.push_back({"random:" + std::to_string(seed) + "#" + std::to_string(k - 1), samplePlant(arm, rng)});
  return plants;
}

PlantVerification verifyOnPlants(const Arm& arm, DriveModel model, const GainSet& set,
                                 const std::vector<Scenario>& scenarios, const std::vector<NamedPlant>& plants,
                                 const VerificationOptions& options, ThreadPool& pool,
                                 const std::vector<Scenario>& held_out) {
  TaskExecutor local(pool, nullptr);
  return verifyOnPlants(arm, model, set, scenarios, plants, options, local, held_out);
}

PlantVerification verifyOnPlants(const Arm& arm, DriveModel model, const GainSet& set,
                                 const std::vector<Scenario>& scenarios, const std::vector<NamedPlant>& plants,
                                 const VerificationOptions& options, TaskExecutor& executor,
                                 const std::vector<Scenario>& held_out) {
  // One batch, task k = plant k / S, scenario k % S (the tuning ones, then the held-out): the
  // work spreads over every rank even when each plant has fewer scenarios than there are cores.
  std::vector<std::pair<Scenario, bool>> each;  // a plant's scenarios, with held_out
  for (const auto& s : scenarios) each.emplace_back(s, false);
  for (const auto& s : held_out) each.emplace_back(s, true);
  std::vector<std::unique_ptr<const ElasticJointPlant>> concrete;
  for (const NamedPlant& p : plants)
    concrete.push_back(std::make_unique<const ElasticJointPlant>(plantFor(arm, p.parameters), model));
  const std::size_t S = each.size();
  struct Timed {
    ScenarioOutcome outcome;
    double seconds = 0.0;
  };
  const TaskCodec<ScenarioOutcome> outcome_codec = scenarioOutcomeCodec();
  const TaskCodec<Timed> codec{[&](const Timed& t) {
                                 std::string bytes(sizeof t.seconds, '\0');
                                 std::memcpy(bytes.data(), &t.seconds, sizeof t.seconds);
                                 return bytes + outcome_codec.encode(t.outcome);
                               },
                               [&](const std::string& bytes) {
                                 Timed t;
                                 std::memcpy(&t.seconds, bytes.data(), sizeof t.seconds);
                                 t.outcome = outcome_codec.decode(bytes.substr(sizeof t.seconds));
                                 return t;
                               }};
  const auto runs = executor.run<Timed>(
      plants.size() * S,
      [&](std::size_t k) -> std::optional<Timed> {
        const auto start = std::chrono::steady_clock::now();
        Timed t{runScenario(*concrete[k / S], set, each[k % S].first, options.run)};
        t.outcome.held_out = each[k % S].second;
        t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return t;
      },
      codec,
      [&](std::size_t k, const Timed& t) {
        if (options.progress) sayLine(options.on_progress, "verify: " + plants[k / S].name + ": " + t.outcome.briefReport());
      });

  std::vector<PlantOutcome> outcomes;
  for (std::size_t i = 0; i < plants.size(); ++i) {
    PlantOutcome outcome{plants[i], {}};
    outcome.verification.limits = options.run.limits;
    outcome.verification.tolerance = options.run.tolerance;
    for (std::size_t s = 0; s < S; ++s) {
      const auto& run = runs[i * S + s];
      outcome.verification.outcomes.push_back(run ? run->outcome : ScenarioOutcome{});
      if (run) outcome.verification.seconds += run->seconds;
    }
    outcomes.push_back(std::move(outcome));
  }
  return summarizePlants(std::move(outcomes));
}

PlantVerification summarizePlants(std::vector<PlantOutcome> outcomes) {
  PlantVerification result;
  double worst = 0.0;
  bool all = true;
  for (PlantOutcome& outcome : outcomes) {
    const VerificationSummary s = outcome.verification.all();
    if (s.allConverged()) {
      ++result.converged_plants;
      if (all && *s.worst_time > worst) {
        worst = *s.worst_time;
        result.worst_plant = outcome.plant.name;
      }
    } else if (all) {
      all = false;
      result.worst_plant = outcome.plant.name;  // the first plant that fails is the worst case
    }
    if (s.allWithinLimits()) ++result.within_limits_plants;
    result.plants.push_back(std::move(outcome));
  }
  if (all && !result.plants.empty()) result.worst_time = worst;
  return result;
}

nlohmann::json PlantVerification::toJson() const {
  nlohmann::json j;
  j["count"] = plants.size();
  j["converged"] = converged_plants;
  j["within_limits"] = within_limits_plants;
  j["worst_time"] = worst_time ? nlohmann::json(*worst_time) : nlohmann::json();
  j["worst_plant"] = worst_plant;
  j["per_plant"] = nlohmann::json::array();
  for (const PlantOutcome& o : plants) {
    nlohmann::json p = o.verification.toJson();
    p["plant"] = o.plant.name;
    p["parameters"] = o.plant.parameters.toJson();
    j["per_plant"].push_back(std::move(p));
  }
  return j;
}

std::string PlantVerification::briefReport() const {
  std::ostringstream s;
  s << "plants: " << converged_plants << "/" << plants.size() << " converge on every scenario";
  if (worst_time) s << ", worst t_c " << *worst_time << " s on " << worst_plant;
  else if (!worst_plant.empty()) s << "; not on " << worst_plant;
  s << ", " << within_limits_plants << "/" << plants.size() << " within the limits";
  return s.str();
}

std::string PlantVerification::fullReport() const {
  std::ostringstream s;
  s << briefReport() << "\n";
  for (const PlantOutcome& o : plants) s << "  " << o.plant.name << ": " << o.verification.briefReport() << "\n";
  return s.str();
}

std::string PlantVerification::table() const {
  std::ostringstream s;
  s.precision(10);
  s << "plant,payload_mass,stiffness_scale_min,stiffness_scale_max,mass_scale_min,mass_scale_max,converged,scenarios,"
       "worst_time,within_limits\n";
  for (const PlantOutcome& o : plants) {
    const PlantParameters& p = o.plant.parameters;
    const VerificationSummary v = o.verification.all();
    s << o.plant.name << "," << p.payload_mass << "," << p.stiffness_scale.minCoeff() << ","
      << p.stiffness_scale.maxCoeff() << "," << p.mass_scale.minCoeff() << "," << p.mass_scale.maxCoeff() << ","
      << v.converged << "," << v.scenarios << "," << (v.worst_time ? std::to_string(*v.worst_time) : "") << ","
      << v.within_limits << "\n";
  }
  return s.str();
}

}  // namespace ejtune
