// ejtune region: convergence regions in a plane of parameters (SPEC §6, §8).
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <fstream>
#include <iostream>
#include <thread>

#include "analysis/alpha.hpp"
#include "analysis/condition_alpha.hpp"
#include "cli/common.hpp"
#include "cli/sampling_flags.hpp"
#include "model/input_error.hpp"
#include "model/json_text.hpp"
#include "model/output_file.hpp"
#include "cli/interrupt_exit.hpp"
#include "model/text_format.hpp"
#include "reports/interrupt.hpp"
#include "cli/progress_bar.hpp"
#include "reports/region_horizon.hpp"
#include "reports/region_journal.hpp"
#include "reports/region_output.hpp"
#include "reports/region_alpha.hpp"
#include "reports/region_cost.hpp"
#include "parallel/task_executor.hpp"
#include "parallel/thread_pool.hpp"

namespace ejtune::cli {
namespace {

/// Wall-clock budget of one simulated point [s]; a point takes milliseconds to a second.
constexpr double kRegionRunSeconds = 120.0;
constexpr double kMaxRegionHorizon = 10000.0;  ///< longest --duration [s]
constexpr std::size_t kMaxChosenPoints = 20;    ///< --point, repeated

struct RegionFlags {
  ArmFlags arm;
  SamplingFlags sampling;
  UncertaintyFlags uncertainty;
  GainFlags gains;
  std::string q0, qd, duration, tol, model = "reduced", max_steps;
  LimitFlags limits;
  std::string x, y, alpha;
  int resolution = 40, coarse = 9, threads = 0;
  std::vector<std::string> points;
  std::string resume;
  bool no_simulation = false;
  ProgressFlags progress;
  OutputFlags output;
};

// The settings a journal is tied to: resuming needs all of them equal.
nlohmann::json settingsJson(const RegionBase& base, const RegionOptions& o, double alpha) {
  const GainSet& s = base.set;
  return {{"arm", base.arm.name},
          {"arm_file", base.arm.source_file},
          {"stiffness", toJsonArray(base.arm.drives.stiffness)},
          {"kp", toJsonArray(s.gains.kp)},
          {"kd", toJsonArray(s.gains.kd)},
          {"beta", s.gains.beta},
          {"gamma", s.gamma ? nlohmann::json(*s.gamma) : nlohmann::json()},
          {"trigger", toString(s.trigger.kind)},
          {"period", s.trigger.period},
          {"threshold", s.trigger.threshold},
          {"min_dwell", s.trigger.min_dwell},
          {"ramp", s.ramp},
          {"q0", toJsonArray(base.q_initial)},
          {"qd", toJsonArray(base.q_desired)},
          {"duration", base.simulation.duration},
          {"tol", base.simulation.tolerance},
          {"torque_limit", toJsonArray(base.simulation.torque_limit)},
          {"speed_limit", toJsonArray(base.simulation.speed_limit)},
          {"spring_torque_limit", toJsonArray(base.simulation.spring_torque_limit)},
          {"ramp_speed", toJsonArray(s.ramp_speed)},
          {"model", base.model == DriveModel::reduced ? "reduced" : "complete"},
          {"x", {{"name", o.x.key()}, {"lo", o.x.lo}, {"hi", o.x.hi}}},
          {"y", {{"name", o.y.key()}, {"lo", o.y.lo}, {"hi", o.y.hi}}},
          {"resolution", o.resolution},
          {"coarse", o.coarse},
          {"alpha", alpha},
          {"uncertainty", base.arm.uncertainty.toJson()},
          {"simulated", o.simulated}};
}

// The command line that reproduces this run (flags as given).
std::string commandLine(const RegionFlags& f) {
  std::string s = "ejtune region " + f.arm.path;
  auto add = [&](const char* flag, const std::string& value) {
    if (!value.empty()) s += std::string(" ") + flag + "=" + value;
  };
  add("--stiffness", f.arm.stiffness);
  add("--payload", f.uncertainty.payload), add("--payload-at", f.uncertainty.payload_at);
  add("--stiffness-tolerance", f.uncertainty.stiffness_tolerance), add("--mass-tolerance", f.uncertainty.mass_tolerance);
  add("--x", f.x), add("--y", f.y);
  add("--kp", f.gains.kp), add("--kd", f.gains.kd), add("--beta", f.gains.beta), add("--gamma", f.gains.gamma);
  add("--gains", f.gains.gains_file), add("--trigger", f.gains.trigger), add("--period", f.gains.period);
  add("--threshold", f.gains.threshold), add("--min-dwell", f.gains.min_dwell), add("--ramp", f.gains.ramp);
  add("--q0", f.q0), add("--qd", f.qd), add("--duration", f.duration), add("--tol", f.tol);
  add("--ramp-speed", f.gains.ramp_speed);
  add("--torque-limit", f.limits.torque), add("--speed-limit", f.limits.speed);
  add("--spring-torque-limit", f.limits.spring_torque);
  if (f.limits.none) s += " --no-limits";
  if (f.model != "reduced") add("--model", f.model);
  add("--alpha", f.alpha);
  s += " --resolution=" + std::to_string(f.resolution) + " --coarse=" + std::to_string(f.coarse);
  for (const auto& p : f.points) add("--point", p);
  if (f.no_simulation) s += " --no-simulation";
  return s;
}

// The default horizon (8 updates and the settle window at the plane's longest period) must be one
// region simulates (issue 25: --period 1e9 made it 1e10 s, and each point ran to its wall-clock
// budget keeping its time series): beyond kMaxRegionHorizon the flag that sets that period is
// refused, with the longest period (or dwell) that fits.
void checkDefaultHorizon(const UpdateTrigger& longest, const RegionFlags& f, const RegionOptions& o) {
  if (defaultRegionHorizon(longest) <= kMaxRegionHorizon) return;
  const bool velocity = longest.kind == UpdateTrigger::Kind::velocity;
  const auto horizonAt = [&](double value) {
    UpdateTrigger t = longest;
    (velocity ? t.min_dwell : t.period) = value;
    return defaultRegionHorizon(t);
  };
  double fits = 0.0, beyond = velocity ? longest.min_dwell : longest.period;  // horizonAt is monotone
  for (int k = 0; k < 100; ++k) {
    const double middle = 0.5 * (fits + beyond);
    (horizonAt(middle) <= kMaxRegionHorizon ? fits : beyond) = middle;
  }
  std::string flag = velocity ? "--min-dwell" : "--period";
  bool axis_sets_it = false;
  for (const auto& [axis, name] : {std::pair{&o.x, "--x"}, std::pair{&o.y, "--y"}})
    if (!velocity && axis->name == RegionAxisName::period && axis->hi == longest.period) flag = name, axis_sets_it = true;
  // Neither an axis nor a flag: the gains file's.
  const bool from_file =
      !axis_sets_it && (velocity ? f.gains.min_dwell : f.gains.period).empty() && !f.gains.gains_file.empty();
  const std::string where = from_file ? f.gains.gains_file : flag;
  throw InputError(where, 0, from_file ? (velocity ? "min_dwell" : "period") : flag,
                   "every point is simulated for 8 updates and the settle window, " +
                       formatNumber(defaultRegionHorizon(longest), 3) + " s at this " + (velocity ? "dwell" : "period") +
                       ", beyond region's " + std::to_string(static_cast<int>(kMaxRegionHorizon)) + " s: at most " + formatNumber(fits, 4) +
                       " s (simulate takes longer ones)");
}

// Where the base point sits on an axis (scales: 1), or nullopt when it has no value there.
std::optional<double> baseValue(const RegionBase& base, const RegionAxis& a) {
  switch (a.name) {
    case RegionAxisName::stiffness_scale:
    case RegionAxisName::kp_scale:
    case RegionAxisName::kd_scale: return 1.0;
    case RegionAxisName::beta: return base.set.gains.beta;
    case RegionAxisName::gamma: return base.set.gamma;
    case RegionAxisName::period: return base.set.trigger.period;
    case RegionAxisName::payload:
      return base.arm.uncertainty.payload ? base.arm.uncertainty.payload->mass_upper : 0.0;
    case RegionAxisName::stiffness_tolerance: return base.arm.uncertainty.stiffness_tolerance;
    case RegionAxisName::control_rate:
      return base.simulation.sampling.sampled() ? std::optional(base.simulation.sampling.rate) : std::nullopt;
    case RegionAxisName::delay:
      return base.simulation.sampling.sampled() ? std::optional(double(base.simulation.sampling.delay)) : std::nullopt;
  }
  return std::nullopt;
}

int run(const RegionFlags& f) {
  // Everything the user gave is checked before anything runs or is written.
  RegionBase base;
  base.arm = loadArm(f.arm);
  applySamplingFlags(f.sampling, base.arm);
  applyUncertaintyFlags(f.uncertainty, base.arm);
  const int n = base.arm.dof();
  base.set = resolveGainSet(f.gains, n);
  base.q_initial = parseVectorFlag(f.q0, n, "--q0");
  base.q_desired = parseVectorFlag(f.qd, n, "--qd");
  base.simulation.duration = positiveScalarFlag(f.duration, "--duration", base.simulation.duration);
  // Every point is simulated over the whole horizon (and the report's figure runs too): a horizon
  // of days would spend each point's wall-clock budget, point after point.
  if (base.simulation.duration > kMaxRegionHorizon)
    throw InputError("--duration", 0, "--duration",
                     "at most " + std::to_string(static_cast<int>(kMaxRegionHorizon)) +
                         " s for region (every point is simulated to the horizon); simulate takes longer ones");
  base.simulation.tolerance = positiveScalarFlag(f.tol, "--tol", base.simulation.tolerance);
  base.simulation.max_seconds = kRegionRunSeconds;  // a stiff point ends as a stopped run, not a hang
  applyLimits(resolveLimits(f.limits, base.arm), base.simulation);
  base.simulation.sampling = base.arm.sampling;  // the robot's digital controller, when it has one
  base.model = parseDriveModel(f.model);
  const ElasticJointPlant check_model(base.arm, base.model);  // the complete model needs a planar arm

  RegionOptions options;
  options.x = parseRegionAxis(f.x, "--x");
  options.y = parseRegionAxis(f.y, "--y");
  for (const auto& [axis, flag] : {std::pair{options.x, "--x"}, std::pair{options.y, "--y"}})
    if (axis.name == RegionAxisName::delay && !base.simulation.sampling.sampled())
      throw InputError(flag, 0, flag, "a delay axis needs a digital controller (a controller: block or --control-rate)");
  options.resolution = f.resolution;
  options.coarse = f.coarse;
  if (const auto problem = options.problem()) throw flagError(*problem);  // RegionOptions' rules
  if (f.threads < 0) throw InputError("--threads", 0, "--threads", "must be positive");
  // The horizon must let a point converge in SPEC §2's sense with the longest period of the plane.
  UpdateTrigger longest = base.set.trigger;
  for (const RegionAxis* a : {&options.x, &options.y})
    if (a->name == RegionAxisName::period) longest.period = std::max(longest.period, a->hi);
  if (f.duration.empty()) {
    checkDefaultHorizon(longest, f, options);
    base.simulation.duration = defaultRegionHorizon(longest);
  }
  std::vector<std::string> warnings;
  if (const auto w = horizonWarning(base.simulation.duration, longest); w && !f.no_simulation) {
    warnings.push_back(*w);
    std::cerr << "region: warning: " << *w << "\n";
  }
  options.threads = static_cast<int>(
      clampThreads(f.threads > 0 ? static_cast<unsigned>(f.threads) : threadsPerRank(), "--threads", stderrLines()));
  options.simulated = !f.no_simulation;
  if (!f.max_steps.empty()) {
    const double steps = parseScalarFlag(f.max_steps, "--max-steps");
    if (!(steps >= 1) || steps > 1e12) throw InputError("--max-steps", 0, "--max-steps", "must be in [1, 1e12]");
    options.max_steps = static_cast<long>(steps);
  }
  checkRegionCost(base, options);  // a stiff arm's region is refused before α and the first run

  std::vector<ChosenPoint> points;
  if (auto bx = baseValue(base, options.x), by = baseValue(base, options.y); bx && by)
    if (*bx >= options.x.lo && *bx <= options.x.hi && *by >= options.y.lo && *by <= options.y.hi)
      points.push_back({"base point", *bx, *by});
  // Each chosen point is two runs kept whole for the report's figures (six of them).
  if (f.points.size() > kMaxChosenPoints)
    throw InputError("--point", 0, "--point",
                     std::to_string(f.points.size()) + " points given; at most " + std::to_string(kMaxChosenPoints) +
                         " (each adds two simulations kept for six figures)");
  for (const std::string& text : f.points) {
    if (text.find(',') == std::string::npos) throw InputError("--point", 0, "--point", "needs X,Y, not '" + text + "'");
    const Eigen::VectorXd p = parseVectorFlag(text, 2, "--point");
    if (p[0] < options.x.lo || p[0] > options.x.hi || p[1] < options.y.lo || p[1] > options.y.hi)
      throw InputError("--point", 0, "--point", "(" + text + ") lies outside the plane");
    points.push_back({"point " + text, p[0], p[1]});
  }

  // α for the conditions: the user's (taken as an upper bound), else the certified upper end of
  // the bracket, else the best lower bound (said so).
  // With an uncertainty, α is the sup over the set as well (certified the same way); on a
  // payload axis it changes along the axis, so each payload range gets its own, computed once.
  const ConditionAlpha used = f.alpha.empty() ? regionAlpha(base.arm) : givenAlpha(parseAlphaFlag(f.alpha));
  const double alpha = used.value;
  const bool payload_axis = options.x.name == RegionAxisName::payload || options.y.name == RegionAxisName::payload;
  const bool per_point = payload_axis && !used.given;
  const std::string alpha_source =
      used.source + (per_point ? "; per point along the payload axis (the value is the base point's)" : "");
  auto alpha_lock = std::make_shared<std::mutex>();
  auto alpha_by_payload = std::make_shared<std::map<std::pair<double, double>, double>>();
  options.theory = [=, &base](const RegionSetting& s) {
    if (!per_point) return theoryVerdict(s, alpha);
    const std::pair<double, double> key{s.uncertainty.payload->mass_lower, s.uncertainty.payload->mass_upper};
    std::lock_guard guard(*alpha_lock);
    auto hit = alpha_by_payload->find(key);
    if (hit == alpha_by_payload->end()) hit = alpha_by_payload->emplace(key, regionAlpha(pointArm(base, s)).value).first;
    return theoryVerdict(s, hit->second);
  };
  options.static_map = [&base](const RegionSetting& s) { return staticVerdict(base, s); };

  const nlohmann::json settings = settingsJson(base, options, alpha);
  const bool resuming = !f.resume.empty();
  // Under mpirun every rank runs this command; rank 0 alone reads the journal, writes files and
  // shows progress, the others compute points (parallel/task_executor.hpp).
  ThreadPool pool(static_cast<unsigned>(options.threads), stderrLines());
  TaskExecutor executor(pool);
  const bool root = executor.root();
  if (resuming) {
    if (root) options.resumed = loadRegionJournal(f.resume, settings);
    if (executor.ranks() > 1) {
      nlohmann::json shared = nlohmann::json::array();
      for (const auto& s : options.resumed) shared.push_back(s.toJson());
      const std::vector<std::uint8_t> bytes = nlohmann::json::to_msgpack(shared);
      const std::string text = executor.shareFromRoot(root ? std::string(bytes.begin(), bytes.end()) : "");
      if (!root)
        for (const auto& j : nlohmann::json::from_msgpack(text)) options.resumed.push_back(RegionSample::fromJson(j));
    }
  }

  // Finished points go to the journal in the output directory (or, with no --out, in a
  // temporary one that is kept only when the run is interrupted).
  std::string out = f.output.out_dir.empty() ? f.resume : f.output.out_dir;
  bool temporary = false;
  std::optional<RegionJournal> journal;
  if (root) {
    if (out.empty()) {
      std::string pattern = (std::filesystem::temp_directory_path() / "ejtune-region-XXXXXX").string();
      if (!mkdtemp(pattern.data())) throw OutputError(pattern, "cannot create a temporary directory");
      out = pattern;
      temporary = true;
    } else {
      OutputFlags o = f.output;
      o.out_dir = out;
      prepareOutDir(o);  // the journal takes each point as it arrives
    }
    if (resuming && out != f.resume && std::filesystem::exists(std::filesystem::path(f.resume) / kRegionJournal)) {
      // Continuing into another directory: it starts with the resumed points.
      RegionJournal copy(out, settings, false);
      for (const auto& s : options.resumed) copy.append(s);
    }
    journal.emplace(out, settings, resuming);
    options.on_sample = [&journal](const RegionSample& s) { journal->append(s); };
  }
  options.cancel = &installInterruptFlag();
  executor.cancel = options.cancel;
  options.executor = &executor;
  options.on_note = stderrLines();
  // mpirun ends a run it was told to stop (Ctrl-C) or whose rank died with SIGTERM to every rank:
  // rank 0 then says where the finished points are (each is journalled as it arrives).
  // mpirun may drop what rank 0 writes while it ends the job, so where the points go is also
  // said at the start, even with --quiet.
  static std::string stop_note;
  if (root && executor.ranks() > 1) {
    stop_note = "region: stopped (SIGTERM: mpirun was interrupted, or a rank failed); every finished point is kept in " +
                journal->path() + "\nregion: continue with the same command and --resume " + out + "\n";
    installTerminationNote(stop_note.c_str());
    std::cerr << "region: " << executor.ranks() << " ranks; every finished point goes to " << journal->path()
              << " as it arrives: if the run is stopped, continue it with the same command and --resume " << out
              << "\n";
  }

  const bool quiet = !f.progress.show(true) || !root;
  ProgressBar bar("region", !quiet);
  int simulated_done = 0;
  options.progress = [&](const std::string& stage, const SamplerProgress& p) {
    if (stage == "simulations") simulated_done = p.finished;
    const std::string note = stage == "simulations" ? "· " + std::to_string(p.finished) + " simulations (full grid " +
                                                          std::to_string(options.resolution * options.resolution) + ")"
                                                    : "";
    bar.update(stage + " round " + std::to_string(p.round), p.round_finished, p.round_size, note);
  };
  if (!quiet)
    std::cerr << "region: α = " << alpha << " (" << alpha_source << "), "
              << (executor.ranks() > 1 ? std::to_string(executor.ranks()) + " ranks × " : std::string())
              << options.threads << " threads"
              << (resuming ? ", resuming " + std::to_string(options.resumed.size()) + " points" : "") << "\n";
  RegionResult result;
  try {
    result = runRegion(base, options);
  } catch (const RankFailure& e) {
    // Every point that arrived before the failure is in the journal.
    throw RankFailure(e.rank(), e.task(),
                      e.detail() + "; every finished point is kept in " + out + "/" + kRegionJournal +
                          "; rerun the same command with --resume " + out);
  }
  bar.finish();
  if (!root) return result.interrupted ? 130 : kSuccess;
  journal->check();

  if (result.interrupted) {
    return reportInterrupted(f.output, "region: interrupted (Ctrl-C); " + std::to_string(simulated_done) +
                                           " new simulations and every finished point are kept in " + journal->path() +
                                           "\nregion: continue with the same command and --resume " + out);
  }
  if (result.point_budget_reached) {
    warnings.push_back("the refinement stopped at the budget of " + std::to_string(kMaxRegionPoints) +
                       " points a stage: the boundaries are resolved more coarsely than the " +
                       std::to_string(options.resolution) + "×" + std::to_string(options.resolution) + " grid asks");
    std::cerr << "region: warning: " << warnings.back() << "\n";
  }
  nlohmann::json json = result.toJson();
  json["alpha"] = {{"value", alpha}, {"source", alpha_source}};
  json["duration"] = base.simulation.duration;
  json[kRanksKey] = executor.ranks();
  if (!warnings.empty()) json["warnings"] = warnings;
  if (!temporary) {
    RegionReportContext context;
    context.base = &base;
    context.alpha = alpha;
    context.alpha_source = alpha_source;
    context.points = points;
    context.settings = settings;
    context.command = commandLine(f);
    context.warnings = warnings;
    const auto figures = writeRegionReport(out, result, context);
    if (interruptRequested()) {  // during the figures: the points are all kept, the report is not whole
      return reportInterrupted(f.output, "region: interrupted (Ctrl-C) while rendering the figures; every point is kept in " +
                                             journal->path() + "\nregion: write the report again with the same command and --resume " +
                                             out);
    }
    for (const auto& fig : figures)
      if (!fig.rendered) std::cerr << "region: " << fig.name << ": " << fig.error << "\n";
    writeFileAtomically(out + "/region.json", jsonText(json) + "\n");  // with α
    json["report"] = out + "/report.html";
    if (!quiet) std::cerr << "region: wrote " << out << "/report.html, report.md, region.json, samples.csv and figures\n";
  } else {
    std::error_code ec;
    std::filesystem::remove_all(out, ec);
  }
  emit(f.output, json, result.fullReport());
  return kSuccess;
}

const Registrar registrar({80, [](CLI::App& app) -> std::function<int()> {
  auto flags = std::make_shared<RegionFlags>();
  CLI::App* sub = app.add_subcommand("region", "convergence regions over two parameters: theory, static map, simulation");
  addArmFlags(sub, flags->arm);
  addSamplingFlags(sub, flags->sampling);
  addUncertaintyFlags(sub, flags->uncertainty);
  sub->add_option("--x", flags->x,
                  "x axis NAME:LO:HI, NAME one of stiffness_scale, kp_scale, kd_scale, beta, gamma, period, "
                  "payload (kg: the payload up to it), stiffness_tolerance (r: K within ±r), "
                  "control_rate (Hz), delay (samples; needs a controller: block or --control-rate)")
      ->required();
  sub->add_option("--y", flags->y, "y axis NAME:LO:HI")->required();
  addGainFlags(sub, flags->gains, true);
  sub->add_option("--q0", flags->q0, "initial link position, at rest [rad]")->required();
  sub->add_option("--qd", flags->qd, "desired link position q_d [rad]")->required();
  sub->add_option("--duration", flags->duration,
                  "simulation horizon [s] (default max(12, 8 T + 2 T): room for 8 updates before t_c)");
  sub->add_option("--tol", flags->tol, "convergence tolerance on ‖q − q_d‖∞ [rad] (default 1e-3)");
  addLimitFlags(sub, flags->limits, "largest |u_j| the motors give (they saturate there)");
  sub->add_option("--model", flags->model, "reduced|complete (default reduced)");
  sub->add_option("--alpha", flags->alpha, "α for the conditions (an upper bound); default: computed");
  sub->add_option("--resolution", flags->resolution, "resolve boundaries as finely as an R×R grid (default 40)");
  sub->add_option("--coarse", flags->coarse, "first sampling round: a C×C lattice (default 9)");
  sub->add_option("--max-steps", flags->max_steps,
                  "integration budget of the region's runs, estimated up front where the arm is stiff or sampled fast (default 2e7)");
  sub->add_option("--threads", flags->threads, "points evaluated in parallel (default: the cores)");
  sub->add_option("--point", flags->points, "X,Y: also show the time response there (repeatable)");
  sub->add_option("--resume", flags->resume, "continue the interrupted run whose journal is in DIR");
  sub->add_flag("--no-simulation", flags->no_simulation, "only the theory and static verdicts (fast)");
  addProgressFlags(sub, flags->progress);
  addOutputFlags(sub, flags->output);
  return [flags] { return run(*flags); };
}});

}  // namespace
}  // namespace ejtune::cli
