#include "analysis/stiffness.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "analysis/dop853_stepper.hpp"
#include "analysis/ode_jacobian.hpp"
#include "analysis/simulator.hpp"
#include "model/elastic_plant.hpp"
#include "model/text_format.hpp"

namespace ejtune {

namespace {

// Two significant digits: an estimate's precision.
std::string number(double value) { return formatNumber(value, 2); }

std::string modeKind(const StiffnessEstimate& e) {
  const double rate = std::abs(e.fastest);
  return e.damped() ? "a damped mode at " + number(rate) + " /s"
                    : "an elastic mode at " + number(rate / (2.0 * M_PI)) + " Hz";
}

}  // namespace

std::string StiffnessEstimate::cause() const {
  if (fastest_state < 0) return "no mode measured";
  if (fastest_state >= 4 * dof) return "the controller's own states: " + modeKind(*this);
  const std::string j = std::to_string(fastest_state % dof + 1);
  const bool motor = (fastest_state / dof) % 2 == 1;
  const std::string where = "joint " + j + (motor ? "'s motor" : "'s link") + ": " + modeKind(*this);
  const std::string k = "K_" + j + " = " + number(joint_stiffness) + " Nm/rad";
  const std::string b = "B_" + j + " = " + number(joint_rotor_inertia) + " kg m²";
  // A spring mode has ω² ≥ K/B on the motor side (the link's inertia only adds to it); a motor
  // mode well above that is the PD's own loop, K_P/β on B.
  const double omega2 = std::norm(fastest);
  if (!damped() && motor && omega2 > 4.0 * joint_stiffness / joint_rotor_inertia)
    return where + ", set by the PD's K_P/β on its rotor (" + b + ")";
  if (!damped())
    return where + ", set by its stiffness K_" + j + " against the inertia it moves (" + k + ", " + b +
           "); a light or short link beyond it makes it faster";
  if (motor) return where + ", set by the damping on its rotor (" + b + "): the PD's K_D, motor friction";
  return where + ", set by the damping on a light link: joint damping D_" + j + ", link friction";
}

double stabilityBound(Integrator integrator, bool damped) {
  if (integrator == Integrator::dop853)
    return Dop853Stepper::kStabilitySafety * Dop853Stepper::kImaginaryStabilityBound;
  return damped ? kRkf78RealBound : kRkf78ImaginaryBound;
}

StiffnessEstimate estimateStiffness(const OdeSystem& system, const OdeState& x, double t, double duration,
                                    Integrator integrator, const ElasticJointPlant& plant) {
  StiffnessEstimate estimate;
  estimate.dof = plant.dof();
  if (x.empty()) return estimate;
  OdeState f0(x.size());
  system(x, f0, t);
  Eigen::MatrixXd jacobian;
  odeJacobian(system, x, t, f0, jacobian);
  if (!jacobian.allFinite()) return estimate;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(jacobian, true);
  if (solver.info() != Eigen::Success) return estimate;
  const Eigen::VectorXcd& lambda = solver.eigenvalues();
  Eigen::Index fastest = 0;
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    if (std::abs(lambda[i]) > std::abs(lambda[fastest])) fastest = i;
    const bool oscillates = std::abs(lambda[i].imag()) > std::abs(lambda[i].real());
    const double rate = std::abs(lambda[i]) / stabilityBound(integrator, !oscillates);
    estimate.explicit_rate = std::max(estimate.explicit_rate, rate);
    if (oscillates) {
      estimate.oscillating_radius = std::max(estimate.oscillating_radius, std::abs(lambda[i]));
      estimate.oscillating_rate = std::max(estimate.oscillating_rate, rate);
    }
  }
  estimate.fastest = lambda[fastest];
  estimate.spectral_radius = std::abs(estimate.fastest);
  Eigen::Index state = 0;
  solver.eigenvectors().col(fastest).cwiseAbs().maxCoeff(&state);
  estimate.fastest_state = static_cast<int>(state);
  if (state < 4 * estimate.dof) {
    const int joint = static_cast<int>(state) % estimate.dof;
    estimate.joint_stiffness = plant.stiffness()[joint];
    estimate.joint_rotor_inertia = plant.drives().rotor_inertia[joint];
  }
  estimate.explicit_steps = duration * estimate.explicit_rate;
  return estimate;
}

StepperChoice chooseStepper(const OdeSystem& system, const OdeState& x, double t, const SimulationOptions& options,
                            const ElasticJointPlant& plant) {
  StepperChoice choice;
  choice.integrator = options.integrator;
  if (options.integrator == Integrator::rosenbrock4) return choice;
  const StiffnessEstimate estimate = estimateStiffness(system, x, t, options.duration, options.integrator, plant);
  if (!(estimate.explicit_rate > kStiffStepsPerSecond)) return choice;
  choice.stiff = estimate;
  // Only the damped modes are the implicit stepper's to step over; the oscillating ones it follows.
  const bool implicit_helps = estimate.damped() && !(estimate.oscillating_rate > kStiffStepsPerSecond);
  if (options.choose_stiff_integrator && implicit_helps) {
    choice.integrator = Integrator::rosenbrock4;
    return choice;
  }
  if (estimate.explicit_steps > static_cast<double>(options.max_steps))
    choice.refusal = std::string(integratorName(options.integrator)) + " would need about " +
                     number(estimate.explicit_steps) + " steps for this " + number(options.duration) +
                     "-s horizon, past the step budget of " + number(static_cast<double>(options.max_steps)) +
                     ": the run is stiff, " + estimate.cause() +
                     (implicit_helps ? " (rosenbrock4 steps over a damped mode: leave the integrator to ejtune)" : "");
  return choice;
}

}  // namespace ejtune
