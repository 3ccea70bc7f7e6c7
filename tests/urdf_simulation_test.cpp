// Simulating URDF arms: the seed arm as a URDF runs the seed's "high" scenario exactly as the
// planar model does, and the free elastic iiwa conserves energy (SPEC §1: with every dissipation
// coefficient zero the free robot conserves it) under a plain Odeint integration of the plant.
#include <gtest/gtest.h>

#include <boost/numeric/odeint.hpp>
#include <iostream>

#include "controller/iterative_controller.hpp"
#include "analysis/simulator.hpp"
#include "model/arm_file.hpp"
#include "model/elastic_plant.hpp"

namespace ejtune {
namespace {

const std::string kArms = std::string(EJTUNE_SOURCE_DIR) + "/arms/";

SimulationResult runHigh(const Arm& arm) {
  // SPEC §7 "high": q0 = (−π/2, 0, 0) at rest, K_P = (600, 500, 400), K_D = 200, β = 0.47, T = 3 s.
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  const Eigen::Vector3d q0(-M_PI / 2, 0, 0), qd(M_PI / 4, 0, M_PI / 2);
  IterativeController controller({Eigen::Vector3d(600, 500, 400), Eigen::Vector3d::Constant(200), 0.47}, qd);
  SimulationOptions options;
  options.duration = 12.0;
  options.trigger.period = 3.0;
  return simulate(plant, controller, plant.restingState(q0), qd, options);
}

TEST(UrdfSimulation, SeedArmAsUrdfRunsTheHighScenarioLikeThePlanarModel) {
  const SimulationResult planar = runHigh(loadArmFile(kArms + "seed-3r.yaml"));
  const SimulationResult urdf = runHigh(loadArmFile(kArms + "seed-3r-urdf.yaml"));
  ASSERT_FALSE(urdf.diverged);
  ASSERT_EQ(urdf.updates.size(), planar.updates.size());
  for (size_t i = 0; i < urdf.updates.size(); ++i) {
    EXPECT_DOUBLE_EQ(urdf.updates[i].time, planar.updates[i].time);
    EXPECT_LT((urdf.updates[i].q - planar.updates[i].q).norm(), 1e-8);
    EXPECT_LT((urdf.updates[i].u - planar.updates[i].u).norm(), 1e-6);
  }
  EXPECT_LT((urdf.final_q - planar.final_q).norm(), 1e-8);
  EXPECT_LT((urdf.final_theta - planar.final_theta).norm(), 1e-8);
  EXPECT_EQ(urdf.converged, planar.converged);
  // Both peaks are sampled along two separate adaptive integrations (rtol 1e-9): they agree to
  // that tolerance relative to their size (about 2000 Nm), with a factor 10 to spare.
  EXPECT_LT((urdf.peak_torque - planar.peak_torque).norm(), 1e-8 * planar.peak_torque.norm());
}

TEST(UrdfSimulation, FreeElasticIiwaConservesEnergyOverOneSecond) {
  const Arm arm = loadArmFile(kArms + "iiwa7.yaml");
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  const int n = plant.dof();
  Eigen::VectorXd q0(7), qd0(7);
  q0 << 0.3, 0.8, -0.4, -1.2, 0.5, 0.9, -0.2;
  qd0 << 0.5, -0.3, 0.8, 0.4, -1.0, 1.5, 2.0;
  Eigen::VectorXd x0 = plant.restingState(q0);
  x0.segment(n, n).array() += 0.01;  // extra deflection: the springs start loaded
  x0.segment(2 * n, n) = qd0;

  const Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
  using State = std::vector<double>;
  auto rhs = [&](const State& x, State& dx, double) { plant.derivatives(x.data(), u.data(), dx.data()); };
  State x(x0.data(), x0.data() + x0.size());
  const double e0 = plant.energy(x.data());
  double worst = 0.0;
  long steps = 0;
  namespace odeint = boost::numeric::odeint;
  odeint::integrate_adaptive(
      odeint::make_controlled<odeint::runge_kutta_fehlberg78<State>>(1e-12, 1e-12), rhs, x, 0.0, 1.0, 1e-5,
      [&](const State& s, double) {
        worst = std::max(worst, std::abs(plant.energy(s.data()) - e0));
        ++steps;
      });
  // The motion is real: the arm has moved and exchanged energy between its parts.
  const Eigen::Map<const Eigen::VectorXd> q1(x.data(), n);
  EXPECT_GT((q1 - q0).norm(), 0.1);
  const double kinetic0 = arm.rigid->kineticEnergy(q0, qd0);
  EXPECT_GT(kinetic0, 0.5);
  // A 1e-12-tolerance integration keeps E to well within 1e-10 of its size.
  EXPECT_LT(worst, 1e-10 * (kinetic0 + std::abs(e0))) << "E0 = " << e0 << ", steps = " << steps;
  std::cout << "energy drift " << worst << " J of E0 = " << e0 << " J over " << steps << " steps\n";
}

}  // namespace
}  // namespace ejtune
