#include "analysis/sampled_check.hpp"

#include <sstream>

#include "analysis/simulation_result.hpp"  // toJsonArray
#include "model/elastic_plant.hpp"
#include "model/sampling_rules.hpp"

namespace ejtune {

namespace {

nlohmann::json stabilityJson(const SampledStability& s) {
  nlohmann::json j = {{"rho", s.rho}, {"stable", s.stable}};
  j["min_rate"] = s.min_rate ? nlohmann::json(*s.min_rate) : nlohmann::json();
  j["max_delay"] = s.max_delay ? nlohmann::json(*s.max_delay) : nlohmann::json();
  if (s.min_rate_below_range) j["min_rate_below_range"] = true;
  if (s.max_delay_at_cap) j["max_delay_at_cap"] = true;
  j["settle_time"] = s.stable ? nlohmann::json(s.settleTime()) : nlohmann::json();
  return j;
}

// The worst case over the points: the largest ρ, the highest lowest-rate, the smallest largest-delay.
SampledStability worstOf(const std::vector<SampledStability>& all) {
  SampledStability w = all.front();
  for (const SampledStability& s : all) {
    if (s.rho > w.rho) w.rho = s.rho;
    w.stable = w.stable && s.stable;
    if (!s.min_rate) w.min_rate.reset();
    else if (w.min_rate && *s.min_rate > *w.min_rate) w.min_rate = s.min_rate;
    w.min_rate_below_range = w.min_rate_below_range && s.min_rate_below_range;
    if (!s.max_delay) w.max_delay.reset();
    else if (w.max_delay && *s.max_delay < *w.max_delay) w.max_delay = s.max_delay;
    w.max_delay_at_cap = w.max_delay_at_cap && s.max_delay_at_cap;
  }
  return w;
}

}  // namespace

SampledCheck checkSampledLoop(const Arm& arm, const IterativeGains& gains, const std::vector<Eigen::VectorXd>& points) {
  SampledCheck c;
  c.sampling = arm.sampling;
  c.points = points;
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  const Eigen::VectorXd kp_prime = gains.kp / gains.beta;
  for (const Eigen::VectorXd& q : points)
    c.at_point.push_back(analyseSampledLoop(linearizePlant(plant, q), kp_prime, gains.kd, arm.sampling));
  c.worst = worstOf(c.at_point);
  c.undamped = arm.drives.damping.isZero() && arm.drives.link_friction.isZero();
  return c;
}

nlohmann::json SampledCheck::toJson() const {
  nlohmann::json j = stabilityJson(worst);
  j["rate"] = sampling.rate;
  j["delay"] = sampling.delay;
  j["controller"] = samplingJson(sampling);
  j["undamped_joints"] = undamped;
  j["points"] = nlohmann::json::array();
  for (size_t i = 0; i < points.size(); ++i) {
    nlohmann::json p = stabilityJson(at_point[i]);
    p["q"] = toJsonArray(points[i]);
    j["points"].push_back(p);
  }
  return j;
}

std::string SampledCheck::briefReport() const {
  std::ostringstream s;
  s << "sampled loop (" << samplingText(sampling) << "): ρ_sampled = " << worst.rho << " — "
    << (worst.stable ? "stable" : "UNSTABLE as sampled") << " at " << points.size()
    << (points.size() == 1 ? " rest point" : " rest points") << "; lowest stable rate ";
  if (worst.min_rate) s << (worst.min_rate_below_range ? "≤ " : "") << *worst.min_rate << " Hz";
  else s << "none up to 1 MHz";
  s << ", largest stable delay ";
  if (worst.max_delay) s << (worst.max_delay_at_cap ? "≥ " : "") << *worst.max_delay << " samples";
  else s << "none (unstable without delay)";
  s << "\n  exact for the linearised loop at those points (no noise, no saturation, small deviations)";
  if (undamped && !worst.stable)
    s << "\n  note: the arm's joints have no damping (joints.damping, link_friction = 0): its elastic modes are "
         "damped only through the motor, and the sampled loop's lag can undo that; real gears dissipate";
  return s.str();
}

}  // namespace ejtune
