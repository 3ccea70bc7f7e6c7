#include "analysis/integrator.hpp"

#include <boost/numeric/odeint.hpp>

#include "analysis/dop853_stepper.hpp"
#include "analysis/rosenbrock_stepper.hpp"

namespace ejtune {

namespace {

namespace odeint = boost::numeric::odeint;

// Odeint copies the system it is given on every call: hand it a pointer, not the std::function.
struct SystemRef {
  const OdeSystem* system;
  void operator()(const OdeState& x, OdeState& dxdt, double t) const { (*system)(x, dxdt, t); }
};

class Rkf78Stepper final : public AdaptiveStepper {
 public:
  Rkf78Stepper(double absolute_tolerance, double relative_tolerance)
      : stepper_(odeint::make_controlled(absolute_tolerance, relative_tolerance,
                                         odeint::runge_kutta_fehlberg78<OdeState>())) {}

  bool tryStep(const OdeSystem& system, OdeState& x, double& t, double& dt) override {
    return stepper_.try_step(SystemRef{&system}, x, t, dt) == odeint::success;
  }

 private:
  odeint::result_of::make_controlled<odeint::runge_kutta_fehlberg78<OdeState>>::type stepper_;
};

}  // namespace

const char* integratorName(Integrator integrator) {
  switch (integrator) {
    case Integrator::rkf78: return "rkf78";
    case Integrator::dop853: return "dop853";
    case Integrator::rosenbrock4: return "rosenbrock4";
  }
  return "?";
}

std::optional<Integrator> parseIntegrator(const std::string& name) {
  for (Integrator integrator : {Integrator::rkf78, Integrator::dop853, Integrator::rosenbrock4})
    if (name == integratorName(integrator)) return integrator;
  return std::nullopt;
}

std::unique_ptr<AdaptiveStepper> makeStepper(Integrator integrator, double absolute_tolerance,
                                             double relative_tolerance) {
  if (integrator == Integrator::rosenbrock4)
    return std::make_unique<Rosenbrock4Stepper>(absolute_tolerance, relative_tolerance);
  if (integrator == Integrator::dop853)
    return std::make_unique<Dop853Stepper>(absolute_tolerance, relative_tolerance);
  return std::make_unique<Rkf78Stepper>(absolute_tolerance, relative_tolerance);
}

}  // namespace ejtune
