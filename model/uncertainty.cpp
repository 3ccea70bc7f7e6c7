#include "model/uncertainty.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <sstream>

#include "model/input_error.hpp"
#include "model/yaml_reader.hpp"

namespace ejtune {

namespace {

std::string text(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

}  // namespace

nlohmann::json Uncertainty::toJson() const {
  nlohmann::json j;
  if (payload) {
    j["payload"] = {{"mass", {payload->mass_lower, payload->mass_upper}},
                    {"at", std::vector<double>(payload->at.data(), payload->at.data() + payload->at.size())}};
  } else {
    j["payload"] = nullptr;
  }
  j["stiffness"] = stiffness_tolerance;
  j["mass"] = mass_tolerance;
  return j;
}

PlantParameters PlantParameters::nominal(int n) {
  PlantParameters p;
  p.stiffness_scale = Eigen::VectorXd::Ones(n);
  p.mass_scale = Eigen::VectorXd::Ones(n);
  return p;
}

nlohmann::json PlantParameters::toJson() const {
  const auto list = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  return {{"payload_mass", payload_mass},
          {"stiffness_scale", list(stiffness_scale)},
          {"mass_scale", list(mass_scale)}};
}

std::string toleranceProblem(double r) {
  if (!std::isfinite(r)) return "must be a finite number";
  if (r < 0.0) return "must be at least 0 (a relative tolerance), got " + text(r);
  if (r >= 1.0) return "must be below 1 (a tolerance of 1 or more allows zero or negative values), got " + text(r);
  return "";
}

std::string payloadMassProblem(double lower, double upper) {
  if (!std::isfinite(lower) || !std::isfinite(upper)) return "must be finite";
  if (lower < 0.0) return "a mass must be non-negative, got " + text(lower);
  if (lower > upper) return "lower end " + text(lower) + " is above the upper end " + text(upper);
  return "";
}

Uncertainty readUncertainty(const YAML::Node& node, const std::string& path, bool planar) {
  const YamlFieldReader r(path);
  r.requireMap(node, "uncertainty");
  r.rejectUnknownKeys(node, "uncertainty.", {"payload", "stiffness", "mass"});
  Uncertainty u;
  if (const YAML::Node payload = node["payload"]) {
    const std::string prefix = "uncertainty.payload.";
    r.requireMap(payload, "uncertainty.payload");
    r.rejectUnknownKeys(payload, prefix, {"mass", "at"});
    const YAML::Node mass = payload["mass"];
    if (!mass) r.fail(payload, prefix + "mass", "is required: [lo, hi] in kg (or one number)");
    PayloadUncertainty p;
    if (mass.IsSequence()) {
      if (mass.size() != 2) r.fail(mass, prefix + "mass", "must be a pair [lo, hi] in kg (or one number)");
      p.mass_lower = r.number(mass[0], prefix + "mass[0]");
      p.mass_upper = r.number(mass[1], prefix + "mass[1]");
    } else {
      p.mass_lower = p.mass_upper = r.number(mass, prefix + "mass");
    }
    if (const std::string problem = payloadMassProblem(p.mass_lower, p.mass_upper); !problem.empty())
      r.fail(mass, prefix + "mass", problem);
    if (const YAML::Node at = payload["at"]) {
      const size_t want = planar ? 2 : 3;
      const std::string shape = planar ? "a pair [along, across] in metres (planar arm)"
                                       : "a triple [x, y, z] in metres, in the last link's frame (URDF arm)";
      if (!at.IsSequence() || at.size() != want) r.fail(at, prefix + "at", "must be " + shape);
      p.at.resize(static_cast<int>(want));
      for (size_t i = 0; i < want; ++i) p.at[static_cast<int>(i)] = r.number(at[i], prefix + "at[" + std::to_string(i) + "]");
    }
    u.payload = p;
  }
  for (const char* key : {"stiffness", "mass"}) {
    const YAML::Node value = node[key];
    if (!value) continue;
    const std::string field = std::string("uncertainty.") + key;
    const double tolerance = r.number(value, field);
    if (const std::string problem = toleranceProblem(tolerance); !problem.empty()) r.fail(value, field, problem);
    (std::string(key) == "stiffness" ? u.stiffness_tolerance : u.mass_tolerance) = tolerance;
  }
  return u;
}

}  // namespace ejtune
