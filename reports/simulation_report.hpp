// The figures `ejtune simulate --out DIR` adds to its CSV (SPEC §8): the seed report's figure
// kinds for one run, and a self-contained report.html (with report.md) that shows them.
#pragma once

#include <string>
#include <vector>

#include "analysis/simulation_result.hpp"
#include "model/elastic_plant.hpp"
#include "reports/figure.hpp"

namespace ejtune {

/// Writes DIR/run-*.{dat,gp,svg,png}, DIR/report.html and DIR/report.md for a run whose series
/// was recorded. `title` heads the page (e.g. the command line). Returns the figures.
std::vector<RenderedFigure> writeSimulationReport(const std::string& dir, const SimulationResult& run,
                                                  const ElasticJointPlant& plant, const Eigen::VectorXd& q_desired,
                                                  const std::string& title);

}  // namespace ejtune
