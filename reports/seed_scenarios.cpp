#include "reports/seed_scenarios.hpp"

#include <numbers>

namespace ejtune {
namespace {

Eigen::VectorXd vec3(double a, double b, double c) { return (Eigen::VectorXd(3) << a, b, c).finished(); }

}  // namespace

std::vector<SeedScenario> seedScenarios() {
  const double pi = std::numbers::pi;
  const Eigen::VectorXd q0 = vec3(-pi / 2, 0, 0);
  const Eigen::VectorXd target = vec3(pi / 4, 0, pi / 2);
  const Eigen::VectorXd high = vec3(14210, 29800, 13500), medium = vec3(2100, 4500, 1500), low = vec3(1500, 1000, 500);
  std::vector<SeedScenario> s;
  s.push_back({"high", high, vec3(600, 500, 400), vec3(200, 200, 200), 0.47, 35, q0, target, 12.0,
               "converged in about 4 iterations", "Figures 5-7"});
  s.push_back({"medium", medium, vec3(200, 200, 200), vec3(150, 150, 150), 0.3, 5, q0, target, 30.0,
               "converged, ~7 updates, (a),(b) violated", "Figures 8-10, 14-16"});
  s.push_back({"medium-zero", medium, vec3(200, 200, 200), vec3(150, 150, 150), 0.3, 5, q0, vec3(0, 0, 0), 30.0,
               "converged, ~5 updates", "Figures 11-13"});
  s.push_back({"low", low, vec3(7.5, 5, 0.75), vec3(2000, 1000, 800), 1.0 / 400, 2, q0, target, 30.0,
               "near q_d, residual oscillation ~0.03 rad", "Figures 17-19"});
  s.push_back({"low-kd200", low, vec3(7.5, 5, 0.75), vec3(200, 200, 200), 1.0 / 400, 2, q0, target, 30.0,
               "no convergence, oscillating theta", "Figures 20-22"});
  return s;
}

Arm seedArm(const Eigen::VectorXd& stiffness) {
  auto link = [](double mass) {
    PlanarLink l;
    l.length = 1.0;
    l.mass = mass;
    l.com_along = 0.5;
    l.com_across = 0.0;
    l.inertia = mass * 1.0 / 12.0;  // uniform rod: m l²/12
    return l;
  };
  return makePlanarArm("seed-3r", {link(10.0), link(7.5), link(5.0)}, 9.81, stiffness, Eigen::VectorXd::Ones(3));
}

}  // namespace ejtune
