// What `ejtune identify --out DIR` writes beside identification.json and arm.yaml (SPEC §8): the
// measured against the fitted torque per joint, the residuals per pose, and a self-contained
// report.html (with report.md) that shows them with the estimates.
#pragma once

#include <string>
#include <vector>

#include "analysis/identification.hpp"
#include "reports/figure.hpp"

namespace ejtune {

/// Writes DIR/identify-*.{dat,gp,svg,png}, DIR/report.html and DIR/report.md. `title` heads the
/// page (the command line); `notes` are what the written arm file kept from the user's.
std::vector<RenderedFigure> writeIdentificationReport(const std::string& dir, const IdentificationResult& result,
                                                      const std::vector<std::string>& notes, const std::string& title);

}  // namespace ejtune
