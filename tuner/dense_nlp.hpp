// A smooth nonlinear program with dense derivatives, as stage 1 hands it to Ipopt:
//   min f(x)  subject to  x_l ≤ x ≤ x_u,  g_l ≤ g(x) ≤ g_u.
// Ipopt itself lives in a plug-in (tuner/ipopt/ipopt_plugin.cpp, loaded on first use through
// model/plugin.hpp), so that this interface holds no Ipopt type: `simulate`, `alpha`, `check`
// and `region` do not load Ipopt, MUMPS, LAPACK and libgfortran at start-up (~4 ms of a 14-ms
// simulate process, issue 2). Only virtual calls and standard types cross the boundary.
#pragma once

#include <string>
#include <vector>

namespace ejtune {

/// The bound to give where there is none: Ipopt treats |value| ≥ 1e19 as infinite.
inline constexpr double kNlpInfinity = 2e19;

/// Ipopt calls these from inside the plug-in: an implementation must not throw (model/plugin.hpp);
/// it reports a failed evaluation by returning false or writing NaN.
class DenseNlp {
 public:
  virtual ~DenseNlp() = default;
  virtual int variables() const = 0;
  virtual int constraints() const = 0;
  virtual void bounds(double* x_lower, double* x_upper, double* g_lower, double* g_upper) const = 0;
  virtual void start(double* x) const = 0;
  /// f(x); false when it cannot be evaluated there (Ipopt then shortens the step).
  virtual bool objective(const double* x, double& value) = 0;
  virtual bool gradient(const double* x, double* grad) = 0;
  virtual void constraintValues(const double* x, double* g) = 0;
  /// ∂g/∂x, row-major constraints() × variables().
  virtual void jacobian(const double* x, double* values) = 0;
  /// Asked after every iteration: false stops Ipopt there (Ctrl-C), its best point so far kept.
  virtual bool keepGoing() { return true; }
};

struct IpoptSettings {
  int max_iterations = 50;
  double tolerance = 1e-6;
  double acceptable_tolerance = 1e-4;
  double max_cpu_seconds = 10.0;
};

struct IpoptOutcome {
  bool initialized = false;   ///< Ipopt accepted the options
  std::string status;         ///< its return status, in words
  std::vector<double> x;      ///< the final point (empty if Ipopt never reached one)
  double value = 0.0;         ///< f there
};

/// Solves `nlp` with Ipopt (interior point, limited-memory Hessian), loading the plug-in on the
/// first call. Throws std::runtime_error naming the places it looked if the plug-in is missing.
IpoptOutcome solveWithIpopt(DenseNlp& nlp, const IpoptSettings& settings);

/// The plug-in's entry point `ejtune_ipopt_solve` and its interface version (checked on loading).
inline constexpr int kIpoptPluginVersion = 2;  // 2: DenseNlp::keepGoing
using IpoptPluginSolve = void (*)(DenseNlp&, const IpoptSettings&, IpoptOutcome&);

}  // namespace ejtune
