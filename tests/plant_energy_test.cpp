// Energy of the elastic-joint plant (SPEC §1), reduced and complete model.
//
// Oracle: physics. The total energy is written here from first principles, not taken from the
// plant: link kinetic energy ½ q̇ᵀ M q̇ (M checked in model_inertia_test), rotor kinetic energy
// — ½ B θ̇² in the reduced model; ½ I_r ω² with the rotor's absolute spin rate
// ω_i = q̇_1 + … + q̇_{i−1} + n_i θ̇_i in the complete one (rotor i rides on link i−1) — the
// gravity potential and the springs ½ (q − θ)ᵀ K (q − θ). Then
//   free and undamped: E(t) = E(0)                               (to 1e-8 relative, 2 s),
//   with dissipation and a constant torque u:
//     E(t) + ∫ [q̇ᵀF_q q̇ + θ̇ᵀF_θ θ̇ + (q̇ − θ̇)ᵀD(q̇ − θ̇)] dt − uᵀ(θ(t) − θ(0)) = E(0),
// and E non-increasing when u = 0. The dissipated work is integrated alongside the state by a
// plain Odeint loop on ElasticJointPlant::derivatives with tight tolerances.
#include <gtest/gtest.h>

#include <boost/numeric/odeint.hpp>
#include <cmath>

#include "model/arm.hpp"
#include "tests/test_arms.hpp"
#include "model/elastic_plant.hpp"

namespace ejtune {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

Arm seedArm() { return test_arms::seed(); }

// Off-axis centres of mass, rotor masses and small reductions, so that the complete model's
// rotor coupling S = B/n is a large effect rather than a 1 % one.
Arm offAxisArm() { return test_arms::offAxis(Eigen::Vector3d(3.0, 4.0, 6.0)); }

struct Split {
  Eigen::VectorXd q, theta, qdot, thetadot;
};
Split split(const double* x, int n) {
  using Map = Eigen::Map<const Eigen::VectorXd>;
  return {Map(x, n), Map(x + n, n), Map(x + 2 * n, n), Map(x + 3 * n, n)};
}

// E from first principles (see the header comment).
double totalEnergy(const Arm& arm, DriveModel model, const double* x) {
  const int n = arm.dof();
  const Split s = split(x, n);
  Eigen::MatrixXd M(n, n);
  arm.rigid->massMatrix(s.q, M);
  double E = 0.5 * s.qdot.dot(M * s.qdot) + arm.rigid->potential(s.q);
  const Eigen::VectorXd deflection = s.q - s.theta;
  E += 0.5 * deflection.dot(arm.drives.stiffness.cwiseProduct(deflection));
  const auto& B = arm.drives.rotor_inertia;
  if (model == DriveModel::reduced) return E + 0.5 * s.thetadot.dot(B.cwiseProduct(s.thetadot));
  double carrier_rate = 0.0;  // q̇_1 + … + q̇_{i−1}: the spin rate of link i−1, which carries rotor i
  for (int i = 0; i < n; ++i) {
    const double ratio = arm.drives.reduction[i];
    const double spin_inertia = B[i] / (ratio * ratio);            // I_ri
    const double omega = carrier_rate + ratio * s.thetadot[i];     // absolute rotor rate
    E += 0.5 * spin_inertia * omega * omega;
    carrier_rate += s.qdot[i];
  }
  return E;
}

double dissipatedPower(const JointDrives& d, const double* x, int n) {
  const Split s = split(x, n);
  const Eigen::VectorXd relative = s.qdot - s.thetadot;
  return s.qdot.dot(d.link_friction.cwiseProduct(s.qdot)) +
         s.thetadot.dot(d.motor_friction.cwiseProduct(s.thetadot)) + relative.dot(d.damping.cwiseProduct(relative));
}

// Moving, deflected, away from every equilibrium: q, θ = q + δ, q̇, θ̇.
State initialState(int n) {
  State x(4 * n + 1, 0.0);
  const double q[] = {0.3, -0.5, 0.8}, delta[] = {0.01, -0.004, 0.006}, qdot[] = {0.6, -0.9, 1.2},
               thetadot[] = {-0.4, 0.7, 0.5};
  for (int i = 0; i < n; ++i) {
    x[i] = q[i];
    x[n + i] = q[i] + delta[i];
    x[2 * n + i] = qdot[i];
    x[3 * n + i] = thetadot[i];
  }
  return x;  // the last entry is the dissipated work W(0) = 0
}

struct EnergyHistory {
  double initial = 0.0;
  double worst_balance = 0.0;   ///< max |E + W − uᵀΔθ − E0| / |E0|
  double worst_increase = 0.0;  ///< max (E(t_k) − E(t_{k−1})) / |E0|
  double final_energy = 0.0;
};

// Integrates the plant with constant u over [0, T], the dissipated work W as an extra state.
EnergyHistory run(const Arm& arm, DriveModel model, const Eigen::VectorXd& u, double T) {
  const ElasticJointPlant plant(arm, model);
  const int n = arm.dof();
  auto rhs = [&](const State& x, State& dx, double) {
    plant.derivatives(x.data(), u.data(), dx.data());
    dx[4 * n] = dissipatedPower(arm.drives, x.data(), n);
  };
  State x = initialState(n);
  const Eigen::VectorXd theta0 = split(x.data(), n).theta;
  EnergyHistory h;
  h.initial = totalEnergy(arm, model, x.data());
  double previous = h.initial;
  odeint::integrate_adaptive(
      odeint::make_controlled(1e-13, 1e-13, odeint::runge_kutta_fehlberg78<State>()), rhs, x, 0.0, T, 1e-4,
      [&](const State& s, double) {
        const double E = totalEnergy(arm, model, s.data());
        const double input = u.dot(split(s.data(), n).theta - theta0);  // ∫ uᵀθ̇ dt for constant u
        h.worst_balance = std::max(h.worst_balance, std::abs(E + s[4 * n] - input - h.initial) / std::abs(h.initial));
        h.worst_increase = std::max(h.worst_increase, (E - previous) / std::abs(h.initial));
        previous = h.final_energy = E;
      });
  return h;
}

struct Case {
  const char* name;
  Arm arm;
  DriveModel model;
};
std::vector<Case> cases() {
  return {{"seed reduced", seedArm(), DriveModel::reduced},
          {"seed complete", seedArm(), DriveModel::complete},
          {"offaxis reduced", offAxisArm(), DriveModel::reduced},
          {"offaxis complete", offAxisArm(), DriveModel::complete}};
}

TEST(PlantEnergy, FreeUndampedRobotConservesEnergy) {
  for (const Case& c : cases()) {
    const EnergyHistory h = run(c.arm, c.model, Eigen::VectorXd::Zero(c.arm.dof()), 2.0);
    ASSERT_GT(std::abs(h.initial), 10.0) << c.name;  // a relative test needs a sizeable E(0)
    EXPECT_LE(h.worst_balance, 1e-8) << c.name;
  }
}

// The plant's own energy() must be the same physical quantity.
TEST(PlantEnergy, PlantEnergyAgreesWithFirstPrinciples) {
  for (const Case& c : cases()) {
    const ElasticJointPlant plant(c.arm, c.model);
    const State x = initialState(c.arm.dof());
    EXPECT_NEAR(plant.energy(x.data()), totalEnergy(c.arm, c.model, x.data()), 1e-12 * std::abs(plant.energy(x.data())))
        << c.name;
  }
}

// Each dissipation coefficient alone, then all with a constant torque: energy balance holds,
// and without input the energy never increases and does decrease.
TEST(PlantEnergy, DissipationRemovesExactlyItsPower) {
  const double d3[] = {8.0, 5.0, 3.0};
  for (const Case& c : cases()) {
    for (int which = 0; which < 3; ++which) {
      Arm arm = c.arm;
      Eigen::VectorXd& coefficient = which == 0   ? arm.drives.damping
                                     : which == 1 ? arm.drives.link_friction
                                                  : arm.drives.motor_friction;
      coefficient = Eigen::Map<const Eigen::Vector3d>(d3);
      const EnergyHistory h = run(arm, c.model, Eigen::VectorXd::Zero(3), 2.0);
      EXPECT_LE(h.worst_balance, 1e-8) << c.name << " coefficient " << which;
      EXPECT_LE(h.worst_increase, 1e-10) << c.name << " coefficient " << which;
      EXPECT_LT(h.final_energy, h.initial - 1e-3 * std::abs(h.initial)) << c.name << " coefficient " << which;
    }
  }
}

TEST(PlantEnergy, ConstantTorqueDoesWorkOnTheMotors) {
  for (const Case& c : cases()) {
    Arm arm = c.arm;
    arm.drives.damping = Eigen::Vector3d(2.0, 1.0, 0.5);
    arm.drives.link_friction = Eigen::Vector3d(1.0, 0.5, 0.2);
    arm.drives.motor_friction = Eigen::Vector3d(3.0, 2.0, 1.0);
    const EnergyHistory h = run(arm, c.model, Eigen::Vector3d(40.0, -25.0, 10.0), 2.0);
    EXPECT_LE(h.worst_balance, 1e-8) << c.name;
  }
}

}  // namespace
}  // namespace ejtune
