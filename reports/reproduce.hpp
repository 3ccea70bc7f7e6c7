// `ejtune reproduce`: the seed report's five simulations (SPEC §7) re-run on the same simulator
// as everything else, each beside the PD baseline with the same gains, with every figure kind
// the report shows and a table of what the report saw beside what ejtune measures.
#pragma once

#include <atomic>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/simulation_result.hpp"
#include "reports/figure.hpp"
#include "reports/run_convergence.hpp"
#include "reports/seed_scenarios.hpp"

namespace ejtune {

struct ReproduceOptions {
  double period = 3.0;       ///< timer T [s] (the seed's)
  double tolerance = 1e-3;   ///< convergence tolerance on ‖q − q_d‖∞ [rad]
  int threads = 2;           ///< simulations run in parallel
  bool record_series = true; ///< needed for figures
  const std::atomic<bool>* cancel = nullptr;
  ProgressLine on_note;      ///< notes (fewer threads than asked for); unset: none
};

/// What ejtune measures on one scenario, in the terms the seed report uses.
struct ScenarioMeasures : RunConvergence {
  double residual_error = 0.0; ///< max ‖q − q_d‖∞ over the last period [rad]
  double link_amplitude = 0.0; ///< max_i (max − min)/2 of q_i over the last period [rad]
  double theta_amplitude = 0.0;///< max_i (max − min)/2 of θ_i over the last period [rad]
  double pd_final_error = 0.0; ///< the PD baseline's final ‖q_d − q‖₂ (its steady-state error)
  std::vector<double> update_errors;  ///< ‖q_d − q_i‖₂ just before each update
  /// Geometric mean of successive ratios of update_errors: the observed contraction per
  /// iteration (NaN with fewer than two updates).
  double observed_ratio = NAN;
  std::string summary;         ///< one line: what happened
  nlohmann::json toJson() const;
};

struct SeedRunOutcome {
  SeedScenario scenario;
  SimulationResult iterative, pd;
  ScenarioMeasures measured;
  Eigen::VectorXd gravity_at_target;  ///< g(q_d)
  nlohmann::json conditions;          ///< (a)–(d) with the report's γ (analysis/conditions.hpp)
  std::string conditions_summary;     ///< e.g. "all hold" or "(a), (b) fail"
  double rho_local = NAN;             ///< of the infinite-dwell map at q_d
};

struct ReproduceResult {
  std::vector<SeedRunOutcome> scenarios;
  double alpha = 0.0;        ///< α of the seed arm (certified upper bound), used by the conditions
  std::string alpha_source;
  double period = 3.0;
  double seconds = 0.0;  ///< wall time of the simulations
  bool interrupted = false;

  /// {"scenarios": [{name, report_saw, measured...}], "period", "seconds"}.
  nlohmann::json toJson() const;
  std::string briefReport() const;
  std::string fullReport() const;
};

/// Measures a finished run the way the seed report looks at it.
ScenarioMeasures measureRun(const SimulationResult& run, const SimulationResult& pd, double period,
                            const Eigen::VectorXd& q_desired);

/// Runs the five scenarios (iterative scheme and PD baseline each).
ReproduceResult reproduceSeedScenarios(const ReproduceOptions& options);

/// Writes DIR/index.html (self-contained), DIR/report.md, DIR/NAME.json per scenario and
/// DIR/NAME/ with each scenario's time series (CSV) and figures (data, .gp, SVG, PNG).
/// Returns the figures written.
std::vector<RenderedFigure> writeReproduceReport(const ReproduceResult& result, const std::string& dir);

}  // namespace ejtune
