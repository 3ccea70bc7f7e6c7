#include "reports/region_axes.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "model/expression.hpp"
#include "model/input_error.hpp"
#include "model/uncertain_plant.hpp"

namespace ejtune {
namespace {

struct AxisInfo {
  RegionAxisName name;
  const char* key;
  const char* label;
};

const AxisInfo kAxes[] = {
    {RegionAxisName::stiffness_scale, "stiffness_scale", "stiffness scale s (K = s K_0)"},
    {RegionAxisName::kp_scale, "kp_scale", "K_P scale k (K_P = k K_{P,0})"},
    {RegionAxisName::kd_scale, "kd_scale", "K_D scale (K_D = c K_{D,0})"},
    {RegionAxisName::beta, "beta", "β"},
    {RegionAxisName::gamma, "gamma", "γ"},
    {RegionAxisName::period, "period", "timer period T [s]"},
    {RegionAxisName::payload, "payload", "payload up to m [kg]"},
    {RegionAxisName::stiffness_tolerance, "stiffness_tolerance", "stiffness tolerance r (K_i within ±r)"},
    {RegionAxisName::control_rate, "control_rate", "control rate [Hz]"},
    {RegionAxisName::delay, "delay", "delay [samples]"},
};

const AxisInfo& info(RegionAxisName name) {
  for (const auto& a : kAxes)
    if (a.name == name) return a;
  return kAxes[0];
}

void apply(RegionSetting& s, RegionAxisName name, double v) {
  switch (name) {
    case RegionAxisName::stiffness_scale: s.stiffness *= v; break;
    case RegionAxisName::kp_scale: s.set.gains.kp *= v; break;
    case RegionAxisName::kd_scale: s.set.gains.kd *= v; break;
    case RegionAxisName::beta: s.set.gains.beta = v; break;
    case RegionAxisName::gamma: s.set.gamma = v; break;
    case RegionAxisName::period: s.set.trigger.period = v; break;
    case RegionAxisName::payload: {
      PayloadUncertainty p = s.uncertainty.payload.value_or(PayloadUncertainty{});
      p.mass_lower = std::min(p.mass_lower, v);
      p.mass_upper = v;
      s.uncertainty.payload = p;
      break;
    }
    case RegionAxisName::stiffness_tolerance: s.uncertainty.stiffness_tolerance = v; break;
    case RegionAxisName::control_rate: s.sampling.rate = v; break;
    case RegionAxisName::delay: s.sampling.delay = static_cast<int>(std::lround(v)); break;
  }
}

}  // namespace

std::string RegionAxis::key() const { return info(name).key; }
std::string RegionAxis::label() const { return info(name).label; }

RegionAxis parseRegionAxis(const std::string& text, const std::string& flag) {
  std::vector<std::string> parts;
  size_t start = 0;
  for (size_t k = 0; k <= text.size(); ++k)
    if (k == text.size() || text[k] == ':') parts.push_back(text.substr(start, k - start)), start = k + 1;
  if (parts.size() != 3)
    throw InputError(flag, 0, flag, "must be NAME:LO:HI (e.g. stiffness_scale:0.2:4), not '" + text + "'");
  RegionAxis axis;
  bool known = false;
  std::string names;
  for (const auto& a : kAxes) {
    names += std::string(names.empty() ? "" : ", ") + a.key;
    if (parts[0] == a.key) axis.name = a.name, known = true;
  }
  if (!known) throw InputError(flag, 0, flag, "unknown axis '" + parts[0] + "' (one of " + names + ")");
  try {
    axis.lo = evaluateExpression(parts[1]);
    axis.hi = evaluateExpression(parts[2]);
  } catch (const std::invalid_argument& e) {
    throw InputError(flag, 0, flag, e.what());
  }
  if (!std::isfinite(axis.lo) || !std::isfinite(axis.hi) || !(axis.lo < axis.hi))
    throw InputError(flag, 0, flag, "needs finite LO < HI, got '" + text + "'");
  const std::string key = info(axis.name).key;
  if (axis.name == RegionAxisName::payload) {
    if (const std::string problem = payloadMassProblem(axis.lo, axis.hi); !problem.empty())
      throw InputError(flag, 0, flag, "payload: " + problem);
  } else if (axis.name == RegionAxisName::stiffness_tolerance) {
    for (double r : {axis.lo, axis.hi})
      if (const std::string problem = toleranceProblem(r); !problem.empty())
        throw InputError(flag, 0, flag, "stiffness_tolerance: " + problem);
  } else if (axis.name == RegionAxisName::control_rate) {
    if (!(axis.lo >= kMinRate) || axis.hi > kMaxRate) throw InputError(flag, 0, flag, "control_rate must be in [1, 1e5] Hz");
  } else if (axis.name == RegionAxisName::delay) {
    if (axis.lo < 0.0 || axis.hi > kMaxDelay)
      throw InputError(flag, 0, flag, "delay must be in [0, " + std::to_string(kMaxDelay) + "] samples");
  } else if (!(axis.lo > 0.0)) {
    throw InputError(flag, 0, flag, key + " must be positive over the range");
  }
  return axis;
}

RegionSetting applyAxes(const RegionBase& base, const RegionAxis& x, double xv, const RegionAxis& y, double yv) {
  RegionSetting s;
  s.stiffness = base.arm.drives.stiffness;
  s.set = base.set;
  s.uncertainty = base.arm.uncertainty;
  s.sampling = base.simulation.sampling;
  apply(s, x.name, xv);
  apply(s, y.name, yv);
  return s;
}

Arm pointArm(const RegionBase& base, const RegionSetting& setting) {
  Arm arm = base.arm.withStiffness(setting.stiffness);
  arm.uncertainty = setting.uncertainty;
  return arm;
}

std::vector<Arm> pointPlants(const RegionBase& base, const RegionSetting& setting) {
  const Arm arm = pointArm(base, setting);
  if (arm.uncertainty.empty()) return {arm};
  return {plantFor(arm, heaviestSoftestCorner(arm)), plantFor(arm, lightestStiffestCorner(arm))};
}

}  // namespace ejtune
