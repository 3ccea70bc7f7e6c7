// What every binding needs: keyword arguments read into options (named in errors), JSON to
// Python objects, Eigen rows to numpy, and long work run with the GIL released and Ctrl-C heard.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <future>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "analysis/gain_set.hpp"
#include "model/arm.hpp"
#include "model/input_error.hpp"
#include "model/option_problem.hpp"
#include "model/progress_line.hpp"

namespace ejtune::python {

namespace py = pybind11;

/// A Python object equal to the JSON (nlohmann's text through Python's json.loads: dict, list,
/// float, int, bool, None).
py::object toPython(const nlohmann::json& json);

/// Rows of equal length as a numpy array of shape (rows.size(), n).
py::array_t<double> toMatrix(const std::vector<Eigen::VectorXd>& rows, int first, int n);

/// The keyword arguments of one call (SPEC §10: the command line's flag names with _ for -).
/// Each reader marks its keyword used; finish() refuses what nobody read. A bad value is an
/// InputError whose where is the function ("ejtune.simulate") and whose field is the keyword.
class Keywords {
 public:
  Keywords(std::string where, const py::kwargs& kwargs);

  bool has(const std::string& name) const;
  std::optional<double> number(const std::string& name);
  double number(const std::string& name, double fallback);
  std::optional<long> count(const std::string& name, long minimum);
  /// A number (broadcast to n), a sequence of n numbers or a text such as "pi/4,0,pi/2".
  std::optional<Eigen::VectorXd> vector(const std::string& name, int n);
  std::optional<std::string> text(const std::string& name);
  bool flag(const std::string& name, bool fallback);
  /// Refuses the keywords no reader asked for.
  void finish() const;
  [[noreturn]] void fail(const std::string& name, const std::string& message) const;
  /// Throws the problem as an InputError naming its keyword (the flag with _ for -).
  void raise(const std::optional<OptionProblem>& problem) const;
  const std::string& where() const { return where_; }
  /// The raw value of a keyword (a null handle when absent or None), without marking it used.
  py::handle peek(const std::string& name) const;
  /// The same, marked used (a keyword whose value the caller converts itself).
  py::handle take(const std::string& name) { return get(name); }

 private:
  py::handle get(const std::string& name);
  std::string where_;
  py::dict kwargs_;
  std::set<std::string> used_;
};

/// The arm of a call with `stiffness`, `payload`, `payload_at`, `stiffness_tolerance`,
/// `mass_tolerance` put on top (the command line's --stiffness and uncertainty flags).
Arm adjustedArm(const Arm& arm, Keywords& kw);

/// kp, kd, beta (or gains=FILE), gamma and, with `with_trigger`, trigger, period, threshold,
/// min_dwell, ramp, ramp_speed: the command line's gain flags.
GainSet gainSetFrom(Keywords& kw, int n, bool with_trigger);

/// Each line on stderr, as the command line prints it (serialized across threads).
ProgressLine stderrLines();

/// progress=: absent or False, no lines; True, each line on stderr as the command line prints it;
/// a callable, each line to it instead (called with the GIL taken, from the threads doing the
/// work; `callback` holds it and must outlive the run). Sets `sink`; returns whether progress is on.
bool progressFrom(Keywords& kw, py::object& callback, ProgressLine& sink);

/// Where notes go (fewer threads than asked for, a clamp): the progress sink when progress is on,
/// else stderr, as the command line says them.
inline ProgressLine notesTo(bool progress, const ProgressLine& sink) { return progress ? sink : stderrLines(); }

/// Runs work(cancel) on another thread with the GIL released; every 50 ms the calling thread
/// takes the GIL and lets Python's signal handlers run. Ctrl-C (KeyboardInterrupt) sets cancel,
/// waits for the work to stop at its next check and raises KeyboardInterrupt.
template <class Work>
auto runInterruptible(Work&& work) -> decltype(work(static_cast<const std::atomic<bool>*>(nullptr))) {
  using Result = decltype(work(static_cast<const std::atomic<bool>*>(nullptr)));
  std::atomic<bool> cancel{false};
  bool interrupted = false;
  std::future<Result> done;
  {
    py::gil_scoped_release release;
    done = std::async(std::launch::async, [&] { return work(&cancel); });
    while (done.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {  // a handler raised (KeyboardInterrupt): it is pending now
        cancel = true;
        interrupted = true;
        break;
      }
    }
    done.wait();
  }
  if (interrupted) {
    try {
      done.get();  // what was finished is dropped: an interrupted call has no result
    } catch (...) {
    }
    throw py::error_already_set();
  }
  return done.get();
}

void bindArmAndAlpha(py::module_& m);
void bindCheck(py::module_& m);
void bindSimulate(py::module_& m);
void bindVerifyAndTune(py::module_& m);
void bindRegion(py::module_& m);
void bindController(py::module_& m);
void bindIdentify(py::module_& m);

}  // namespace ejtune::python
