// ejtune.verify(arm, kp=, kd=, beta=, **) and ejtune.tune(arm, stiffness=None, mode="strict", **)
// (SPEC §5, §8 verify and tune).
#include <thread>

#include "tuner/plant_verification.hpp"
#include "parallel/thread_pool.hpp"
#include "tuner/time_budget.hpp"
#include "tuner/tuner.hpp"
#include "tuner/verification.hpp"
#include "support.hpp"

namespace ejtune::python {

namespace {

std::vector<Scenario> scenariosFrom(Keywords& kw, const Arm& arm) {
  ScenarioRequest request;
  request.file = kw.text("scenarios").value_or("");
  if (const auto r = kw.count("random", 0)) request.random = static_cast<int>(*r);
  if (const auto s = kw.count("seed", 0)) request.seed = static_cast<std::uint64_t>(*s);
  request.q0 = kw.vector("q0", arm.dof());
  request.qd = kw.vector("qd", arm.dof());
  return resolveScenarios(request, arm);
}

ActuatorLimits limitsFrom(Keywords& kw, const Arm& arm) {
  ActuatorLimits limits = arm.actuator_limits;
  if (const auto v = kw.vector("torque_limit", arm.dof())) limits.torque = *v;
  if (const auto v = kw.vector("speed_limit", arm.dof())) limits.speed = *v;
  if (const auto v = kw.vector("spring_torque_limit", arm.dof())) limits.spring_torque = *v;
  return kw.flag("no_limits", false) ? ActuatorLimits{} : limits;
}

DriveModel modelFrom(Keywords& kw) {
  const std::string name = kw.text("model").value_or("reduced");
  if (const auto model = driveModelNamed(name)) return *model;
  kw.fail("model", "must be reduced or complete, not '" + name + "'");
  return DriveModel::reduced;
}

unsigned threadsFrom(Keywords& kw, const ProgressLine& on_note) {
  const long requested = kw.count("threads", 0).value_or(0);
  return clampThreads(static_cast<unsigned>(requested), "threads", on_note);
}

/// verify's result, with the plants when asked for.
struct Verification {
  VerificationResult result;
  std::optional<PlantVerification> plants;
  nlohmann::json json() const {
    nlohmann::json j = result.toJson();
    if (plants) j["plants"] = plants->toJson();
    return j;
  }
};

}  // namespace

void bindVerifyAndTune(py::module_& m) {
  py::class_<GainSet>(m, "GainSet", "gains, γ, the update trigger and the reference ramp")
      .def_property_readonly("kp", [](const GainSet& s) { return s.gains.kp; })
      .def_property_readonly("kd", [](const GainSet& s) { return s.gains.kd; })
      .def_property_readonly("beta", [](const GainSet& s) { return s.gains.beta; })
      .def_readonly("gamma", &GainSet::gamma)
      .def_property_readonly("trigger", [](const GainSet& s) { return toString(s.trigger.kind); })
      .def_property_readonly("period", [](const GainSet& s) { return s.trigger.period; })
      .def_property_readonly("threshold", [](const GainSet& s) { return s.trigger.threshold; })
      .def_property_readonly("min_dwell", [](const GainSet& s) { return s.trigger.min_dwell; })
      .def_readonly("ramp", &GainSet::ramp)
      .def("to_dict", [](const GainSet& s) { return toPython(gainsJson(s)); })
      .def("write", &writeGainSet, py::arg("path"), "a gains file (as `tune --out` writes)");

  py::class_<VerificationResult>(m, "VerificationResult", "a gain set in the full simulator on a scenario set")
      .def_property_readonly("scenarios", [](const VerificationResult& r) { return r.all().scenarios; })
      .def_property_readonly("converged", [](const VerificationResult& r) { return r.all().converged; })
      .def_property_readonly("worst_time", [](const VerificationResult& r) { return r.all().worst_time; })
      .def_property_readonly("mean_time", [](const VerificationResult& r) { return r.all().mean_time; })
      .def("to_dict", [](const VerificationResult& r) { return toPython(r.toJson()); })
      .def("full_report", &VerificationResult::fullReport)
      .def("__repr__", &VerificationResult::briefReport);

  py::class_<Verification>(m, "Verify", "verify's result: the verification, and the plants when asked for")
      .def_property_readonly("verification", [](const Verification& v) { return v.result; })
      .def_property_readonly("scenarios", [](const Verification& v) { return v.result.all().scenarios; })
      .def_property_readonly("converged", [](const Verification& v) { return v.result.all().converged; })
      .def_property_readonly("worst_time", [](const Verification& v) { return v.result.all().worst_time; })
      .def_property_readonly("mean_time", [](const Verification& v) { return v.result.all().mean_time; })
      .def("to_dict", [](const Verification& v) { return toPython(v.json()); })
      .def("__repr__", [](const Verification& v) { return v.result.briefReport(); });

  m.def(
      "verify",
      [](const Arm& given, py::kwargs kwargs) {
        Keywords kw("ejtune.verify", kwargs);
        const Arm arm = adjustedArm(given, kw);
        const GainSet set = gainSetFrom(kw, arm.dof(), true);
        const std::vector<Scenario> scenarios = scenariosFrom(kw, arm);
        VerificationOptions o;
        py::object callback;
        o.progress = progressFrom(kw, callback, o.on_progress);
        o.run.tolerance = kw.number("tol", o.run.tolerance);
        o.run.limits = limitsFrom(kw, arm);
        o.run.sampling = arm.sampling;
        o.run.max_horizon = kw.number("duration", kw.number("max_horizon", o.run.max_horizon));
        const DriveModel model = modelFrom(kw);
        const ProgressLine notes = notesTo(o.progress, o.on_progress);
        const unsigned threads = threadsFrom(kw, notes);
        const long plants = kw.count("plants", 0).value_or(0);
        const auto plant_seed = static_cast<std::uint64_t>(kw.count("plant_seed", 0).value_or(1));
        kw.finish();
        kw.raise(o.problem());
        if (plants > 0 && arm.uncertainty.empty())
          kw.fail("plants", "needs an uncertain arm: an uncertainty: block in the arm file, or payload=, "
                            "stiffness_tolerance=, mass_tolerance=");
        return runInterruptible([&](const std::atomic<bool>* cancel) {
          VerificationOptions with_cancel = o;
          with_cancel.run.cancel = cancel;
          const ElasticJointPlant plant(arm, model);
          ThreadPool pool(threads, notes);
          Verification v;
          v.result = verifyGains(plant, set, scenarios, {}, with_cancel, pool);
          if (plants > 0)
            v.plants = verifyOnPlants(arm, model, set, scenarios, plantSet(arm, static_cast<int>(plants), plant_seed),
                                      with_cancel, pool);
          return v;
        });
      },
      py::arg("arm"),
      "A gain set in the full simulator on a scenario set (SPEC §5). Keywords as `ejtune verify`: kp, kd, beta "
      "(or gains=FILE), trigger, period, ..., scenarios=FILE, random, seed, q0, qd, tol, torque_limit, model, "
      "duration, threads, plants, plant_seed.");

  py::class_<TuneResult>(m, "TuneResult", "tuned gains, the conditions on them and their verification")
      .def_readonly("feasible", &TuneResult::feasible)
      .def_readonly("reason", &TuneResult::reason)
      .def_readonly("gains", &TuneResult::gains)
      .def_readonly("alpha", &TuneResult::alpha)
      .def_property_readonly("mode", [](const TuneResult& r) { return toString(r.mode); })
      .def_readonly("verification", &TuneResult::verification)
      .def_property_readonly("robustness",
                             [](const TuneResult& r) {
                               return r.robustness ? toPython(r.robustness->toJson(gainsJson)) : py::object(py::none());
                             })
      .def_readonly("warnings", &TuneResult::warnings)
      .def_readonly("seconds", &TuneResult::seconds)
      .def("to_dict", [](const TuneResult& r) { return toPython(r.toJson()); })
      .def("brief_report", &TuneResult::briefReport)
      .def("full_report", &TuneResult::fullReport)
      .def("__repr__", &TuneResult::briefReport);

  m.def(
      "tune",
      [](const Arm& given, py::kwargs kwargs) {
        Keywords kw("ejtune.tune", kwargs);
        const Arm arm = adjustedArm(given, kw);
        TuneOptions o;
        const std::string mode = kw.text("mode").value_or("strict");
        if (mode == "relaxed") o.mode = TuneMode::relaxed;
        else if (mode != "strict") kw.fail("mode", "must be strict or relaxed, not '" + mode + "'");
        if (const auto trigger = kw.text("trigger")) {
          if (const auto named = triggerKindNamed(*trigger)) o.trigger = *named;
          else kw.fail("trigger", std::string("must be ") + kTriggerNames + ", not '" + *trigger + "'");
        }
        if (const auto s = kw.text("surrogate")) {
          if (*s == "settle") o.surrogate = SurrogateKind::settle;
          else if (*s != "dwell") kw.fail("surrogate", "must be dwell or settle, not '" + *s + "'");
        }
        o.model = modelFrom(kw);
        o.tolerance = kw.number("tol", o.tolerance);
        o.limits = limitsFrom(kw, arm);
        o.alpha = kw.number("alpha");
        if (const auto v = kw.vector("kp_range", 2)) o.bounds.kp_over_beta = Range{(*v)[0], (*v)[1]};
        if (const auto v = kw.vector("kd_range", 2)) o.bounds.kd = Range{(*v)[0], (*v)[1]};
        for (const auto& [name, range] : {std::pair{"period_range", &o.bounds.period}, {"ramp_range", &o.bounds.ramp},
                                          {"threshold_range", &o.bounds.threshold},
                                          {"min_dwell_range", &o.bounds.min_dwell}})
          if (const auto v = kw.vector(name, 2)) *range = Range{(*v)[0], (*v)[1]};
        o.stage2_evaluations = kw.count("evaluations", 1).value_or(o.stage2_evaluations);
        setTimeBudget(o, kw.number("time_budget", o.stage2_cpu_seconds));
        o.stage2_work = kw.number("work_budget", o.stage2_work);
        o.max_horizon = kw.number("max_horizon", o.max_horizon);
        py::object callback;
        o.progress = progressFrom(kw, callback, o.on_progress);
        o.on_note = notesTo(o.progress, o.on_progress);
        o.threads = threadsFrom(kw, o.on_note);
        o.global = !kw.flag("no_global", false);
        // Robust tuning (an uncertain arm): the plant sets, as `tune --plants --tuning-plants --plant-seed`.
        for (const auto& [name, count] : {std::pair{"plants", &o.robust.verification_plants},
                                          std::pair{"tuning_plants", &o.robust.tuning_plants}})
          if (const auto v = kw.count(name, 1)) {
            if (arm.uncertainty.empty())
              kw.fail(name, "needs an uncertain arm: an uncertainty: block in the arm file, or payload=, "
                            "stiffness_tolerance=, mass_tolerance=");
            *count = static_cast<int>(*v);
          }
        o.robust.plant_seed = static_cast<std::uint64_t>(kw.count("plant_seed", 0).value_or(1));
        o.robust.compare_nominal = !kw.flag("no_nominal", false);
        const std::vector<Scenario> scenarios = scenariosFrom(kw, arm);
        const long holdout = kw.count("holdout", 0).value_or(kDefaultHeldOutPairs);
        const auto seed = static_cast<std::uint64_t>(kw.count("seed", 0).value_or(1));
        o.adversarial.rounds = static_cast<int>(kw.count("rounds", 0).value_or(o.adversarial.rounds));
        o.adversarial.probe_pairs = static_cast<int>(kw.count("probe_pairs", 1).value_or(o.adversarial.probe_pairs));
        if (holdout > kMaxScenarios) kw.fail("holdout", "at most " + std::to_string(kMaxScenarios) + " held-out pairs");
        if (o.adversarial.rounds > 20) kw.fail("rounds", "at most 20 adversarial rounds");
        if (o.adversarial.probe_pairs > 100) kw.fail("probe_pairs", "at most 100 pairs per round");
        o.adversarial.seed = seed;
        o.held_out_seed = seed + 1;
        if (const auto dwell = kw.text("dwell")) {
          if (*dwell != "settle" && *dwell != "any") kw.fail("dwell", "must be settle or any, not '" + *dwell + "'");
          o.settle_dwell = *dwell == "settle";
        }
        kw.finish();
        kw.raise(o.problem());
        resolveBounds(o.bounds, arm.drives.stiffness, arm.drives.rotor_inertia);  // checks them now
        const std::vector<Scenario> held_out = heldOutScenarios(arm, static_cast<int>(holdout), seed);
        return runInterruptible([&](const std::atomic<bool>* cancel) {
          TuneOptions with_cancel = o;
          with_cancel.cancel = cancel;
          return tune(arm, scenarios, held_out, with_cancel);
        });
      },
      py::arg("arm"),
      "Gains that converge fastest on a scenario set (SPEC §5). Keywords as `ejtune tune`: stiffness, mode "
      "('strict'), scenarios=FILE, random, seed, q0, qd, holdout (100), rounds (2), probe_pairs (24), dwell, torque_limit, speed_limit, trigger, tol, model, "
      "alpha, surrogate, kp_range=(lo, hi), ..., evaluations, work_budget, time_budget, max_horizon, threads, no_global; "
      "with payload=, stiffness_tolerance= or mass_tolerance= robust tuning, and plants, tuning_plants, plant_seed, "
      "no_nominal. "
      "An infeasible strict problem is a result: feasible is False and reason says why.");
}

}  // namespace ejtune::python
