// ejtune.check(arm, kp=, kd=, beta=, **options) (SPEC §4, §8 check).
#include "analysis/check.hpp"
#include "support.hpp"

namespace ejtune::python {

void bindCheck(py::module_& m) {
  py::class_<CheckResult>(m, "CheckResult", "the conditions (a)–(d), ρ_bound and, with qd, the static sequence")
      .def_property_readonly("all_hold", [](const CheckResult& r) { return r.conditions.all_hold; })
      .def_property_readonly("conditions",
                             [](const CheckResult& r) { return toPython(r.toJson()["conditions"]); })
      .def_readonly("alpha", &CheckResult::alpha)
      .def_readonly("alpha_lower", &CheckResult::alpha_lower)
      .def_readonly("alpha_upper", &CheckResult::alpha_upper)
      .def_readonly("alpha_source", &CheckResult::alpha_source)
      .def_property_readonly("gamma", [](const CheckResult& r) { return r.conditions.gamma; })
      .def_property_readonly("gamma_max", [](const CheckResult& r) { return r.conditions.gamma_max; })
      .def("to_dict", [](const CheckResult& r) { return toPython(r.toJson()); })
      .def("brief_report", &CheckResult::briefReport)
      .def("full_report", &CheckResult::fullReport)
      .def("__repr__", &CheckResult::briefReport);

  m.def(
      "check",
      [](const Arm& given, py::kwargs kwargs) {
        Keywords kw("ejtune.check", kwargs);
        const Arm arm = adjustedArm(given, kw);
        const int n = arm.dof();
        const GainSet set = gainSetFrom(kw, n, false);
        CheckOptions o;
        o.conditions.gamma = set.gamma;
        o.alpha = kw.number("alpha");
        o.q_desired = kw.vector("qd", n);
        if (kw.has("q0") && !o.q_desired) kw.fail("q0", "needs qd (it starts the static sequence)");
        o.q0 = kw.vector("q0", n);
        o.static_map.tolerance = kw.number("tol", o.static_map.tolerance);
        if (const auto it = kw.count("iterations", 1)) o.static_map.max_iterations = static_cast<int>(*it);
        o.conditions.reduction = kw.number("reduction", o.conditions.reduction);
        if (const auto s = kw.count("samples", 1)) o.global.samples = o.alpha_options.samples = *s;
        if (const auto s = kw.count("seed", 0)) o.global.seed = o.alpha_options.seed = static_cast<std::uint64_t>(*s);
        o.global_gain = !kw.flag("no_global", false);
        py::object callback;
        o.alpha_options.progress = progressFrom(kw, callback, o.alpha_options.on_progress);
        kw.finish();
        kw.raise(o.problem());
        // α stops at Ctrl-C; the global gain's search runs to its end (seconds).
        return runInterruptible([&](const std::atomic<bool>* cancel) {
          CheckOptions with_cancel = o;
          with_cancel.alpha_options.cancel = cancel;
          return runCheck(arm, set.gains, with_cancel);
        });
      },
      py::arg("arm"),
      "The sufficient conditions (SPEC §4). Keywords as `ejtune check`: kp, kd, beta (or gains=FILE), gamma, "
      "qd, q0, alpha, tol, iterations, reduction, samples, seed, no_global, progress, stiffness, payload, ...");
}

}  // namespace ejtune::python
