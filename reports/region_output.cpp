#include "reports/region_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "controller/iterative_controller.hpp"
#include "analysis/pd_controller.hpp"
#include "analysis/simulator.hpp"
#include "model/input_error.hpp"
#include "model/json_text.hpp"
#include "model/output_file.hpp"
#include "reports/region_geometry.hpp"
#include "reports/region_journal.hpp"
#include "reports/report_page.hpp"
#include "reports/time_response_figures.hpp"

namespace ejtune {
namespace {

/// Wall-clock budget of each run behind the report's time-response figures [s].
constexpr double kFigureRunSeconds = 20.0;

std::string number(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "NaN" : (v > 0 ? "Inf" : "-Inf");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// A region's boundary as polylines, leaving out the stretches that run along the plane's edge
// (there the region is cut by the plot, not bounded by its verdict).
std::string boundaryData(const VerdictRegion& v, const RegionAxis& x, const RegionAxis& y) {
  const double ex = 1e-9 * (x.hi - x.lo), ey = 1e-9 * (y.hi - y.lo);
  auto side = [&](const Point2& p) {
    int s = 0;
    if (std::abs(p.x - x.lo) < ex) s |= 1;
    if (std::abs(p.x - x.hi) < ex) s |= 2;
    if (std::abs(p.y - y.lo) < ey) s |= 4;
    if (std::abs(p.y - y.hi) < ey) s |= 8;
    return s;
  };
  std::ostringstream out;
  out << "# " << x.key() << " " << y.key() << "   boundary polylines of the region, one block each\n";
  auto ring = [&](const Ring& r) {
    bool open = false;
    for (size_t k = 0; k < r.size(); ++k) {
      const Point2 &a = r[k], &b = r[(k + 1) % r.size()];
      if (side(a) & side(b)) {  // along the edge of the plane: break the line
        if (open) out << "\n";
        open = false;
        continue;
      }
      if (!open) out << number(a.x) << " " << number(a.y) << "\n";
      out << number(b.x) << " " << number(b.y) << "\n";
      open = true;
    }
    if (open) out << "\n";
  };
  for (const auto& p : v.region.polygons) {
    ring(p.outer);
    for (const auto& h : p.holes) ring(h);
  }
  return out.str();
}

bool hasBoundary(const VerdictRegion& v) { return v.evaluated && !v.region.polygons.empty() && v.fraction < 1.0 - 1e-12; }

// Plot clauses that draw the three boundaries over a map.
std::string boundaryPlots(const RegionResult& r, const std::string& stem, std::vector<std::pair<std::string, std::string>>& data) {
  std::string plots;
  struct Style {
    const VerdictRegion* v;
    const char* key;
    const char* style;
    const char* title;
  };
  const Style styles[] = {
      {&r.theory, "theory", "lc rgb 'black' lw 3", "theory: (a)–(d) hold"},
      {&r.static_map, "static", "lc rgb '#FF00FF' lw 3 dt 2", "static: ρ_{local} < 1"},
      {&r.simulated, "simulated", "lc rgb '#E41A1C' lw 3", "simulated: converges"},
  };
  for (const auto& s : styles) {
    if (!hasBoundary(*s.v)) continue;
    const std::string file = stem + "-" + s.key + ".dat";
    data.emplace_back(file, boundaryData(*s.v, r.x, r.y));
    plots += ", '" + file + "' using 1:2 with lines " + s.style + " title '" + s.title + "'";
  }
  return plots;
}

std::string axesSetup(const RegionResult& r) {
  return "set xlabel " + gnuplotQuote(r.x.label()) + "\nset ylabel " + gnuplotQuote(r.y.label()) + "\nset xrange [" +
         number(r.x.lo) + ":" + number(r.x.hi) + "]\nset yrange [" + number(r.y.lo) + ":" + number(r.y.hi) +
         "]\nset key below horizontal box opaque\nset grid front lc rgb '#bbbbbb'\n";
}

// Nearest-sample map of a simulated quantity on a fine pixel grid (NaN where the nearest sample
// did not converge: drawn grey). Nearest, not interpolated: t_c and the iteration count jump
// with the number of updates, and an interpolated value would be one no run had.
Figure heatMap(const RegionResult& r, const std::string& name, const std::string& title, const std::string& cblabel,
               const std::function<double(const SimulatedVerdict&)>& value, const std::string& extra = "") {
  std::vector<Point2> points;
  std::vector<double> values;
  for (const auto& s : r.samples)
    if (s.simulated) {
      points.push_back({double(s.index.i), double(s.index.j)});
      values.push_back(s.simulated->converged ? value(*s.simulated) : NAN);
    }
  Figure f;
  f.name = name;
  f.width = 900;
  f.height = 760;
  std::ostringstream data;
  data << "# " << r.x.key() << " " << r.y.key() << " value   (" << cblabel << "; NaN: the nearest simulation did not converge)\n";
  if (!points.empty()) {
    const DelaunayMesh mesh(points);
    const int R = r.resolution;
    const int P = std::clamp(4 * (R - 1) + 1, 81, 321);
    for (int a = 0; a < P; ++a) {
      const double li = double(a) * (R - 1) / (P - 1);
      for (int b = 0; b < P; ++b) {
        const double lj = double(b) * (R - 1) / (P - 1);
        const int k = mesh.nearest({li, lj});
        data << number(r.x.lo + (r.x.hi - r.x.lo) * li / (R - 1)) << " "
             << number(r.y.lo + (r.y.hi - r.y.lo) * lj / (R - 1)) << " " << number(values[k]) << "\n";
      }
      data << "\n";
    }
  }
  f.data = {{name + ".dat", data.str()}};
  const std::string plots = boundaryPlots(r, name, f.data);
  f.body = "set title " + gnuplotQuote(title) + "\n" + axesSetup(r) + "set cblabel " + gnuplotQuote(cblabel) +
           "\nset palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n"
           "set object 1 rectangle from graph 0,0 to graph 1,1 behind fc rgb '#d0d0d0' fs solid noborder\n" + extra +
           "plot '" + name + ".dat' using 1:2:3 with image notitle" + plots + "\n";
  return f;
}

Figure sampleMap(const RegionResult& r) {
  Figure f;
  f.name = "samples";
  f.width = 900;
  f.height = 760;
  // One file per kind of sample (an empty gnuplot data block would shift the indices).
  struct Kind {
    const char* file;
    const char* what;
    const char* style;
    std::ostringstream text;
    int count = 0;
  };
  Kind kinds[3] = {{"samples-conditions.dat", "conditions only", "pt 7 ps 0.3 lc rgb '#888888'", {}, 0},
                   {"samples-converged.dat", "simulated: converged", "pt 7 ps 0.6 lc rgb '#009E73'", {}, 0},
                   {"samples-not-converged.dat", "simulated: not converged", "pt 6 ps 0.6 lc rgb '#D55E00'", {}, 0}};
  for (auto& k : kinds) k.text << "# " << r.x.key() << " " << r.y.key() << "   " << k.what << "\n";
  for (const auto& s : r.samples) {
    Kind& k = kinds[!s.simulated ? 0 : (s.simulated->converged ? 1 : 2)];
    k.text << number(s.x) << " " << number(s.y) << "\n";
    ++k.count;
  }
  std::string plots;
  for (auto& k : kinds) {
    if (k.count == 0) continue;
    f.data.emplace_back(k.file, k.text.str());
    plots += std::string(plots.empty() ? "plot " : ", ") + "'" + k.file + "' using 1:2 with points " + k.style +
             " title '" + k.what + " (" + std::to_string(k.count) + ")'";
  }
  if (plots.empty()) plots = "plot NaN notitle";
  f.body = "set title " + gnuplotQuote("Adaptive samples (" + std::to_string(r.simulations) + " simulations for a " +
                                       std::to_string(r.resolution) + "×" + std::to_string(r.resolution) + " grid of " +
                                       std::to_string(r.full_grid) + ")") +
           "\n" + axesSetup(r) + plots + boundaryPlots(r, "samples", f.data) + "\n";
  return f;
}

// An axis label for the page's text (the figures' labels use gnuplot's {} grouping).
std::string plainLabel(const RegionAxis& a) {
  std::string out;
  for (char c : a.label())
    if (c != '{' && c != '}') out += c;
  return out;
}

std::string csvNumber(const std::optional<double>& v) { return v ? number(*v) : ""; }

}  // namespace

void writeRegionSamplesCsv(const std::string& path, const RegionResult& r) {
  std::ostringstream out;
  out << "i,j," << r.x.key() << "," << r.y.key()
      << ",theory_holds,theory_margin,gamma,rho_bound,static_contracts,rho_local,static_margin,"
         "simulated,converged,diverged,convergence_time,iterations,updates,final_error,tail_error,simulated_margin,"
         "simulation_seconds\n";
  for (const auto& s : r.samples) {
    out << s.index.i << "," << s.index.j << "," << number(s.x) << "," << number(s.y) << ",";
    if (s.theory)
      out << (s.theory->holds ? 1 : 0) << "," << number(s.theory->margin) << "," << number(s.theory->gamma) << ","
          << number(s.theory->rho_bound) << ",";
    else
      out << ",,,,";
    if (s.static_map)
      out << (s.static_map->contracts ? 1 : 0) << "," << number(s.static_map->rho_local) << ","
          << number(s.static_map->margin) << ",";
    else
      out << ",,,";
    if (s.simulated) {
      const auto& v = *s.simulated;
      out << "1," << (v.converged ? 1 : 0) << "," << (v.diverged ? 1 : 0) << "," << csvNumber(v.convergence_time) << ","
          << v.iterations << "," << v.updates << "," << number(v.final_error) << "," << number(v.tail_error) << ","
          << number(v.margin) << "," << number(v.seconds) << "\n";
    } else {
      out << "0,,,,,,,,,\n";
    }
  }
  writeFileAtomically(path, out.str());
}

std::vector<Figure> regionFigures(const RegionResult& r) {
  std::vector<Figure> figures;
  if (r.simulated.evaluated) {
    Figure t = heatMap(r, "convergence-time", "Convergence time t_c over the plane", "convergence time t_c [s]",
                       [](const SimulatedVerdict& v) { return v.convergence_time.value_or(NAN); });
    t.caption = "Convergence time t_c of the full simulation (nearest sample; grey: did not converge within the "
                "horizon), with the boundaries where the conditions hold (black), where the infinite-dwell map "
                "contracts (magenta, dashed) and where the simulation converges (red).";
    figures.push_back(std::move(t));
    Figure i = heatMap(r, "iterations", "Iterations to converge over the plane", "updates up to t_c",
                       [](const SimulatedVerdict& v) { return double(v.iterations); }, "set cbtics 1\n");
    i.caption = "Updates (iterations) up to the convergence time, same boundaries.";
    figures.push_back(std::move(i));
  }
  Figure s = sampleMap(r);
  s.caption = "Where the adaptive sampler evaluated: a coarse lattice, then points added where neighbouring "
              "verdicts disagree until the boundaries are resolved at the target grid.";
  figures.push_back(std::move(s));
  return figures;
}

std::vector<RenderedFigure> writeRegionReport(const std::string& dir, const RegionResult& r,
                                              const RegionReportContext& context) {
  std::filesystem::create_directories(dir);
  writeFileAtomically(dir + "/region.json", jsonText(r.toJson()) + "\n");
  writeRegionSamplesCsv(dir + "/samples.csv", r);

  std::vector<RenderedFigure> figures;
  for (const Figure& f : regionFigures(r)) figures.push_back(writeFigure(dir, f));
  const size_t map_figures = figures.size();

  // Time responses at the chosen points: the seed report's figure kinds, iterative beside PD.
  struct PointRuns {
    ChosenPoint point;
    SimulationResult iterative, pd;
    Eigen::VectorXd gravity;
    RegionSetting setting;
  };
  std::vector<PointRuns> runs;
  std::vector<size_t> first;
  if (context.base) {
    const RegionBase& base = *context.base;
    for (size_t k = 0; k < context.points.size(); ++k) {
      PointRuns p;
      p.point = context.points[k];
      p.setting = applyAxes(base, r.x, p.point.x, r.y, p.point.y);
      const Arm arm = base.arm.withStiffness(p.setting.stiffness);
      const ElasticJointPlant plant(arm, base.model);
      SimulationOptions options = base.simulation;
      options.trigger = p.setting.set.trigger;
      options.sampling = p.setting.sampling;
      options.record_series = true;
      // A figure's run: the figure shows what was simulated when the budget ended it (a horizon
      // of 1e308 s would otherwise hold the report for the region points' 120 s per run).
      options.max_seconds = std::min(options.max_seconds, kFigureRunSeconds);
      IterativeController it = p.setting.set.controller(base.q_desired);
      p.iterative = simulate(plant, it, plant.restingState(base.q_initial), base.q_desired, options);
      PdController pd(p.setting.set.gains, base.q_desired);
      p.pd = simulate(plant, pd, plant.restingState(base.q_initial), base.q_desired, options);
      p.gravity = Eigen::VectorXd(arm.dof());
      arm.rigid->gravity(base.q_desired, p.gravity);
      TimeResponse input;
      input.label = p.point.label;
      input.run = &p.iterative;
      input.baseline = &p.pd;
      input.q_desired = base.q_desired;
      input.gravity_at_target = p.gravity;
      input.stiffness = p.setting.stiffness;
      first.push_back(figures.size());
      const std::string prefix = "point" + std::to_string(k + 1);
      for (const Figure& f : timeResponseFigures(prefix, input)) figures.push_back(writeFigure(dir, f));
      runs.push_back(std::move(p));
    }
  }
  first.push_back(figures.size());
  renderFigures(figures, 2);

  ReportPage page("ejtune region: " + r.x.key() + " × " + r.y.key());
  page.paragraph("Where in the plane " + plainLabel(r.x) + " ∈ [" + formatNumber(r.x.lo) + ", " + formatNumber(r.x.hi) +
                 "] × " + plainLabel(r.y) + " ∈ [" + formatNumber(r.y.lo) + ", " + formatNumber(r.y.hi) +
                 "] the iterative scheme converges: in theory (the sufficient conditions (a)–(d) hold), for the "
                 "infinite-dwell iteration map (ρ_local < 1 at q_d) and in the full simulation (SPEC §2's "
                 "convergence within the horizon).");
  if (!context.command.empty()) page.code(context.command);
  for (const std::string& w : context.warnings) page.paragraph("Warning: " + w);
  page.heading("Regions");
  auto row = [&](const std::string& name, const VerdictRegion& v, const std::string& meaning) {
    return std::vector<std::string>{name, meaning,
                                    v.evaluated ? formatNumber(v.area) : "not evaluated",
                                    v.evaluated ? formatNumber(100 * v.fraction, 3) + " %" : "–",
                                    std::to_string(v.inside) + " / " + std::to_string(v.samples)};
  };
  page.table({"verdict", "meaning", "area", "of the plane", "samples inside / carrying it"},
             {row("theory", r.theory, "(a)–(d) hold (α = " + formatNumber(context.alpha, 6) + ", " + context.alpha_source + ")"),
              row("static", r.static_map, "infinite-dwell map contracts: ρ_local < 1"),
              row("simulated", r.simulated, "the full simulation converges within the horizon")});
  page.paragraph("The conditions cover " + formatNumber(r.theoryCoversSimulated(), 3) +
                 " % of what converges in simulation, and " + formatNumber(r.theoryInsideSimulated(), 3) +
                 " % of where they hold converges. The infinite-dwell map contracts on " +
                 formatNumber(r.staticCoversSimulated(), 3) + " % of what converges; " +
                 formatNumber(r.staticInsideSimulated(), 3) + " % of where it contracts converges.");
  page.heading("Maps");
  for (size_t k = 0; k < map_figures; ++k) page.figure(figures[k]);
  page.table({"overlap", "area"}, {{"theory ∩ simulated", formatNumber(r.theory_simulated)},
                                   {"static ∩ simulated", formatNumber(r.static_simulated)},
                                   {"theory ∩ static", formatNumber(r.theory_static)},
                                   {"plane", formatNumber(r.domain_area)}});
  page.heading("Sampling");
  page.paragraph(std::to_string(r.simulations) + " simulations resolved the simulated boundary as finely as a " +
                 std::to_string(r.resolution) + "×" + std::to_string(r.resolution) + " grid, whose " +
                 std::to_string(r.full_grid) + " points would each need one: " +
                 formatNumber(100.0 * r.simulations / std::max(1, r.full_grid), 3) + " % of them (" +
                 std::to_string(r.rounds_simulated) + " refinement rounds after a " + std::to_string(r.coarse) + "×" +
                 std::to_string(r.coarse) + " start; " + std::to_string(r.simulations_reused) +
                 " resumed from an interrupted run). The conditions and the static map, cheap to evaluate, were "
                 "refined on their own boundaries over " + std::to_string(r.cheap_points) + " points. Wall time " +
                 formatNumber(r.seconds, 3) + " s.");
  if (!runs.empty()) page.heading("Time responses at chosen points");
  for (size_t k = 0; k < runs.size(); ++k) {
    const auto& p = runs[k];
    page.heading(p.point.label + ": " + r.x.key() + " = " + formatNumber(p.point.x) + ", " + r.y.key() + " = " +
                     formatNumber(p.point.y),
                 3);
    page.paragraph(p.iterative.briefReport() + ". PD baseline: final error " + formatNumber(p.pd.final_error, 3) + " rad.");
    for (size_t f = first[k]; f < first[k + 1]; ++f) page.figure(figures[f]);
  }
  if (context.settings.is_object()) {
    page.heading("Settings");
    std::vector<std::vector<std::string>> rows;
    for (const auto& [key, value] : context.settings.items())
      rows.push_back({key, value.is_string() ? value.get<std::string>() : jsonText(value, -1)});
    page.table({"setting", "value"}, rows);
  }
  page.heading("Files");
  page.paragraph("region.json (areas, overlaps, polygons, sampling cost), samples.csv (every sample with its verdicts), " +
                 std::string(kRegionJournal) +
                 " (the journal that --resume reads), and per figure its data (.dat), gnuplot script (.gp), SVG and PNG.");
  page.write(dir + "/report.html", dir + "/report.md");
  return figures;
}

}  // namespace ejtune
