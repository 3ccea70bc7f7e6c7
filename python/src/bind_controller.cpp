// ejtune.Controller(q_desired, arm=None, **keywords) (SPEC §10 "The controller on the robot"):
// the deployable IterativeController, sampled, for a Python control loop or to check one.
//   gains:      gains=FILE, or kp=, kd=, beta= with trigger=, period=, threshold=, min_dwell=,
//               ramp=, ramp_speed= (the command line's gain flags)
//   controller: arm= (its controller: block and joints.torque_limit), or controller={rate,
//               delay, velocity_filter, ...} (the arm file's block), or control_rate=, delay=,
//               velocity_filter= (the command line's flags; they override the block's entries);
//               torque_limit= overrides the arm's limit, no_limits=True drops it
// step(t, theta, q) -> the torque to command (numpy); updated, demanded, velocity, feed_forward,
// motor_reference; reset().
#include <cmath>

#include "controller/iterative_controller.hpp"
#include "model/expression.hpp"
#include "model/sampling_rules.hpp"
#include "support.hpp"

namespace ejtune::python {

namespace {

constexpr const char* kWhere = "ejtune.Controller";

/// How many joints q_desired has (before it is read as a vector of that many).
int jointCount(const py::handle& q_desired) {
  try {
    if (py::isinstance<py::str>(q_desired)) return static_cast<int>(evaluateList(q_desired.cast<std::string>()).size());
    if (py::isinstance<py::sequence>(q_desired) || py::isinstance<py::array>(q_desired))
      return static_cast<int>(q_desired.cast<std::vector<double>>().size());
    (void)q_desired.cast<double>();
    return 1;
  } catch (const std::invalid_argument& e) {
    throw InputError(kWhere, 0, "q_desired", e.what());
  } catch (const py::cast_error&) {
    throw InputError(kWhere, 0, "q_desired", "must be numbers, one per joint, not " + py::repr(q_desired).cast<std::string>());
  }
}

/// controller={rate: .., delay: .., velocity_filter: .., position_noise: .., quantization: ..}:
/// as an arm file's controller: block (SPEC §9); what it leaves out has the block's defaults.
Sampling samplingBlock(const py::handle& value) {
  if (!py::isinstance<py::dict>(value))
    throw InputError(kWhere, 0, "controller", "must be a mapping such as {'rate': 1000, 'delay': 1, 'velocity_filter': 0}");
  Sampling s;
  for (const auto& item : py::reinterpret_borrow<py::dict>(value)) {
    const std::string key = py::str(item.first).cast<std::string>();
    const std::string field = "controller." + key;
    double x = 0.0;
    try {
      x = item.second.cast<double>();
    } catch (const py::cast_error&) {
      throw InputError(kWhere, 0, field, "must be a number, not " + py::repr(item.second).cast<std::string>());
    }
    if (key == "rate") s.rate = x;
    else if (key == "delay") {
      if (x != std::floor(x) || x < 0 || x > kMaxDelay)
        throw InputError(kWhere, 0, field, "must be a whole number of samples in [0, " + std::to_string(kMaxDelay) + "]");
      s.delay = static_cast<int>(x);
    } else if (key == "velocity_filter") s.velocity_filter = x;
    else if (key == "position_noise") s.position_noise = x;
    else if (key == "quantization") s.quantization = x;
    else throw InputError(kWhere, 0, field, "is not a key of a controller block (rate, delay, velocity_filter, position_noise, quantization)");
  }
  if (!value.cast<py::dict>().contains("rate")) throw InputError(kWhere, 0, "controller.rate", "is required (Hz)");
  return s;
}

IterativeController makeController(const py::object& q_desired, const py::object& arm_object, const py::kwargs& given) {
  const Arm* arm = arm_object.is_none() ? nullptr : &arm_object.cast<const Arm&>();
  const int n = arm ? arm->dof() : jointCount(q_desired);
  if (n < 1) throw InputError(kWhere, 0, "q_desired", "needs one value per joint");
  // The keywords read as the other bindings read them; controller= is read here, by hand.
  py::dict all;
  for (const auto& item : given)
    if (py::str(item.first).cast<std::string>() != "controller") all[item.first] = item.second;
  all["q_desired"] = q_desired;
  Keywords kw(kWhere, py::reinterpret_borrow<py::kwargs>(all));
  const Eigen::VectorXd qd = *kw.vector("q_desired", n);
  const GainSet set = gainSetFrom(kw, n, true);

  // The rate: from the arm's block, replaced by controller=, replaced by control_rate=.
  Sampling s = arm ? arm->sampling : Sampling{};
  std::string rate_field = arm && s.sampled() ? "arm" : "";
  bool from_block = false;
  if (given.contains("controller") && !given["controller"].is_none()) {
    s = samplingBlock(given["controller"]);
    rate_field = "controller.rate";
    from_block = true;
  }
  if (const auto rate = kw.number("control_rate")) {
    s.rate = *rate;
    rate_field = "control_rate";
  }
  if (const auto delay = kw.count("delay", 0)) {
    if (*delay > kMaxDelay) kw.fail("delay", "must be a whole number of samples in [0, " + std::to_string(kMaxDelay) + "]");
    s.delay = static_cast<int>(*delay);
  }
  if (const auto f = kw.number("velocity_filter")) s.velocity_filter = *f;
  if (rate_field.empty())
    kw.fail("control_rate", std::string("is required: the controller samples (control_rate=HZ, controller={'rate': HZ}") +
                                (arm ? "; the arm has no controller: block)" : " or an arm with a controller: block)"));
  if (!(s.rate > 0.0) || !std::isfinite(s.rate)) kw.fail(rate_field, "must be a positive, finite rate in Hz");
  if (const auto problem = samplingProblem(s)) {  // named as the user gave it
    const std::string flat = problem->member == "rate" ? "control_rate" : problem->member;
    kw.fail(kw.has(flat) ? flat : from_block ? "controller." + problem->member : "arm", problem->message);
  }

  Eigen::VectorXd limit = arm ? arm->actuator_limits.torque : Eigen::VectorXd();
  if (const auto v = kw.vector("torque_limit", n)) {
    for (int j = 0; j < n; ++j)
      if (!((*v)[j] > 0.0)) kw.fail("torque_limit", "every torque limit must be positive");
    limit = *v;
  }
  if (kw.flag("no_limits", false)) limit = Eigen::VectorXd();
  kw.finish();

  IterativeController controller = set.controller(qd);
  controller.setSampled(set.trigger, s, limit);
  return controller;
}

/// A measurement of n finite numbers.
void checkMeasurement(const Eigen::VectorXd& x, int n, const char* name) {
  if (x.size() != n)
    throw InputError("ejtune.Controller.step", 0, name,
                     "needs " + std::to_string(n) + " values (one per joint), got " + std::to_string(x.size()));
  if (!x.allFinite()) throw InputError("ejtune.Controller.step", 0, name, "must be finite");
}

}  // namespace

void bindController(py::module_& m) {
  py::class_<IterativeController>(m, "Controller",
                                  "The deployable iterative controller (SPEC §10): the sampled law of "
                                  "docs/digital_controller.md, the same step() the simulator's digital mode runs.")
      .def(py::init([](const py::object& q_desired, const py::object& arm, const py::kwargs& kwargs) {
             return makeController(q_desired, arm, kwargs);
           }),
           py::arg("q_desired"), py::arg("arm") = py::none(),
           "Controller(q_desired, arm=None, **keywords). Gains: gains=FILE or kp, kd, beta, with trigger, period, "
           "threshold, min_dwell, ramp, ramp_speed. Sampling: the arm's controller: block, or controller={'rate': "
           "HZ, 'delay': N, 'velocity_filter': HZ}, or control_rate, delay, velocity_filter. torque_limit (default: "
           "the arm's), no_limits. Raises InputError naming the keyword.")
      .def(
          "step",
          [](IterativeController& c, double t, const Eigen::VectorXd& theta, const Eigen::VectorXd& q) {
            const int n = static_cast<int>(c.motorReference().size());
            if (!std::isfinite(t)) throw InputError("ejtune.Controller.step", 0, "t", "must be finite");
            checkMeasurement(theta, n, "theta");
            checkMeasurement(q, n, "q");
            return Eigen::VectorXd(c.step(t, theta, q));
          },
          py::arg("t"), py::arg("theta"), py::arg("q"),
          "One sample: the measured motor and link positions at time t [s] in, the torque to command out "
          "(saturated at the torque limit).")
      .def("reset", &IterativeController::reset, "the next step() is sample 0 of a new run (u = 0, theta_d = q_d)")
      .def_property_readonly("updated", &IterativeController::updated, "the last step() ended an iteration")
      .def_property_readonly("demanded", [](const IterativeController& c) { return Eigen::VectorXd(c.demanded()); },
                             "the last step()'s torque before saturation")
      .def_property_readonly("velocity", [](const IterativeController& c) { return Eigen::VectorXd(c.velocity()); },
                             "the last step()'s motor velocity estimate")
      .def_property_readonly("feed_forward", &IterativeController::feedForward, "u_{i-1}, the learned feed-forward")
      .def_property_readonly("motor_reference", &IterativeController::motorReference, "theta_{d,i-1}")
      .def_property_readonly("current_ramp", &IterativeController::currentRamp, "S_i, this iteration's ramp [s]")
      .def_property_readonly("dof", [](const IterativeController& c) { return c.motorReference().size(); })
      .def_property_readonly("rate", [](const IterativeController& c) { return c.sampling().rate; }, "[Hz]")
      .def_property_readonly("torque_limit", [](const IterativeController& c) { return Eigen::VectorXd(c.torqueLimit()); },
                             "empty: none")
      .def("__repr__", [](const IterativeController& c) {
        return "<ejtune.Controller " + std::to_string(c.motorReference().size()) + " joints, " +
               samplingText(c.sampling()) + ", trigger " + toString(c.trigger().kind) + ">";
      });
}

}  // namespace ejtune::python
