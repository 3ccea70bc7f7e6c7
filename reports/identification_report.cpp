// Figures and page of `identify --out` (reports/identification_report.hpp).
#include "reports/identification_report.hpp"

#include <cstdio>
#include <sstream>

#include "reports/report_page.hpp"

namespace ejtune {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// One data block per joint: pose index, fitted torque, measured torque, residual.
std::string torqueData(const IdentificationResult& r) {
  std::ostringstream s;
  for (int j = 0; j < r.measured_torque.cols(); ++j) {
    s << (j ? "\n\n" : "") << "# joint " << j + 1 << ": pose fitted_u measured_u residual [Nm]\n";
    for (int p = 0; p < r.measured_torque.rows(); ++p)
      s << p + 1 << "\t" << number(r.fitted_torque(p, j)) << "\t" << number(r.measured_torque(p, j)) << "\t"
        << number(r.measured_torque(p, j) - r.fitted_torque(p, j)) << "\n";
  }
  return s.str();
}

Figure fitFigure(const IdentificationResult& r, const std::string& data) {
  Figure f;
  f.name = "identify-torque";
  f.caption = "Measured motor torque against the torque of the fitted gravity model g(q; π̂), one point per rest "
              "pose and joint; on the diagonal the fit is exact.";
  f.data = {{"identify-torque.dat", data}};
  const int n = static_cast<int>(r.measured_torque.cols());
  f.body = gnuplotStyle() +
           "set xlabel 'fitted torque g(q; π̂) [Nm]'\nset ylabel 'measured torque u [Nm]'\nset key outside right\n"
           "plot x with lines dt 2 lc rgb '#888888' title 'exact', for [i=1:" + std::to_string(n) +
           "] 'identify-torque.dat' index (i-1) using 2:3 with points pt 7 ps 0.8 lt i title sprintf('joint %d', i)\n";
  return f;
}

Figure residualFigure(const IdentificationResult& r, const std::string& data) {
  Figure f;
  f.name = "identify-residuals";
  f.caption = "Torque residuals u − g(q; π̂) per rest pose and joint: noise shows as scatter around zero, a model "
              "error (a wrong link mass, a pose not at rest) as structure.";
  f.data = {{"identify-residuals.dat", data}};
  const int n = static_cast<int>(r.measured_torque.cols());
  f.body = gnuplotStyle() +
           "set xlabel 'rest pose'\nset ylabel 'u − g(q; π̂) [Nm]'\nset key outside right\n"
           "plot 0 with lines dt 2 lc rgb '#888888' notitle, for [i=1:" + std::to_string(n) +
           "] 'identify-residuals.dat' index (i-1) using 1:4 with linespoints pt 7 ps 0.7 lt i title sprintf('joint %d', i)\n";
  return f;
}

std::string cellOf(const Estimate& e, int digits) {
  return e.value ? formatNumber(*e.value, digits) : "undetermined";
}
std::string rangeOf(const Estimate& e, int digits) {
  return e.value ? "[" + formatNumber(e.lower, digits) + ", " + formatNumber(e.upper, digits) + "]" : e.reason;
}

void estimatesTables(ReportPage& page, const IdentificationResult& r) {
  std::vector<std::vector<std::string>> rows;
  for (size_t j = 0; j < r.stiffness.size(); ++j)
    rows.push_back({std::to_string(j + 1), cellOf(r.stiffness[j], 5), rangeOf(r.stiffness[j], 5), cellOf(r.offset[j], 4),
                    rangeOf(r.offset[j], 4), formatNumber(r.residual_rms[j], 3)});
  page.table({"joint", "K [Nm/rad]", "95 % interval", "offset o [rad]", "95 % interval", "torque residual rms [Nm]"}, rows);
  if (!r.payload_fitted) return;
  rows.clear();
  rows.push_back({"mass [kg]", cellOf(r.payload_mass, 4), rangeOf(r.payload_mass, 4)});
  for (size_t k = 0; k < r.payload_at.size(); ++k)
    rows.push_back({"at[" + std::to_string(k) + "] [m]", cellOf(r.payload_at[k], 4), rangeOf(r.payload_at[k], 4)});
  page.table({"payload", "estimate", "95 % interval"}, rows);
}

}  // namespace

std::vector<RenderedFigure> writeIdentificationReport(const std::string& dir, const IdentificationResult& result,
                                                      const std::vector<std::string>& notes, const std::string& title) {
  const std::string data = torqueData(result);
  std::vector<RenderedFigure> figures = {writeFigure(dir, fitFigure(result, data)),
                                         writeFigure(dir, residualFigure(result, data))};
  renderFigures(figures, 2);
  ReportPage page("ejtune identify");
  if (!title.empty()) page.code(title);
  page.paragraph(result.briefReport() + ". Condition number of the regressors: " +
                 formatNumber(result.condition_number, 3) + ".");
  estimatesTables(page, result);
  for (const auto& f : figures) page.figure(f);
  if (!notes.empty()) {
    page.heading("What arm.yaml keeps from the arm file");
    for (const auto& note : notes) page.paragraph(note + ".");
  }
  page.paragraph("Files: identification.json, arm.yaml (the identified stiffness and an uncertainty: block from the "
                 "95 % intervals; tune, check, alpha and region take it as it is), and per figure its data, gnuplot "
                 "script, SVG and PNG.");
  page.write(dir + "/report.html", dir + "/report.md");
  return figures;
}

}  // namespace ejtune
