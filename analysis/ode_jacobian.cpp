#include "analysis/ode_jacobian.hpp"

#include <algorithm>
#include <cmath>

namespace ejtune {

namespace {

double differenceStep(double value, double relative_step) {
  return relative_step * std::max(1.0, std::abs(value));
}

}  // namespace

void odeJacobian(const OdeSystem& system, const OdeState& x, double t, const OdeState& f0,
                 Eigen::MatrixXd& jacobian, double relative_step) {
  const int m = static_cast<int>(x.size());
  jacobian.resize(m, m);
  OdeState shifted = x, f1(x.size());
  for (int j = 0; j < m; ++j) {
    shifted[j] = x[j] + differenceStep(x[j], relative_step);
    const double delta = shifted[j] - x[j];  // the step as represented
    system(shifted, f1, t);
    shifted[j] = x[j];
    for (int i = 0; i < m; ++i) jacobian(i, j) = (f1[i] - f0[i]) / delta;
  }
}

void odeTimeDerivative(const OdeSystem& system, const OdeState& x, double t, OdeState& dfdt) {
  // Central differences, step ∛ε·max(1, |t|): an error of order ε^(2/3). A stiff right-hand side
  // multiplies ∂f/∂t's error by its stiffness in a Rosenbrock stage (y' = λ(y − sin t) + cos t at
  // λ = −1e8 took 100 000 steps with a forward difference), so the forward one is not enough.
  const double step = 6.0554544523933395e-06 * std::max(1.0, std::abs(t));  // ∛ε
  const double later = t + step, earlier = t - step;
  const double span = later - earlier;  // the steps as represented
  OdeState before(x.size());
  dfdt.resize(x.size());
  system(x, dfdt, later);
  system(x, before, earlier);
  for (std::size_t i = 0; i < x.size(); ++i) dfdt[i] = (dfdt[i] - before[i]) / span;
}

}  // namespace ejtune
