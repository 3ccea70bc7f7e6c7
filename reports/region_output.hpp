// What `ejtune region --out DIR` writes: region.json, samples.csv, the figures (heat maps of
// convergence time and iterations with the three boundaries drawn over them, the samples, and
// time responses at chosen points) and report.html (self-contained) with report.md.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "reports/figure.hpp"
#include "reports/region_report.hpp"

namespace ejtune {

/// Every sample as a CSV row: lattice index, axis values, and each verdict's fields (empty when
/// the point does not carry that verdict).
void writeRegionSamplesCsv(const std::string& path, const RegionResult& result);

/// The heat maps and the sample map (not yet written).
std::vector<Figure> regionFigures(const RegionResult& result);

/// A point whose time response the report shows (in axis values).
struct ChosenPoint {
  std::string label;  ///< e.g. "base point" or "x = 1.2, y = 2"
  double x = 0.0, y = 0.0;
};

struct RegionReportContext {
  const RegionBase* base = nullptr;
  std::string command;          ///< the command line that made it
  double alpha = 0.0;           ///< α used by the theory verdict
  std::string alpha_source;     ///< how α was obtained
  std::vector<ChosenPoint> points;  ///< time responses to show
  nlohmann::json settings;      ///< the base settings, for the page
  std::vector<std::string> warnings;  ///< shown first on the page (e.g. a horizon too short to converge)
};

/// Writes everything into dir; returns the figures (rendered or with the reason why not).
std::vector<RenderedFigure> writeRegionReport(const std::string& dir, const RegionResult& result,
                                              const RegionReportContext& context);

}  // namespace ejtune
