// The cheap verdicts of region_verdicts.hpp, from the analysis layer: the sufficient conditions
// (analysis/conditions.hpp) and the infinite-dwell map's ρ_local (analysis/static_map.hpp).
#include <algorithm>
#include <cmath>

#include "analysis/conditions.hpp"
#include "analysis/static_map.hpp"
#include "reports/region_verdicts.hpp"

namespace ejtune {

TheoryVerdict theoryVerdict(const RegionSetting& setting, double alpha) {
  ConditionOptions options;
  options.gamma = setting.set.gamma;
  // The worst case of the point's set: α is its sup (the caller's), the springs the softest.
  const ConditionsResult c = checkConditions(setting.softestStiffness(), setting.set.gains, alpha, options);
  TheoryVerdict v;
  v.holds = c.all_hold;
  v.gamma = c.gamma;
  v.rho_bound = c.rho_bound;
  // The smallest relative margin of the conditions that can fail. With the best γ (no γ given),
  // (a) holds by construction (γ sits just below λ_min(K)/α), so it is left out: its margin is
  // the back-off, not a distance to the boundary, and would pin the interpolated boundary to the
  // inside samples.
  double margin = INFINITY;
  for (const Condition& k : c.conditions) {
    if (k.name == "a" && !c.gamma_given) continue;
    const double scale = std::max({std::abs(k.lhs), std::abs(k.rhs), 1e-12});
    margin = std::min(margin, k.margin / scale);
  }
  v.margin = std::clamp(margin, -kMarginLimit, kMarginLimit);
  if (v.holds && !(v.margin > 0.0)) v.margin = 1e-12;  // keep the sign the verdict's
  if (!v.holds && v.margin > 0.0) v.margin = -1e-12;
  return v;
}

StaticVerdict staticVerdict(const RegionBase& base, const RegionSetting& setting) {
  StaticVerdict v;
  v.rho_local = -INFINITY;
  for (const Arm& plant : pointPlants(base, setting)) {  // the worst of the corners; NaN (no map) wins
    const double rho = rhoLocal(plant, setting.set.gains, base.q_desired);
    if (std::isnan(rho) || rho > v.rho_local) v.rho_local = rho;
    if (std::isnan(rho)) break;
  }
  v.contracts = v.rho_local < 1.0;
  v.margin = std::isfinite(v.rho_local) ? std::clamp(1.0 - v.rho_local, -kMarginLimit, kMarginLimit) : -kMarginLimit;
  if (v.contracts && !(v.margin > 0.0)) v.margin = 1e-12;
  return v;
}

}  // namespace ejtune
