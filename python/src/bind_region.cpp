// ejtune.region(arm, x=, y=, out=, **) (SPEC §6, §8 region): the three regions of a parameter
// plane, with the report written into `out` when given.
#include <algorithm>
#include <filesystem>
#include <thread>

#include "model/json_text.hpp"
#include "model/output_file.hpp"
#include "reports/region_alpha.hpp"
#include "reports/region_cost.hpp"
#include "reports/region_horizon.hpp"
#include "reports/region_output.hpp"
#include "reports/region_report.hpp"
#include "support.hpp"

namespace ejtune::python {

void bindRegion(py::module_& m) {
  py::class_<RegionResult>(m, "RegionResult", "where the conditions hold, the static map contracts, runs converge")
      .def_property_readonly("theory_area", [](const RegionResult& r) { return r.theory.area; })
      .def_property_readonly("static_area", [](const RegionResult& r) { return r.static_map.area; })
      .def_property_readonly("simulated_area", [](const RegionResult& r) { return r.simulated.area; })
      .def_readonly("domain_area", &RegionResult::domain_area)
      .def_readonly("simulations", &RegionResult::simulations)
      .def("to_dict", [](const RegionResult& r) { return toPython(r.toJson()); })
      .def("full_report", &RegionResult::fullReport)
      .def("__repr__", &RegionResult::briefReport);

  m.def(
      "region",
      [](const Arm& given, py::kwargs kwargs) {
        Keywords kw("ejtune.region", kwargs);
        RegionBase base;
        base.arm = adjustedArm(given, kw);
        const int n = base.arm.dof();
        base.set = gainSetFrom(kw, n, true);
        const auto q0 = kw.vector("q0", n), qd = kw.vector("qd", n);
        if (!q0) kw.fail("q0", "is required");
        if (!qd) kw.fail("qd", "is required");
        base.q_initial = *q0;
        base.q_desired = *qd;
        base.simulation.tolerance = kw.number("tol", base.simulation.tolerance);
        base.simulation.max_seconds = 120.0;  // a stiff point ends as a stopped run, not a hang
        ActuatorLimits limits = base.arm.actuator_limits;
        if (const auto v = kw.vector("torque_limit", n)) limits.torque = *v;
        if (kw.flag("no_limits", false)) limits = ActuatorLimits{};
        base.simulation.torque_limit = limits.torque;
        base.simulation.speed_limit = limits.speed;
        base.simulation.spring_torque_limit = limits.spring_torque;
        base.simulation.sampling = base.arm.sampling;
        if (const auto model = kw.text("model")) {  // an unknown name was taken as "reduced" (issue 23)
          if (const auto named = driveModelNamed(*model)) base.model = *named;
          else kw.fail("model", "must be reduced or complete, not '" + *model + "'");
        }

        RegionOptions o;
        const auto x = kw.text("x"), y = kw.text("y");
        if (!x) kw.fail("x", "is required (NAME:LO:HI)");
        if (!y) kw.fail("y", "is required (NAME:LO:HI)");
        o.x = parseRegionAxis(*x, "x");
        o.y = parseRegionAxis(*y, "y");
        o.resolution = static_cast<int>(kw.count("resolution", 0).value_or(40));
        o.coarse = static_cast<int>(kw.count("coarse", 0).value_or(9));
        o.threads = static_cast<int>(
            kw.count("threads", 0).value_or(std::max(1u, std::thread::hardware_concurrency())));
        o.on_note = stderrLines();  // region= has no progress=: notes on stderr, as the command line says them
        kw.raise(o.problem());
        o.simulated = !kw.flag("no_simulation", false);
        o.max_steps = static_cast<long>(kw.count("max_steps", 1).value_or(o.max_steps));
        UpdateTrigger longest = base.set.trigger;
        for (const RegionAxis* a : {&o.x, &o.y})
          if (a->name == RegionAxisName::period) longest.period = std::max(longest.period, a->hi);
        base.simulation.duration = kw.number("duration", defaultRegionHorizon(longest));
        kw.raise(base.simulation.problem());
        const auto given_alpha = kw.number("alpha");
        if (given_alpha && !(*given_alpha > 0 && std::isfinite(*given_alpha)))
          kw.fail("alpha", "must be positive and finite");
        const auto out = kw.text("out");
        kw.finish();
        const ElasticJointPlant check_model(base.arm, base.model);  // the complete model needs a planar arm
        checkRegionCost(base, o);  // a stiff arm's region is refused before α and the first run

        return runInterruptible([&](const std::atomic<bool>* cancel) {
          const ConditionAlpha alpha = given_alpha ? givenAlpha(*given_alpha) : regionAlpha(base.arm, cancel);
          RegionOptions run = o;
          run.theory = [a = alpha.value](const RegionSetting& s) { return theoryVerdict(s, a); };
          run.static_map = [&base](const RegionSetting& s) { return staticVerdict(base, s); };
          run.cancel = cancel;
          RegionResult result = runRegion(base, run);
          if (out && !result.interrupted) {  // as `region --out`: the page, the figures, region.json
            std::filesystem::create_directories(*out);
            RegionReportContext context;
            context.base = &base;
            context.alpha = alpha.value;
            context.alpha_source = alpha.source;
            context.command = "ejtune.region(" + base.arm.source_file + ", x=" + *x + ", y=" + *y + ")";
            writeRegionReport(*out, result, context);
            nlohmann::json json = result.toJson();
            json["alpha"] = {{"value", alpha.value}, {"source", alpha.source}};
            json["duration"] = base.simulation.duration;
            writeFileAtomically(*out + "/region.json", jsonText(json) + "\n");
          }
          return result;
        });
      },
      py::arg("arm"),
      "Convergence regions over two parameters (SPEC §6). Keywords as `ejtune region`: x='NAME:LO:HI', "
      "y='NAME:LO:HI', kp, kd, beta (or gains=FILE), q0, qd, period, ..., duration, tol, torque_limit, model, "
      "alpha, resolution (40), coarse (9), threads, no_simulation, out=DIR.");
}

}  // namespace ejtune::python
