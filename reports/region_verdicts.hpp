// The three verdicts of a region report at one point of the plane (SPEC §6), each with a
// margin: a number that is positive exactly when the verdict is "inside", and that varies with
// the parameters so that the boundary can be placed between samples by linear interpolation.
//   theory    — the sufficient conditions (a)–(d) hold for some γ (for the given γ with --gamma
//               or a γ axis). Margin: the smallest relative margin of the conditions that can fail.
//   static    — the infinite-dwell iteration map contracts at the fixed point: ρ_local < 1.
//               Margin: 1 − ρ_local.
//   simulated — the full simulation converges within the horizon (SPEC §2). Margin:
//               log10(tol / max ‖q − q_d‖∞ over the last settle window), whose sign is the
//               verdict's (the run converged iff the error stayed within tol over that window).
#pragma once

#include <atomic>
#include <nlohmann/json.hpp>
#include <optional>

#include "reports/region_axes.hpp"
#include "reports/run_convergence.hpp"

namespace ejtune {

struct TheoryVerdict {
  bool holds = false;
  double margin = 0.0;
  double gamma = 0.0;      ///< the γ used (given, or the best: just below λ_min(K)/α)
  double rho_bound = 1.0;  ///< the guaranteed contraction factor when the conditions hold, else 1
  nlohmann::json toJson() const;
};

struct StaticVerdict {
  bool contracts = false;
  double rho_local = 0.0;
  double margin = 0.0;
  nlohmann::json toJson() const;
};

struct SimulatedVerdict : RunConvergence {
  double tail_error = 0.0;  ///< max ‖q − q_d‖∞ over the last settle window
  double margin = 0.0;
  double seconds = 0.0;     ///< wall time of the run
  nlohmann::json toJson() const;
};

/// Margins are clipped to ±kMarginLimit (a diverged run sits at −kMarginLimit).
inline constexpr double kMarginLimit = 6.0;

/// (a)–(d) at this setting with α (an upper bound on sup‖∂g/∂q‖₂).
TheoryVerdict theoryVerdict(const RegionSetting& setting, double alpha);

/// ρ_local of the infinite-dwell map at q_d for this setting.
StaticVerdict staticVerdict(const RegionBase& base, const RegionSetting& setting);

/// The simulation options of a point: the base's, with the point's trigger and digital controller.
SimulationOptions pointSimulation(const RegionBase& base, const RegionSetting& setting);

/// The full simulation of the iterative scheme from the base's q_0 at rest to q_d. Returns
/// nullopt when `cancel` stopped it (an unfinished run is not a verdict).
std::optional<SimulatedVerdict> simulatedVerdict(const RegionBase& base, const RegionSetting& setting,
                                                 const std::atomic<bool>* cancel);

/// The verdict margin of a finished run with its series (see the file comment); `tail_error`
/// gets max ‖q − q_d‖∞ over the last settle window.
double simulatedMargin(const SimulationResult& run, const Eigen::VectorXd& q_desired, double tolerance,
                       double settle_window, double* tail_error = nullptr);

}  // namespace ejtune
