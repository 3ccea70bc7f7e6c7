#include "tuner/plant_verification.hpp"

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
  PlantVerification result;
  double worst = 0.0;
  bool all = true;
  for (const NamedPlant& p : plants) {
    const Arm concrete = plantFor(arm, p.parameters);
    const ElasticJointPlant plant(concrete, model);
    PlantOutcome outcome{p, verifyGains(plant, set, scenarios, held_out, options, pool)};
    const VerificationSummary s = outcome.verification.all();
    if (s.allConverged()) {
      ++result.converged_plants;
      if (all && *s.worst_time > worst) {
        worst = *s.worst_time;
        result.worst_plant = p.name;
      }
    } else if (all) {
      all = false;
      result.worst_plant = p.name;  // the first plant that fails is the worst case
    }
    if (s.allWithinLimits()) ++result.within_limits_plants;
    result.plants.push_back(std::move(outcome));
  }
  if (all && !plants.empty()) result.worst_time = worst;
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
