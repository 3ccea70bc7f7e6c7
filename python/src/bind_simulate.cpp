// ejtune.simulate(arm, kp=, kd=, beta=, q0=, qd=, period=3.0, duration=12.0, **) (SPEC §2, §8):
// the result with the time series as numpy arrays.
#include <filesystem>

#include "controller/iterative_controller.hpp"
#include "analysis/pd_controller.hpp"
#include "analysis/pd_gravity_controller.hpp"
#include "analysis/pid_controller.hpp"
#include "analysis/simulator.hpp"
#include "model/json_text.hpp"
#include "model/output_file.hpp"
#include "reports/simulation_report.hpp"
#include "support.hpp"

namespace ejtune::python {

namespace {

/// A run and what it ran towards.
struct SimulationRun {
  SimulationResult result;
  Eigen::VectorXd q_desired;
  int dof = 0;
};

std::vector<double> times(const SimulationRun& run) { return run.result.series.time; }

}  // namespace

void bindSimulate(py::module_& m) {
  py::class_<UpdateRecord>(m, "Update", "one end of iteration: the state just before the update")
      .def_readonly("time", &UpdateRecord::time)
      .def_readonly("q", &UpdateRecord::q)
      .def_readonly("theta", &UpdateRecord::theta)
      .def_readonly("u", &UpdateRecord::u)
      .def_readonly("theta_d", &UpdateRecord::theta_d)
      .def_readonly("error", &UpdateRecord::error)
      .def("__repr__", [](const UpdateRecord& u) {
        return "<ejtune.Update t=" + std::to_string(u.time) + " error=" + std::to_string(u.error) + ">";
      });

  py::class_<SimulationRun>(m, "SimulationResult", "a closed-loop run (SPEC §2)")
      .def_property_readonly(
          "t", [](const SimulationRun& r) { return py::array_t<double>(py::cast(times(r))); }, "times [s], shape (m,)")
      .def_property_readonly(
          "q", [](const SimulationRun& r) { return toMatrix(r.result.series.state, 0, r.dof); },
          "link positions [rad], shape (m, n)")
      .def_property_readonly(
          "theta", [](const SimulationRun& r) { return toMatrix(r.result.series.state, r.dof, r.dof); },
          "motor positions [rad], shape (m, n)")
      .def_property_readonly(
          "u", [](const SimulationRun& r) { return toMatrix(r.result.series.torque, 0, r.dof); },
          "applied torque [Nm], shape (m, n)")
      .def_property_readonly("updates", [](const SimulationRun& r) { return r.result.updates; })
      .def_property_readonly("update_count", [](const SimulationRun& r) { return r.result.updateCount(); },
                             "every update of the horizon, the fast-forwarded ones included")
      .def_property_readonly("converged", [](const SimulationRun& r) { return r.result.converged; })
      .def_property_readonly("convergence_time", [](const SimulationRun& r) { return r.result.convergence_time; })
      .def_property_readonly("diverged", [](const SimulationRun& r) { return r.result.diverged; })
      .def_property_readonly("final_time", [](const SimulationRun& r) { return r.result.final_time; })
      .def_property_readonly("final_q", [](const SimulationRun& r) { return r.result.final_q; })
      .def_property_readonly("final_theta", [](const SimulationRun& r) { return r.result.final_theta; })
      .def_property_readonly("final_error", [](const SimulationRun& r) { return r.result.final_error; })
      .def_property_readonly("peak_torque", [](const SimulationRun& r) { return r.result.peak_torque; })
      .def_property_readonly("stop_reason", [](const SimulationRun& r) { return r.result.stop_reason; })
      .def_property_readonly("integrator", [](const SimulationRun& r) { return r.result.integrator; },
                             "the stepper that ran: rkf78, dop853, or rosenbrock4 for a stiff run")
      .def("to_dict", [](const SimulationRun& r) { return toPython(r.result.toJson()); })
      .def("brief_report", [](const SimulationRun& r) { return r.result.briefReport(); })
      .def("full_report", [](const SimulationRun& r) { return r.result.fullReport(); })
      .def("__repr__", [](const SimulationRun& r) { return r.result.briefReport(); });

  m.def(
      "simulate",
      [](const Arm& given, py::kwargs kwargs) {
        Keywords kw("ejtune.simulate", kwargs);
        const Arm arm = adjustedArm(given, kw);
        const int n = arm.dof();
        const GainSet set = gainSetFrom(kw, n, true);
        const auto q0 = kw.vector("q0", n);
        if (!q0) kw.fail("q0", "is required");
        const auto qd = kw.vector("qd", n);
        if (!qd) kw.fail("qd", "is required");
        SimulationOptions o;
        o.trigger = set.trigger;
        o.duration = kw.number("duration", o.duration);
        o.tolerance = kw.number("tol", o.tolerance);
        o.relative_tolerance = kw.number("rtol", o.relative_tolerance);
        o.absolute_tolerance = kw.number("atol", o.absolute_tolerance);
        ActuatorLimits limits = arm.actuator_limits;
        if (const auto v = kw.vector("torque_limit", n)) limits.torque = *v;
        if (const auto v = kw.vector("speed_limit", n)) limits.speed = *v;
        if (const auto v = kw.vector("spring_torque_limit", n)) limits.spring_torque = *v;
        if (kw.flag("no_limits", false)) limits = ActuatorLimits{};
        o.torque_limit = limits.torque;
        o.speed_limit = limits.speed;
        o.spring_torque_limit = limits.spring_torque;
        o.sampling = arm.sampling;  // the arm's controller: block (SPEC §2); rate 0: continuous time
        if (const auto name = kw.text("integrator")) {
          const auto integrator = parseIntegrator(*name);
          if (!integrator) kw.fail("integrator", std::string("must be ") + kIntegratorNames + ", not '" + *name + "'");
          o.integrator = *integrator;
          o.choose_stiff_integrator = false;  // the user's choice, refused up front when it cannot answer
        }
        o.max_seconds = kw.number("max_seconds", 60.0);  // as the command line's
        if (const auto steps = kw.count("max_steps", 1)) o.max_steps = *steps;
        o.record_series = kw.flag("series", true);  // t, q, theta, u (False: a long run's memory)
        o.fast_forward = kw.flag("fast_forward", true);  // False: integrate a run at its fixed point to the end
        kw.raise(o.problem());
        const Eigen::VectorXd ki = kw.vector("ki", n).value_or(Eigen::VectorXd(0.5 * set.gains.kp / set.gains.beta));
        if ((ki.array() < 0).any()) kw.fail("ki", "K_I must be non-negative");
        DriveModel model = DriveModel::reduced;
        if (const auto name = kw.text("model")) {
          if (const auto named = driveModelNamed(*name)) model = *named;
          else kw.fail("model", "must be reduced or complete, not '" + *name + "'");
        }
        const std::string kind = kw.text("controller").value_or("iterative");
        const auto out = kw.text("out");
        kw.finish();
        const ElasticJointPlant plant(arm, model);
        std::unique_ptr<Controller> controller;
        if (kind == "iterative") controller = std::make_unique<IterativeController>(set.controller(*qd));
        else if (kind == "pd") controller = std::make_unique<PdController>(set.gains, *qd);
        else if (kind == "pd-gravity" || kind == "pd_gravity")
          controller = std::make_unique<PdGravityController>(set.gains, *qd, plant);
        else if (kind == "pid") controller = std::make_unique<PidController>(set.gains, ki, *qd);
        else kw.fail("controller", "must be iterative, pd, pd-gravity or pid, not '" + kind + "'");

        SimulationRun run;
        run.q_desired = *qd;
        run.dof = n;
        run.result = runInterruptible([&](const std::atomic<bool>* cancel) {
          SimulationOptions with_cancel = o;
          with_cancel.cancel = cancel;
          return simulate(plant, *controller, plant.restingState(*q0), *qd, with_cancel);
        });
        // A stiff run no stepper could finish within max_steps was refused: bad input, as on
        // the command line (analysis/stiffness.hpp).
        if (run.result.refused) throw InputError("max_steps", 0, "max_steps", run.result.stop_reason);
        if (out) {  // as `simulate --out`: the time series, the JSON and the figures
          std::filesystem::create_directories(*out);
          run.result.series.writeCsv(*out + "/timeseries.csv", *qd);
          writeFileAtomically(*out + "/summary.json", jsonText(run.result.toJson()) + "\n");
          writeSimulationReport(*out, run.result, plant, *qd, "ejtune.simulate " + arm.source_file);
        }
        return run;
      },
      py::arg("arm"),
      "One closed-loop run (SPEC §2). Keywords as `ejtune simulate`: kp, kd, beta (or gains=FILE), q0, qd, "
      "gamma, trigger, period (3.0), threshold, min_dwell, ramp, ramp_speed, duration (12.0), tol, controller, "
      "model, ki, rtol, atol, integrator, max_steps, max_seconds, torque_limit, speed_limit, "
      "spring_torque_limit, no_limits, stiffness, out; series=False keeps no time series (t, q, theta empty); "
      "fast_forward=False integrates a run that sits at its fixed point to its end (to_dict()['fast_forward'] says "
      "when it was not).");
}

}  // namespace ejtune::python
