#include "tuner/robustness.hpp"

#include <sstream>

#include "model/uncertain_plant.hpp"

namespace ejtune {

TuningCases TuningPlants::cases(const std::vector<Scenario>& scenarios) const {
  std::vector<const ElasticJointPlant*> p;
  for (const auto& plant : plants) p.push_back(plant.get());
  return TuningCases(std::move(p), scenarios);
}

TuningPlants tuningPlants(const Arm& arm, DriveModel model, int count, std::uint64_t seed) {
  TuningPlants t;
  t.named = plantSet(arm, count, seed);
  for (const NamedPlant& p : t.named) t.plants.push_back(std::make_unique<ElasticJointPlant>(plantFor(arm, p.parameters), model));
  return t;
}

std::vector<const ElasticJointPlant*> TunePlantList::all() const {
  std::vector<const ElasticJointPlant*> list{nominal.get()};
  for (const TuningPlants* set : {&tuning, &probe, &verification})
    for (const auto& p : set->plants) list.push_back(p.get());
  return list;
}

TunePlantList tunePlantList(const Arm& arm, DriveModel model, const RobustOptions& options) {
  TunePlantList list;
  list.nominal = std::make_unique<ElasticJointPlant>(arm, model);
  if (arm.uncertainty.empty()) return list;
  list.tuning = tuningPlants(arm, model, options.tuning_plants, options.plant_seed);
  list.probe = tuningPlants(arm, model, 2 + std::max(0, options.probe_plants), options.plant_seed + 2);
  // The probe's corners are the tuning set's: only its random plants are probed.
  list.probe.named.erase(list.probe.named.begin(), list.probe.named.begin() + std::min<std::size_t>(2, list.probe.named.size()));
  list.probe.plants.erase(list.probe.plants.begin(), list.probe.plants.begin() + std::min<std::size_t>(2, list.probe.plants.size()));
  list.verification = tuningPlants(arm, model, options.verification_plants, options.plant_seed + 1);
  return list;
}

namespace {

nlohmann::json optionalNumber(const std::optional<double>& x) { return x ? nlohmann::json(*x) : nlohmann::json(); }

}  // namespace

nlohmann::json RobustnessReport::toJson(const std::function<nlohmann::json(const GainSet&)>& gains_json) const {
  nlohmann::json j;
  j["tuning_plants"] = nlohmann::json::array();
  for (const NamedPlant& p : tuning_plants)
    j["tuning_plants"].push_back({{"plant", p.name}, {"parameters", p.parameters.toJson()}});
  j["added_plant"] = added_plant ? nlohmann::json(*added_plant) : nlohmann::json();
  j["probe_worst_time"] = optionalNumber(probe_worst_time);
  j["verification"] = plants ? plants->toJson() : nlohmann::json();
  j["nominal_plant_worst_time"] = optionalNumber(robust_nominal_worst_time);
  j["worst_time"] = plants ? optionalNumber(plants->worst_time) : nlohmann::json();
  if (nominal) {
    nlohmann::json n;
    n["gains"] = gains_json(nominal->gains);
    n["nominal_plant_worst_time"] = optionalNumber(nominal->nominal_worst_time);
    n["verification"] = nominal->plants ? nominal->plants->toJson() : nlohmann::json();
    n["worst_time"] = nominal->plants ? optionalNumber(nominal->plants->worst_time) : nlohmann::json();
    n["note"] = nominal->note.empty() ? nlohmann::json() : nlohmann::json(nominal->note);
    j["nominal_optimum"] = std::move(n);
    // What robustness costs on the nominal plant: the robust gains' worst t_c there minus the
    // nominal optimum's.
    j["cost"] = robust_nominal_worst_time && nominal->nominal_worst_time
                    ? nlohmann::json(*robust_nominal_worst_time - *nominal->nominal_worst_time)
                    : nlohmann::json();
  } else {
    j["nominal_optimum"] = nullptr;
    j["cost"] = nullptr;
  }
  return j;
}

std::string RobustnessReport::briefReport() const {
  std::ostringstream s;
  s << "robust: tuned on " << tuning_plants.size() << " plants";
  if (added_plant) s << " (" << *added_plant << " joined after the probe)";
  if (plants) s << "; verified on " << plants->briefReport();
  if (robust_nominal_worst_time) s << "; on the nominal plant " << *robust_nominal_worst_time << " s";
  if (nominal) {
    s << "\nnominal optimum (tuned without the uncertainty): ";
    if (!nominal->note.empty()) s << nominal->note;
    if (nominal->nominal_worst_time) s << *nominal->nominal_worst_time << " s on the nominal plant";
    if (nominal->plants) s << "; on the verification " << nominal->plants->briefReport();
  }
  return s.str();
}

}  // namespace ejtune
