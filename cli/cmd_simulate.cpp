// ejtune simulate: one closed-loop run (SPEC §2, §8).
#include <chrono>
#include <fstream>
#include <iostream>

#include "controller/iterative_controller.hpp"
#include "analysis/pd_controller.hpp"
#include "analysis/pd_gravity_controller.hpp"
#include "analysis/pid_controller.hpp"
#include "analysis/simulator.hpp"
#include "cli/common.hpp"
#include "cli/sampling_flags.hpp"
#include "model/sampling_rules.hpp"
#include "model/input_error.hpp"
#include "model/json_text.hpp"
#include "model/output_file.hpp"
#include "reports/interrupt.hpp"
#include "reports/simulation_report.hpp"

namespace ejtune::cli {
namespace {

/// The wall-clock budget of one `simulate` run [s]: the seed runs take ~10 ms, a 240-s horizon on
/// the iiwa well under a second; two minutes only ends what would otherwise look like a hang.
constexpr double kSimulateMaxSeconds = 60.0;  // issue 25: no run past a minute unless asked

struct SimulateFlags {
  ArmFlags arm;
  SamplingFlags sampling;
  GainFlags gains;
  RunFlags run;
  OutputFlags output;
  ProgressFlags progress;
  std::string rtol, atol, integrator, max_steps, max_seconds;
};

std::unique_ptr<Controller> makeController(const std::string& kind, const GainSet& set,
                                           const Eigen::VectorXd& qd, const Eigen::VectorXd& ki,
                                           const ElasticJointPlant& plant) {
  if (kind == "iterative") return std::make_unique<IterativeController>(set.controller(qd));
  if (kind == "pd") return std::make_unique<PdController>(set.gains, qd);
  if (kind == "pd-gravity") return std::make_unique<PdGravityController>(set.gains, qd, plant);
  if (kind == "pid") return std::make_unique<PidController>(set.gains, ki, qd);
  throw InputError("--controller", 0, "--controller",
                   "must be iterative, pd, pd-gravity or pid, not '" + kind + "'");
}

// The gains were tuned for one controller and are run on another (issue 22: gains tuned in
// continuous time diverge as a 1-kHz loop): say so, and say when a baseline ignores the sampling.
void warnAboutController(const SimulateFlags& f, const GainSet& set, const Sampling& sampling) {
  if (f.run.controller != "iterative" && sampling.sampled())
    std::cerr << "simulate: note: the " << f.run.controller
              << " baseline runs in continuous time; the digital controller applies to the iterative scheme\n";
  if (set.sampling && !(*set.sampling == sampling))
    std::cerr << "simulate: warning: " << f.gains.gains_file << " was tuned for " << samplingText(*set.sampling)
              << ", this run is " << samplingText(sampling) << "\n";
}

int run(const SimulateFlags& f) {
  Arm arm = loadArm(f.arm);
  applySamplingFlags(f.sampling, arm);
  const int n = arm.dof();
  const GainSet set = resolveGainSet(f.gains, n);
  const Eigen::VectorXd q0 = parseVectorFlag(f.run.q0, n, "--q0");
  const Eigen::VectorXd qd = parseVectorFlag(f.run.qd, n, "--qd");
  SimulationOptions options;
  options.trigger = set.trigger;
  options.duration = positiveScalarFlag(f.run.duration, "--duration", options.duration);
  options.tolerance = positiveScalarFlag(f.run.tol, "--tol", options.tolerance);
  if (!f.rtol.empty()) options.relative_tolerance = parseScalarFlag(f.rtol, "--rtol");
  if (!f.atol.empty()) options.absolute_tolerance = parseScalarFlag(f.atol, "--atol");
  applyLimits(resolveLimits(f.run.limits, arm), options);
  options.sampling = arm.sampling;
  if (!f.integrator.empty()) {
    const auto integrator = parseIntegrator(f.integrator);
    if (!integrator)
      throw InputError("--integrator", 0, "--integrator", std::string("must be ") + kIntegratorNames + ", not '" + f.integrator + "'");
    options.integrator = *integrator;
    options.choose_stiff_integrator = false;  // the user's choice, refused up front when it cannot answer
  }
  // Budgets: a stiff or endless run ends as a reported result ("step budget reached at t = ..."), not a hang.
  options.max_seconds = positiveScalarFlag(f.max_seconds, "--max-seconds", kSimulateMaxSeconds);
  if (!f.max_steps.empty()) {
    const double steps = parseScalarFlag(f.max_steps, "--max-steps");
    if (!(steps >= 1) || steps > 1e12) throw InputError("--max-steps", 0, "--max-steps", "must be in [1, 1e12]");
    options.max_steps = static_cast<long>(steps);
  }
  if (const auto problem = options.problem()) throw flagError(*problem);  // SimulationOptions' rules
  const Eigen::VectorXd ki = f.run.ki.empty() ? Eigen::VectorXd(0.5 * set.gains.kp / set.gains.beta)
                                              : parseVectorFlag(f.run.ki, n, "--ki");
  if ((ki.array() < 0).any()) throw InputError("--ki", 0, "--ki", "K_I must be non-negative");
  const ElasticJointPlant plant(arm, parseDriveModel(f.run.model));
  auto controller = makeController(f.run.controller, set, qd, ki, plant);
  warnAboutController(f, set, arm.sampling);
  const std::string out = checkOutDir(f.output);
  options.record_series = !out.empty();

  const auto started = std::chrono::steady_clock::now();
  endRunOnInterrupt("simulate", f.output, "before the horizon; nothing was written");
  const SimulationResult result = simulate(plant, *controller, plant.restingState(q0), qd, options);
  // A stiff run that no stepper could finish within the step budget was refused after its first
  // steps: bad input (exit 2, nothing written), naming the joint and parameter that make it stiff.
  if (result.refused) throw InputError("--max-steps", 0, "--max-steps", result.stop_reason);
  // From here Ctrl-C is a request the figure rendering checks between figures: the files written
  // stay whole, and the run ends with exit 130 saying what is there.
  if (!out.empty()) (void)installInterruptFlag();
  else restoreInterrupt();
  if (f.progress.show(false))
    std::cerr << "simulate: " << result.steps << " steps in "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() << " s\n";
  if (!result.stop_reason.empty()) std::cerr << "simulate: note: " << result.stop_reason << "\n";

  nlohmann::json json = result.toJson();
  if (!out.empty()) {
    makeOutDir(out);
    result.series.writeCsv(out + "/timeseries.csv", qd);
    writeFileAtomically(out + "/summary.json", jsonText(json) + "\n");
    const auto figures = writeSimulationReport(out, result, plant, qd, "ejtune simulate " + f.arm.path);
    if (interruptRequested())
      return reportInterrupted(f.output, "simulate: interrupted (Ctrl-C) while rendering the figures; timeseries.csv, "
                                         "summary.json and the figures rendered so far are in " + out);
    restoreInterrupt();
    for (const auto& fig : figures)
      if (!fig.rendered) std::cerr << "simulate: " << fig.name << ": " << fig.error << "\n";
    if (result.series.stride > 1)
      std::cerr << "simulate: note: timeseries.csv and the figures keep every " << result.series.stride
                << "th of the run's " << result.steps << " steps (at most " << options.max_series_points
                << " rows, evenly over the run)\n";
    std::cerr << "simulate: wrote " << out << "/timeseries.csv, summary.json, figures and report.html\n";
  }
  emit(f.output, json, result.fullReport());
  return kSuccess;
}

const Registrar registrar({30, [](CLI::App& app) -> std::function<int()> {
  auto flags = std::make_shared<SimulateFlags>();
  CLI::App* sub = app.add_subcommand("simulate", "run the closed loop on the full elastic-joint model");
  addArmFlags(sub, flags->arm);
  addSamplingFlags(sub, flags->sampling);
  addGainFlags(sub, flags->gains, true);
  addRunFlags(sub, flags->run);
  sub->add_option("--rtol", flags->rtol, "integrator relative tolerance (default 1e-9)");
  sub->add_option("--atol", flags->atol, "integrator absolute tolerance (default 1e-9)");
  sub->add_option("--integrator", flags->integrator,
                  "rkf78, dop853 (fewer evaluations where elastic modes bound the step) or rosenbrock4 (implicit, "
                  "for stiff runs); default rkf78, rosenbrock4 where the run is stiff (docs/integrators.md)");
  sub->add_option("--max-steps", flags->max_steps, "integration step budget (default 2e7); the run ends there, said so");
  sub->add_option("--max-seconds", flags->max_seconds, "wall-clock budget [s] (default 60); the run ends there, said so");
  addProgressFlags(sub, flags->progress);
  addOutputFlags(sub, flags->output);
  return [flags] { return run(*flags); };
}});

}  // namespace
}  // namespace ejtune::cli
