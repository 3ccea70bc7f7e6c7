#include "reports/reproduce.hpp"

#include "analysis/condition_alpha.hpp"
#include "model/text_format.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "analysis/alpha.hpp"
#include "analysis/conditions.hpp"
#include "controller/iterative_controller.hpp"
#include "analysis/static_map.hpp"
#include "analysis/pd_controller.hpp"
#include "analysis/simulator.hpp"
#include "model/elastic_plant.hpp"
#include "model/json_text.hpp"
#include "model/output_file.hpp"
#include "reports/report_page.hpp"
#include "reports/time_response_figures.hpp"
#include "reports/workers.hpp"

namespace ejtune {
namespace {

nlohmann::json scenarioJson(const SeedScenario& s) {
  return {{"name", s.name},
          {"stiffness", toJsonArray(s.stiffness)},
          {"kp", toJsonArray(s.kp)},
          {"kd", toJsonArray(s.kd)},
          {"beta", s.beta},
          {"gamma", s.gamma},
          {"q0", toJsonArray(s.q_initial)},
          {"qd", toJsonArray(s.q_desired)},
          {"horizon", s.horizon},
          {"model", "reduced"},
          {"report_saw", s.report_saw},
          {"seed_figures", s.seed_figures}};
}

std::string summarize(const ScenarioMeasures& m) {
  std::ostringstream s;
  if (m.diverged)
    s << "diverged";
  else if (m.converged)
    s << "converged at t_c = " << formatNumber(*m.convergence_time, 3) << " s after " << m.iterations << " updates";
  else
    s << "not converged within the horizon; last-period error " << formatNumber(m.residual_error, 2)
      << " rad, link oscillation ±" << formatNumber(m.link_amplitude, 2) << " rad, θ oscillation ±"
      << formatNumber(m.theta_amplitude, 2) << " rad";
  return s.str();
}

}  // namespace

nlohmann::json ScenarioMeasures::toJson() const {
  nlohmann::json j = RunConvergence::toJson();
  j["residual_error"] = residual_error;
  j["link_amplitude"] = link_amplitude;
  j["theta_amplitude"] = theta_amplitude;
  j["pd_final_error"] = pd_final_error;
  j["update_errors"] = update_errors;
  j["observed_ratio"] = std::isnan(observed_ratio) ? nlohmann::json() : nlohmann::json(observed_ratio);
  j["summary"] = summary;
  return j;
}

ScenarioMeasures measureRun(const SimulationResult& run, const SimulationResult& pd, double period,
                            const Eigen::VectorXd& q_desired) {
  ScenarioMeasures m;
  m.record(run);
  for (const auto& u : run.updates) m.update_errors.push_back(u.error);
  // A fast-forwarded update repeats the last simulated one (SimulationResult::fast_forward); the
  // seed's horizons keep the list short, and past kListedUpdates it is cut (the ratio counts them all).
  constexpr long kListedUpdates = 1000;
  const long listed = std::min(run.updateCount(), std::max<long>(kListedUpdates, run.updates.size()));
  if (!run.updates.empty()) m.update_errors.resize(listed, run.updates.back().error);
  const long count = run.updateCount();
  if (count >= 2 && m.update_errors.front() > 0 && m.update_errors.back() > 0)
    m.observed_ratio = std::pow(m.update_errors.back() / m.update_errors.front(), 1.0 / (count - 1));
  m.pd_final_error = pd.final_error;
  // The last period of the horizon: what the settled (or not) motion looks like.
  const TimeSeries& s = run.series;
  const int n = s.dof;
  if (!s.time.empty()) {
    const double from = s.time.back() - period;
    Eigen::VectorXd q_lo = Eigen::VectorXd::Constant(n, INFINITY), q_hi = -q_lo, th_lo = q_lo, th_hi = -q_lo;
    for (size_t k = 0; k < s.time.size(); ++k) {
      if (s.time[k] < from) continue;
      const Eigen::VectorXd q = s.state[k].head(n), theta = s.state[k].segment(n, n);
      m.residual_error = std::max(m.residual_error, (q - q_desired).cwiseAbs().maxCoeff());
      q_lo = q_lo.cwiseMin(q), q_hi = q_hi.cwiseMax(q);
      th_lo = th_lo.cwiseMin(theta), th_hi = th_hi.cwiseMax(theta);
    }
    m.link_amplitude = 0.5 * (q_hi - q_lo).maxCoeff();
    m.theta_amplitude = 0.5 * (th_hi - th_lo).maxCoeff();
  }
  m.summary = summarize(m);
  return m;
}

ReproduceResult reproduceSeedScenarios(const ReproduceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  ReproduceResult result;
  result.period = options.period;
  for (const SeedScenario& s : seedScenarios()) {
    SeedRunOutcome o;
    o.scenario = s;
    result.scenarios.push_back(std::move(o));
  }
  // Ten independent runs (iterative and PD per scenario), longest first, on a small pool.
  struct Job {
    size_t scenario;
    bool pd;
  };
  std::vector<Job> jobs;
  for (size_t k = 0; k < result.scenarios.size(); ++k) jobs.push_back({k, false}), jobs.push_back({k, true});
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t j = next++; j < jobs.size(); j = next++) {
      SeedRunOutcome& o = result.scenarios[jobs[j].scenario];
      const SeedScenario& s = o.scenario;
      const Arm arm = seedArm(s.stiffness);
      const ElasticJointPlant plant(arm, DriveModel::reduced);
      SimulationOptions sim;
      sim.duration = s.horizon;
      sim.tolerance = options.tolerance;
      sim.trigger.kind = UpdateTrigger::Kind::timer;
      sim.trigger.period = options.period;
      sim.record_series = options.record_series;
      sim.cancel = options.cancel;
      const IterativeGains gains{s.kp, s.kd, s.beta};
      if (jobs[j].pd) {
        PdController pd(gains, s.q_desired);
        o.pd = simulate(plant, pd, plant.restingState(s.q_initial), s.q_desired, sim);
      } else {
        IterativeController it(gains, s.q_desired);
        o.iterative = simulate(plant, it, plant.restingState(s.q_initial), s.q_desired, sim);
        o.gravity_at_target = Eigen::VectorXd(arm.dof());
        arm.rigid->gravity(s.q_desired, o.gravity_at_target);
      }
    }
  };
  startWorkers(std::max(1, options.threads), worker, options.on_note);
  for (auto& o : result.scenarios) o.measured = measureRun(o.iterative, o.pd, options.period, o.scenario.q_desired);

  // What the theory says about each scenario: (a)–(d) with the report's γ, and ρ_local. α does
  // not depend on K, so one computation serves all five.
  const Arm arm = seedArm(result.scenarios.front().scenario.stiffness);
  AlphaOptions alpha_options;
  alpha_options.max_seconds = 10.0;
  const AlphaResult alpha = computeAlpha(arm, alpha_options);
  const ConditionAlpha used = conditionAlpha(alpha);  // the conditions' α (analysis/condition_alpha.hpp)
  result.alpha = used.value;
  result.alpha_source = used.brief;
  for (auto& o : result.scenarios) {
    const SeedScenario& s = o.scenario;
    const IterativeGains gains{s.kp, s.kd, s.beta};
    ConditionOptions co;
    co.gamma = s.gamma;
    const ConditionsResult c = checkConditions(s.stiffness, gains, result.alpha, co);
    o.conditions = c.toJson();
    std::string failing;
    for (const Condition& k : c.conditions)
      if (!k.holds) failing += (failing.empty() ? "(" : ", (") + k.name + ")";
    o.conditions_summary = failing.empty() ? "all hold" : failing + " fail";
    o.rho_local = rhoLocal(seedArm(s.stiffness), gains, s.q_desired);
  }
  result.interrupted = options.cancel && options.cancel->load();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

nlohmann::json ReproduceResult::toJson() const {
  nlohmann::json j;
  j["scenarios"] = nlohmann::json::array();
  for (const auto& o : scenarios) {
    nlohmann::json s = o.measured.toJson();
    s["name"] = o.scenario.name;
    s["report_saw"] = o.scenario.report_saw;
    s["peak_torque"] = toJsonArray(o.iterative.peak_torque);
    s["file"] = o.scenario.name + ".json";
    s["conditions"] = o.conditions_summary;
    s["rho_local"] = std::isfinite(o.rho_local) ? nlohmann::json(o.rho_local) : nlohmann::json();
    j["scenarios"].push_back(std::move(s));
  }
  j["period"] = period;
  j["alpha"] = {{"value", alpha}, {"source", alpha_source}};
  j["model"] = "reduced";
  j["seconds"] = seconds;
  j["interrupted"] = interrupted;
  return j;
}

std::string ReproduceResult::briefReport() const {
  int converged = 0;
  for (const auto& o : scenarios) converged += o.measured.converged;
  std::ostringstream s;
  s << "reproduce: " << scenarios.size() << " seed scenarios, " << converged << " converged, "
    << formatNumber(seconds, 3) << " s";
  return s.str();
}

std::string ReproduceResult::fullReport() const {
  std::ostringstream s;
  s << briefReport() << "\n";
  for (const auto& o : scenarios)
    s << "  " << o.scenario.name << ": report saw \"" << o.scenario.report_saw << "\"; ejtune: " << o.measured.summary
      << "; conditions (γ = " << o.scenario.gamma << "): " << o.conditions_summary << ", ρ_local "
      << formatNumber(o.rho_local, 3) << "\n";
  return s.str();
}

std::vector<RenderedFigure> writeReproduceReport(const ReproduceResult& result, const std::string& dir) {
  std::filesystem::create_directories(dir);
  std::vector<RenderedFigure> figures;
  std::vector<size_t> first_figure;
  for (const auto& o : result.scenarios) {
    const std::string sub = dir + "/" + o.scenario.name;
    std::filesystem::create_directories(sub);
    o.iterative.series.writeCsv(sub + "/timeseries.csv", o.scenario.q_desired);
    o.pd.series.writeCsv(sub + "/timeseries-pd.csv", o.scenario.q_desired);
    nlohmann::json j;
    j["scenario"] = scenarioJson(o.scenario);
    j["measured"] = o.measured.toJson();
    j["gravity_at_target"] = toJsonArray(o.gravity_at_target);
    j["conditions"] = o.conditions;
    j["rho_local"] = std::isfinite(o.rho_local) ? nlohmann::json(o.rho_local) : nlohmann::json();
    j["iterative"] = o.iterative.toJson();
    j["pd"] = o.pd.toJson();
    writeFileAtomically(dir + "/" + o.scenario.name + ".json", jsonText(j) + "\n");
    TimeResponse input;
    input.label = o.scenario.name;
    input.run = &o.iterative;
    input.baseline = &o.pd;
    input.q_desired = o.scenario.q_desired;
    input.gravity_at_target = o.gravity_at_target;
    input.stiffness = o.scenario.stiffness;
    first_figure.push_back(figures.size());
    for (const Figure& f : timeResponseFigures(o.scenario.name, input)) figures.push_back(writeFigure(sub, f));
  }
  first_figure.push_back(figures.size());
  renderFigures(figures, 2);

  ReportPage page("ejtune reproduce: the seed report's simulations");
  page.paragraph("The five simulations of the seed report (SPEC §7) re-run: seed arm (3 uniform links of 1 m, 10, 7.5 and 5 kg, "
                 "B = I), reduced model, no dissipation, q_0 = (−π/2, 0, 0) at rest, timer T = " +
                 formatNumber(result.period, 3) + " s, convergence tolerance 1e-3 rad on ‖q − q_d‖∞ held for two periods "
                 "(SPEC §2). Each scenario also runs the PD with the same K_P/β and K_D and no gravity compensation. "
                 "The conditions use α = " + formatNumber(result.alpha, 7) + " (" + result.alpha_source + ").");
  page.heading("What the report saw, what ejtune measures");
  std::vector<std::vector<std::string>> rows;
  for (const auto& o : result.scenarios) {
    const ScenarioMeasures& m = o.measured;
    rows.push_back({o.scenario.name, o.scenario.report_saw,
                    m.diverged ? "diverged" : (m.converged ? "yes" : "no"),
                    m.convergence_time ? formatNumber(*m.convergence_time, 3) : "–",
                    std::to_string(m.iterations) + " / " + std::to_string(m.updates),
                    formatNumber(m.final_error, 2), formatNumber(m.residual_error, 2),
                    formatNumber(m.link_amplitude, 2), formatNumber(m.theta_amplitude, 2),
                    formatNumber(m.observed_ratio, 2), formatNumber(o.rho_local, 2), o.conditions_summary,
                    formatNumber(m.pd_final_error, 2)});
  }
  page.table({"scenario", "the report saw", "converged", "t_c [s]", "updates to t_c / in horizon", "final ‖e‖ [rad]",
              "last-period max |e| [rad]", "link osc. ± [rad]", "θ osc. ± [rad]", "observed error ratio per update", "ρ_local", "(a)–(d) with the report's γ",
              "PD final ‖e‖ [rad]"},
             rows);
  for (size_t k = 0; k < result.scenarios.size(); ++k) {
    const auto& o = result.scenarios[k];
    page.heading(o.scenario.name + " (seed " + o.scenario.seed_figures + ")");
    std::string errors;
    for (double e : o.measured.update_errors) errors += (errors.empty() ? "" : ", ") + formatNumber(e, 2);
    page.paragraph("The report saw: " + o.scenario.report_saw + ". ejtune: " + o.measured.summary +
                   ". ‖q_d − q‖ just before the updates: " + (errors.empty() ? "none" : errors) + " rad" +
                   ". Peak torque [" + numberList(o.iterative.peak_torque) + "] Nm. Data: " + o.scenario.name +
                   ".json, " + o.scenario.name + "/timeseries.csv.");
    for (size_t f = first_figure[k]; f < first_figure[k + 1]; ++f) page.figure(figures[f], o.scenario.name + "/");
  }
  page.heading("Scenario parameters");
  std::vector<std::vector<std::string>> params;
  for (const auto& o : result.scenarios) {
    const SeedScenario& s = o.scenario;
    params.push_back({s.name, numberList(s.stiffness), numberList(s.kp), numberList(s.kd), formatNumber(s.beta, 4),
                      formatNumber(s.gamma, 3), numberList(s.q_desired), formatNumber(s.horizon, 3), s.seed_figures});
  }
  page.table({"scenario", "K [Nm/rad]", "K_P", "K_D", "β", "γ", "q_d [rad]", "horizon [s]", "seed figures"}, params);
  page.write(dir + "/index.html", dir + "/report.md");
  return figures;
}

}  // namespace ejtune
