#include "reports/simulation_report.hpp"

#include "reports/report_page.hpp"
#include "reports/time_response_figures.hpp"

namespace ejtune {

std::vector<RenderedFigure> writeSimulationReport(const std::string& dir, const SimulationResult& run,
                                                  const ElasticJointPlant& plant, const Eigen::VectorXd& q_desired,
                                                  const std::string& title) {
  TimeResponse input;
  input.label = run.controller;
  input.run = &run;
  input.q_desired = q_desired;
  input.gravity_at_target = Eigen::VectorXd(plant.dof());
  plant.rigid().gravity(q_desired, input.gravity_at_target);
  input.stiffness = plant.stiffness();
  std::vector<RenderedFigure> figures;
  for (const Figure& f : timeResponseFigures("run", input)) figures.push_back(writeFigure(dir, f));
  renderFigures(figures, 2);

  ReportPage page("ejtune simulate");
  if (!title.empty()) page.code(title);
  page.paragraph(run.briefReport() + ".");
  std::vector<std::vector<std::string>> rows;
  for (size_t i = 0; i < run.updates.size(); ++i)
    rows.push_back({std::to_string(i + 1), formatNumber(run.updates[i].time, 4), formatNumber(run.updates[i].error, 3)});
  if (run.fast_forward && run.fast_forward->updates > 0) {  // one row for the rest: the same update, every period
    const FastForward& f = *run.fast_forward;
    rows.push_back({std::to_string(run.updates.size() + 1) + " – " + std::to_string(run.updateCount()),
                    formatNumber(f.from + f.period, 4) + " – " + formatNumber(f.last_update, 10) + ", every " +
                        formatNumber(f.period, 4) + " (fast-forwarded)",
                    formatNumber(run.updates.back().error, 3)});
  }
  if (!rows.empty()) page.table({"update", "t [s]", "‖q_d − q‖ just before [rad]"}, rows);
  for (const auto& f : figures) page.figure(f);
  page.paragraph("Files: timeseries.csv, summary.json, and per figure its data (.dat), gnuplot script (.gp), SVG and PNG.");
  page.write(dir + "/report.html", dir + "/report.md");
  return figures;
}

}  // namespace ejtune
