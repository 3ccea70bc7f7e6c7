#include "analysis/rosenbrock_stepper.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include <boost/numeric/odeint/stepper/rosenbrock4.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4_controller.hpp>

#include "analysis/ode_jacobian.hpp"

namespace ejtune {

namespace odeint = boost::numeric::odeint;
using UblasVector = boost::numeric::ublas::vector<double>;
using UblasMatrix = boost::numeric::ublas::matrix<double>;

using Controller = odeint::rosenbrock4_controller<odeint::rosenbrock4<double>>;

struct Rosenbrock4Stepper::Odeint {
  Odeint(double absolute_tolerance, double relative_tolerance) { controller.emplace(absolute_tolerance, relative_tolerance); }
  std::optional<Controller> controller;  // emplaced afresh at a restart (it cannot be assigned)
  UblasVector state, next;
  OdeState in, out;  // the evaluations' std::vector views
  Eigen::MatrixXd jacobian;
};

namespace {

// f(x, t) for Odeint: the uBLAS state through the OdeSystem's std::vector.
struct Derivative {
  const OdeSystem* system;
  OdeState* in;
  OdeState* out;
  void operator()(const UblasVector& x, UblasVector& dxdt, double t) const {
    std::copy(x.begin(), x.end(), in->begin());
    (*system)(*in, *out, t);
    std::copy(out->begin(), out->end(), dxdt.begin());
  }
};

// ∂f/∂x and ∂f/∂t for Odeint, by forward differences at (t, x).
struct Jacobian {
  const OdeSystem* system;
  OdeState* in;
  OdeState* out;
  Eigen::MatrixXd* jacobian;
  void operator()(const UblasVector& x, UblasMatrix& J, double t, UblasVector& dfdt) const {
    std::copy(x.begin(), x.end(), in->begin());
    (*system)(*in, *out, t);
    odeJacobian(*system, *in, t, *out, *jacobian);
    const std::size_t m = x.size();
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = 0; j < m; ++j) J(i, j) = (*jacobian)(static_cast<int>(i), static_cast<int>(j));
    OdeState time_derivative;
    odeTimeDerivative(*system, *in, t, time_derivative);
    std::copy(time_derivative.begin(), time_derivative.end(), dfdt.begin());
  }
};

}  // namespace

Rosenbrock4Stepper::Rosenbrock4Stepper(double absolute_tolerance, double relative_tolerance)
    : absolute_tolerance_(absolute_tolerance),
      relative_tolerance_(relative_tolerance),
      odeint_(std::make_unique<Odeint>(absolute_tolerance, relative_tolerance)) {}

Rosenbrock4Stepper::~Rosenbrock4Stepper() = default;

bool Rosenbrock4Stepper::tryStep(const OdeSystem& system, OdeState& x, double& t, double& dt) {
  Odeint& o = *odeint_;
  if (o.state.size() != x.size()) {
    o.state.resize(x.size());
    o.next.resize(x.size());
    o.in.assign(x.size(), 0.0);
    o.out.assign(x.size(), 0.0);
  }
  std::copy(x.begin(), x.end(), o.state.begin());
  const auto pair = std::make_pair(Derivative{&system, &o.in, &o.out}, Jacobian{&system, &o.in, &o.out, &o.jacobian});
  const double attempted = dt;
  if (o.controller->try_step(pair, o.state, t, o.next, dt) != odeint::success) {
    // A non-finite step is a blow-up the caller must see (AdaptiveStepper::tryStep): accept it.
    const bool finite = std::all_of(o.next.begin(), o.next.end(), [](double v) { return std::isfinite(v); });
    if (finite && std::isfinite(dt)) return false;
    t += attempted;
    dt = attempted;
  }
  std::copy(o.next.begin(), o.next.end(), x.begin());
  return true;
}

void Rosenbrock4Stepper::restart(const OdeSystem&, const OdeState&, double) {
  odeint_->controller.emplace(absolute_tolerance_, relative_tolerance_);
}

}  // namespace ejtune
