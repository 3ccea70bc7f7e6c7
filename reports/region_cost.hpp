// A region report's cost, checked before its first run (issue 25). On a stiff arm (a joint of
// 1e9 Nm/rad) each run's fastest elastic mode bounds the explicit step, and a region of 81 first
// points runs for many minutes. The estimate of analysis/stiffness.hpp at the four corners of the
// plane (where K, K_P and K_D are largest and smallest) gives each run's least explicit steps;
// the first round alone (C × C points, each on one or two plants) must fit in the region's step
// budget, or the region is refused up front, naming the corner, the joint and what makes it stiff.
#pragma once

#include "reports/region_report.hpp"

namespace ejtune {

/// Throws InputError naming --max-steps when the region's stiff runs would pass
/// options.max_steps; nothing for an arm whose runs are not stiff (their cost is their motion's).
void checkRegionCost(const RegionBase& base, const RegionOptions& options);

}  // namespace ejtune
