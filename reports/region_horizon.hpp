// The simulation horizon of `region` (SPEC §2, §6). A point counts as converged only when the
// horizon reaches two update periods (or 2 s) past t_c, so a horizon that is short for the period
// can never call a point converged: with T = 3 s, 12 s leaves t_c ≤ 6 s, two updates. The
// default horizon leaves room for kRegionExpectedIterations updates before t_c; a given horizon
// that leaves fewer than kRegionFewestIterations gets a warning (horizonWarning) in the report;
// the command line also says it on stderr.
#pragma once

#include <optional>
#include <string>

#include "controller/update_trigger.hpp"

namespace ejtune {

/// Updates the default horizon leaves before t_c: the seed's "medium" gains converge in ~7.
inline constexpr int kRegionExpectedIterations = 8;
/// Fewer updates before t_c than this, and almost no gains converge: warn.
inline constexpr int kRegionFewestIterations = 3;
/// The horizon when none is given [s] (the seed's shortest, 12 s, when the period is short).
inline constexpr double kRegionShortestHorizon = 12.0;

/// max(12 s, kRegionExpectedIterations · T + settle window), `trigger` holding the longest period
/// over the plane (the period axis' upper end when period is an axis).
double defaultRegionHorizon(const UpdateTrigger& trigger);

/// The updates that can happen before a t_c the horizon could still count (SPEC §2).
int updatesBeforeConvergence(double horizon, const UpdateTrigger& trigger);

/// A warning when `horizon` leaves fewer than kRegionFewestIterations updates before t_c.
std::optional<std::string> horizonWarning(double horizon, const UpdateTrigger& trigger);

}  // namespace ejtune
