// How a region result prints itself: JSON (SPEC §8 keys first), brief and full text.
#include <cmath>
#include <sstream>

#include "reports/region_report.hpp"
#include "reports/report_page.hpp"

namespace ejtune {
namespace {

nlohmann::json ringJson(const Ring& ring) {
  nlohmann::json a = nlohmann::json::array();
  for (const Point2& p : ring) a.push_back({p.x, p.y});
  return a;
}

nlohmann::json percent(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); }

nlohmann::json axisJson(const RegionAxis& a) {
  return {{"name", a.key()}, {"lo", a.lo}, {"hi", a.hi}, {"label", a.label()}};
}

double ratio(double part, double whole) { return whole > 0.0 ? 100.0 * part / whole : NAN; }

}  // namespace

nlohmann::json VerdictRegion::toJson() const {
  nlohmann::json polygons = nlohmann::json::array();
  for (const auto& p : region.polygons) {
    nlohmann::json holes = nlohmann::json::array();
    for (const auto& h : p.holes) holes.push_back(ringJson(h));
    polygons.push_back({{"outer", ringJson(p.outer)}, {"holes", holes}});
  }
  return {{"area", evaluated ? nlohmann::json(area) : nlohmann::json()},
          {"fraction", evaluated ? nlohmann::json(fraction) : nlohmann::json()},
          {"evaluated", evaluated},
          {"samples", samples},
          {"inside", inside},
          {"polygons", polygons}};
}

double RegionResult::theoryCoversSimulated() const { return ratio(theory_simulated, simulated.area); }
double RegionResult::staticCoversSimulated() const { return ratio(static_simulated, simulated.area); }
double RegionResult::theoryInsideSimulated() const { return ratio(theory_simulated, theory.area); }
double RegionResult::staticInsideSimulated() const { return ratio(static_simulated, static_map.area); }

nlohmann::json RegionResult::toJson() const {
  nlohmann::json j;
  j["theory"] = theory.toJson();
  j["static"] = static_map.toJson();
  j["simulated"] = simulated.toJson();
  j["overlap"] = {{"theory_simulated", theory_simulated},
                  {"static_simulated", static_simulated},
                  {"theory_static", theory_static},
                  {"conditions_cover_percent", percent(theoryCoversSimulated())},
                  {"static_covers_percent", percent(staticCoversSimulated())},
                  {"theory_converges_percent", percent(theoryInsideSimulated())},
                  {"static_converges_percent", percent(staticInsideSimulated())}};
  j["axes"] = {{"x", axisJson(x)}, {"y", axisJson(y)}};
  j["domain_area"] = domain_area;
  j["resolution"] = resolution;
  j["coarse"] = coarse;
  j["simulations"] = {{"used", simulations},
                      {"run", simulations_run},
                      {"reused", simulations_reused},
                      {"full_grid", full_grid},
                      {"fraction_of_full_grid", full_grid > 0 ? double(simulations) / full_grid : 0.0},
                      {"seconds", simulation_seconds}};
  j["cheap_points"] = cheap_points;
  j["rounds"] = {{"conditions", rounds_cheap}, {"simulations", rounds_simulated}};
  j["unresolved_edges"] = unresolved_edges;
  j["point_budget_reached"] = point_budget_reached;
  j["samples"] = samples.size();
  j["seconds"] = seconds;
  j["interrupted"] = interrupted;
  return j;
}

std::string RegionResult::briefReport() const {
  std::ostringstream s;
  s << "region " << x.key() << " [" << formatNumber(x.lo) << ", " << formatNumber(x.hi) << "] × " << y.key() << " ["
    << formatNumber(y.lo) << ", " << formatNumber(y.hi) << "], area " << formatNumber(domain_area) << ": ";
  auto part = [&](const char* name, const VerdictRegion& v) {
    s << name << " " << (v.evaluated ? formatNumber(v.area) + " (" + formatNumber(100 * v.fraction, 3) + " %)" : "not evaluated");
  };
  part("theory", theory);
  s << ", ";
  part("static", static_map);
  s << ", ";
  part("simulated", simulated);
  s << "; " << simulations << " simulations for a " << resolution << "×" << resolution << " resolution ("
    << formatNumber(100.0 * simulations / std::max(1, full_grid), 3) << " % of the full grid)";
  return s.str();
}

std::string RegionResult::fullReport() const {
  std::ostringstream s;
  s << briefReport() << "\n";
  if (interrupted) s << "  interrupted: regions not built\n";
  s << "  overlaps: theory ∩ simulated " << formatNumber(theory_simulated) << ", static ∩ simulated "
    << formatNumber(static_simulated) << ", theory ∩ static " << formatNumber(theory_static) << "\n";
  s << "  the conditions cover " << formatNumber(theoryCoversSimulated(), 3) << " % of what converges in simulation; "
    << formatNumber(theoryInsideSimulated(), 3) << " % of where they hold converges\n";
  s << "  the static map contracts on " << formatNumber(staticCoversSimulated(), 3) << " % of what converges; "
    << formatNumber(staticInsideSimulated(), 3) << " % of where it contracts converges\n";
  s << "  sampling: " << cheap_points << " points for the conditions (" << rounds_cheap << " refinement rounds), "
    << simulations << " simulations (" << simulations_run << " run, " << simulations_reused << " resumed; "
    << rounds_simulated << " rounds), full grid " << full_grid << "; unresolved boundary edges " << unresolved_edges
    << "\n";
  if (point_budget_reached)
    s << "  refinement stopped at the budget of " << kMaxRegionPoints
      << " points a stage: the boundaries are resolved more coarsely than the resolution asks\n";
  s << "  wall time " << formatNumber(seconds, 3) << " s, simulation time " << formatNumber(simulation_seconds, 3) << " s\n";
  return s.str();
}

}  // namespace ejtune
