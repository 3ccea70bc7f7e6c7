#include "support.hpp"

#include <cmath>
#include <iostream>
#include <mutex>

#include "model/expression.hpp"
#include "model/uncertainty.hpp"

namespace ejtune::python {

py::object toPython(const nlohmann::json& json) {
  return py::module_::import("json").attr("loads")(json.dump());
}

py::array_t<double> toMatrix(const std::vector<Eigen::VectorXd>& rows, int first, int n) {
  py::array_t<double> out({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(n)});
  auto view = out.mutable_unchecked<2>();
  for (size_t i = 0; i < rows.size(); ++i)
    for (int j = 0; j < n; ++j) view(static_cast<py::ssize_t>(i), j) = rows[i][first + j];
  return out;
}

Keywords::Keywords(std::string where, const py::kwargs& kwargs) : where_(std::move(where)), kwargs_(kwargs) {}

bool Keywords::has(const std::string& name) const {
  return kwargs_.contains(name) && !kwargs_[py::str(name)].is_none();
}

py::handle Keywords::peek(const std::string& name) const {
  if (!has(name)) return py::handle();
  return kwargs_[py::str(name)];
}

py::handle Keywords::get(const std::string& name) {
  used_.insert(name);
  if (!has(name)) return py::handle();
  return kwargs_[py::str(name)];
}

void Keywords::fail(const std::string& name, const std::string& message) const {
  throw InputError(where_, 0, name, message);
}

void Keywords::raise(const std::optional<OptionProblem>& problem) const {
  if (!problem) return;
  std::string keyword = problem->flag;
  for (char& c : keyword)
    if (c == '-') c = '_';
  fail(keyword, problem->message);
}

std::optional<double> Keywords::number(const std::string& name) {
  const py::handle value = get(name);
  if (!value) return std::nullopt;
  if (py::isinstance<py::str>(value)) {
    try {
      return evaluateExpression(value.cast<std::string>());
    } catch (const std::invalid_argument& e) {
      fail(name, e.what());
    }
  }
  try {
    return value.cast<double>();
  } catch (const py::cast_error&) {
    fail(name, "must be a number, not " + py::repr(value).cast<std::string>());
  }
}

double Keywords::number(const std::string& name, double fallback) { return number(name).value_or(fallback); }

std::optional<long> Keywords::count(const std::string& name, long minimum) {
  const auto x = number(name);
  if (!x) return std::nullopt;
  if (!(*x >= static_cast<double>(minimum)) || *x != std::floor(*x) || *x > 1e15)
    fail(name, "must be a whole number ≥ " + std::to_string(minimum));
  return static_cast<long>(*x);
}

std::optional<Eigen::VectorXd> Keywords::vector(const std::string& name, int n) {
  const py::handle value = get(name);
  if (!value) return std::nullopt;
  std::vector<double> values;
  try {
    if (py::isinstance<py::str>(value)) values = evaluateList(value.cast<std::string>());
    else if (py::isinstance<py::sequence>(value) || py::isinstance<py::array>(value))
      values = value.cast<std::vector<double>>();
    else values = {value.cast<double>()};
  } catch (const std::invalid_argument& e) {
    fail(name, e.what());
  } catch (const py::cast_error&) {
    fail(name, "must be a number or " + std::to_string(n) + " numbers, not " + py::repr(value).cast<std::string>());
  }
  if (values.size() == 1) return Eigen::VectorXd::Constant(n, values[0]);
  if (static_cast<int>(values.size()) != n)
    fail(name, "needs " + std::to_string(n) + " values (one per joint) or one, got " + std::to_string(values.size()));
  for (double x : values)
    if (!std::isfinite(x)) fail(name, "must be finite");
  return Eigen::Map<const Eigen::VectorXd>(values.data(), n);
}

std::optional<std::string> Keywords::text(const std::string& name) {
  const py::handle value = get(name);
  if (!value) return std::nullopt;
  if (!py::isinstance<py::str>(value)) fail(name, "must be a string, not " + py::repr(value).cast<std::string>());
  return value.cast<std::string>();
}

bool Keywords::flag(const std::string& name, bool fallback) {
  const py::handle value = get(name);
  if (!value) return fallback;
  return py::bool_(value.cast<py::object>()).cast<bool>();
}

void Keywords::finish() const {
  for (const auto& item : kwargs_) {
    const std::string name = item.first.cast<std::string>();
    if (!used_.count(name)) fail(name, "is not a keyword of " + where_);
  }
}

Arm adjustedArm(const Arm& arm, Keywords& kw) {
  Arm out = arm;
  if (const auto K = kw.vector("stiffness", arm.dof())) {
    for (int i = 0; i < K->size(); ++i)
      if (!((*K)[i] > 0.0)) kw.fail("stiffness", "every stiffness must be positive");
      else if ((*K)[i] > kLargestStiffness) kw.fail("stiffness", kTooStiff);
    out = out.withStiffness(*K);
  }
  Uncertainty& u = out.uncertainty;
  if (kw.has("payload")) {
    PayloadUncertainty p = u.payload.value_or(PayloadUncertainty{});
    const auto range = kw.vector("payload", 2);  // LO, HI (one number: a known payload)
    p.mass_lower = (*range)[0];
    p.mass_upper = (*range)[1];
    if (const std::string problem = payloadMassProblem(p.mass_lower, p.mass_upper); !problem.empty())
      kw.fail("payload", problem);
    u.payload = p;
  }
  if (kw.has("payload_at")) {
    if (!u.payload) kw.fail("payload_at", "needs a payload (payload= or the arm file's uncertainty.payload)");
    const int want = out.kind == ArmKind::planar ? 2 : 3;
    u.payload->at = *kw.vector("payload_at", want);
  }
  for (const char* name : {"stiffness_tolerance", "mass_tolerance"})
    if (const auto r = kw.number(name)) {
      if (const std::string problem = toleranceProblem(*r); !problem.empty()) kw.fail(name, problem);
      (std::string(name) == "stiffness_tolerance" ? u.stiffness_tolerance : u.mass_tolerance) = *r;
    }
  return out;
}

GainSet gainSetFrom(Keywords& kw, int n, bool with_trigger) {
  GainSet set;
  const bool from_file = kw.has("gains");
  if (const auto file = kw.text("gains")) set = readGainSet(*file, n);
  if (const auto kp = kw.vector("kp", n)) set.gains.kp = *kp;
  else if (!from_file) kw.fail("kp", "is required (or gains=FILE)");
  if (const auto kd = kw.vector("kd", n)) set.gains.kd = *kd;
  else if (!from_file) kw.fail("kd", "is required (or gains=FILE)");
  if (const auto beta = kw.number("beta")) set.gains.beta = *beta;
  else if (!from_file) kw.fail("beta", "is required (or gains=FILE)");
  if (const auto gamma = kw.number("gamma")) set.gamma = *gamma;
  if (with_trigger) {
    if (const auto kind = kw.text("trigger")) {
      if (const auto named = triggerKindNamed(*kind)) set.trigger.kind = *named;
      else kw.fail("trigger", std::string("must be ") + kTriggerNames + ", not '" + *kind + "'");
    }
    set.trigger.period = kw.number("period", set.trigger.period);
    set.trigger.threshold = kw.number("threshold", set.trigger.threshold);
    set.trigger.min_dwell = kw.number("min_dwell", set.trigger.min_dwell);
    set.ramp = kw.number("ramp", set.ramp);
    if (const auto v = kw.vector("ramp_speed", n)) set.ramp_speed = *v;
  }
  kw.raise(set.problem());
  return set;
}

ProgressLine stderrLines() {
  return [](const std::string& line) {
    static std::mutex serial;
    std::lock_guard lock(serial);
    std::cerr << line << '\n';
  };
}

bool progressFrom(Keywords& kw, py::object& callback, ProgressLine& sink) {
  if (!kw.has("progress")) return kw.flag("progress", false);
  const py::object value = py::reinterpret_borrow<py::object>(kw.peek("progress"));
  if (!PyCallable_Check(value.ptr())) {  // True / False
    const bool on = kw.flag("progress", false);
    if (on) sink = stderrLines();
    return on;
  }
  kw.flag("progress", true);
  callback = value;
  const PyObject* fn = callback.ptr();
  sink = [fn](const std::string& line) {
    py::gil_scoped_acquire gil;
    try {
      py::handle(const_cast<PyObject*>(fn))(line);
    } catch (py::error_already_set& e) {
      e.discard_as_unraisable("ejtune progress callback");
    }
  };
  return true;
}

}  // namespace ejtune::python
