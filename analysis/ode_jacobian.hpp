// ∂f/∂x (forward differences) and ∂f/∂t (central) of an ODE right-hand side: what the implicit stepper
// (rosenbrock4) solves with, what DOP853's step limit and the stiffness estimate take the spectral
// radius of. One evaluation per state (and two for t). The step for component j is
// h · max(1, |x_j|), h = √ε by default (ε the machine epsilon): the usual choice for forward
// differences, an error of order √ε relative to the largest entries. That is what a step-size
// estimate and a Rosenbrock method's W-matrix need: their accuracy does not rest on the
// Jacobian's (a W-method's order conditions hold for any matrix; its error estimate checks it).
#pragma once

#include <Eigen/Core>

#include "analysis/integrator.hpp"

namespace ejtune {

/// √ε for doubles.
inline constexpr double kRootEpsilon = 1.4901161193847656e-08;

/// ∂f/∂x at (t, x), given f0 = f(x, t). Writes into jacobian (m × m).
void odeJacobian(const OdeSystem& system, const OdeState& x, double t, const OdeState& f0,
                 Eigen::MatrixXd& jacobian, double relative_step = kRootEpsilon);

/// ∂f/∂t at (t, x), by central differences (two evaluations): zero for an autonomous right-hand side.
void odeTimeDerivative(const OdeSystem& system, const OdeState& x, double t, OdeState& dfdt);

}  // namespace ejtune
