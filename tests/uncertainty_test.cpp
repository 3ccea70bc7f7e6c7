// The uncertainty model (SPEC §5, §9 `uncertainty:`) and α over it (analysis/alpha_uncertain.hpp).
// Truths from outside the code under test: closed forms (a pendulum with a payload; the seed arm's
// gravity Hessian straight up with a tip mass), the potential written out from the geometry, the
// planar and the URDF description of the same arm, and brute force over q × parameter values
// written here, on plants built here with makePlanarArm (not with plantFor).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "analysis/alpha.hpp"
#include "model/arm_file.hpp"
#include "model/input_error.hpp"
#include "model/uncertain_plant.hpp"

namespace ejtune {
namespace {

constexpr double kG0 = 9.81;
const std::string kSource = EJTUNE_SOURCE_DIR;

// ---------------------------------------------------------------------------------------------
// Reading the block.

const char* const kPath = "somewhere/uncertain-arm.yaml";

// A valid two-link arm; the bad cases append an `uncertainty:` block from line 10 on.
const std::string kBase =
    "name: test-2r\n"                  // 1
    "kind: planar\n"                   // 2
    "gravity: 9.81\n"                  // 3
    "links:\n"                         // 4
    "  - {length: 1.0, mass: 10.0}\n"  // 5
    "  - {length: 0.8, mass: 7.5}\n"   // 6
    "joints:\n"                        // 7
    "  stiffness: [100, 200]\n"        // 8
    "  rotor_inertia: [1, 1]\n";       // 9

TEST(UncertaintyFile, ReadsTheBlockAndItsDefaults) {
  const Arm arm = parseArmYaml(kBase +
                                   "uncertainty:\n"
                                   "  payload: {mass: [0.5, 3], at: [0.7, -0.1]}\n"
                                   "  stiffness: 0.15\n"
                                   "  mass: 0.1\n",
                               kPath);
  ASSERT_TRUE(arm.uncertainty.payload);
  EXPECT_EQ(arm.uncertainty.payload->mass_lower, 0.5);
  EXPECT_EQ(arm.uncertainty.payload->mass_upper, 3.0);
  EXPECT_EQ(payloadPosition(arm), Eigen::Vector2d(0.7, -0.1));
  EXPECT_EQ(arm.uncertainty.stiffness_tolerance, 0.15);
  EXPECT_EQ(arm.uncertainty.mass_tolerance, 0.1);
  EXPECT_TRUE(arm.uncertainty.changesGravity());

  const Arm tip = parseArmYaml(kBase + "uncertainty:\n  payload: {mass: 2}\n", kPath);
  EXPECT_EQ(tip.uncertainty.payload->mass_lower, 2.0);
  EXPECT_EQ(tip.uncertainty.payload->mass_upper, 2.0);
  EXPECT_EQ(payloadPosition(tip), Eigen::Vector2d(0.8, 0.0));  // the last link's tip [l_N, 0]
  EXPECT_EQ(tip.uncertainty.stiffness_tolerance, 0.0);

  const Arm only_k = parseArmYaml(kBase + "uncertainty:\n  stiffness: 0.2\n", kPath);
  EXPECT_FALSE(only_k.uncertainty.changesGravity());
  EXPECT_FALSE(only_k.uncertainty.empty());
  EXPECT_TRUE(parseArmYaml(kBase, kPath).uncertainty.empty());

  const Arm urdf = loadArmFile(kSource + "/arms/seed-3r-urdf.yaml");
  EXPECT_EQ(payloadPosition(urdf), Eigen::Vector3d::Zero());  // the last link's origin
}

struct BadCase {
  std::string what, block;
  int line;
  std::string field;
};

TEST(UncertaintyFile, EveryBadInputRuleNamesFileLineAndField) {
  const std::vector<BadCase> cases = {
      {"unknown key", "uncertainty:\n  payloads: {mass: [0, 1]}\n", 11, "uncertainty.payloads"},
      {"unknown payload key", "uncertainty:\n  payload: {mass: [0, 1], where: [1, 0]}\n", 11,
       "uncertainty.payload.where"},
      {"repeated key", "uncertainty:\n  stiffness: 0.1\n  stiffness: 0.2\n", 12, "uncertainty.stiffness"},
      {"not a mapping", "uncertainty: [0.1]\n", 10, "uncertainty"},
      {"payload not a mapping", "uncertainty:\n  payload: [0, 3]\n", 11, "uncertainty.payload"},
      {"payload without mass", "uncertainty:\n  payload: {at: [1, 0]}\n", 11, "uncertainty.payload.mass"},
      {"lo above hi", "uncertainty:\n  payload: {mass: [3, 1]}\n", 11, "uncertainty.payload.mass"},
      {"negative mass", "uncertainty:\n  payload: {mass: [-1, 1]}\n", 11, "uncertainty.payload.mass"},
      {"mass triple", "uncertainty:\n  payload: {mass: [0, 1, 2]}\n", 11, "uncertainty.payload.mass"},
      {"NaN mass", "uncertainty:\n  payload:\n    mass: [0, .nan]\n", 12, "uncertainty.payload.mass[1]"},
      {"word for a mass", "uncertainty:\n  payload: {mass: heavy}\n", 11, "uncertainty.payload.mass"},
      {"at of three on a planar arm", "uncertainty:\n  payload: {mass: [0, 1], at: [1, 0, 0]}\n", 11,
       "uncertainty.payload.at"},
      {"infinite at", "uncertainty:\n  payload: {mass: [0, 1], at: [1, .inf]}\n", 11, "uncertainty.payload.at[1]"},
      {"stiffness tolerance 1", "uncertainty:\n  stiffness: 1\n", 11, "uncertainty.stiffness"},
      {"negative stiffness tolerance", "uncertainty:\n  stiffness: -0.1\n", 11, "uncertainty.stiffness"},
      {"mass tolerance above 1", "uncertainty:\n  mass: 1.5\n", 11, "uncertainty.mass"},
      {"NaN mass tolerance", "uncertainty:\n  mass: .nan\n", 11, "uncertainty.mass"},
      {"list for a tolerance", "uncertainty:\n  mass: [0.1, 0.1]\n", 11, "uncertainty.mass"},
  };
  for (const BadCase& c : cases) {
    try {
      parseArmYaml(kBase + c.block, kPath);
      ADD_FAILURE() << c.what << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), kPath) << c.what;
      EXPECT_EQ(e.line(), c.line) << c.what << ": " << e.what();
      EXPECT_EQ(e.field(), c.field) << c.what << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos) << e.what();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Plants.

// Heights written out from the planar geometry (SPEC §1): y of a point [a, b] on link k.
double pointHeight(const std::vector<PlanarLink>& links, const Eigen::VectorXd& q, int k, double a, double b) {
  double phi = 0.0, y = 0.0;
  for (int j = 0; j < k; ++j) {
    phi += q[j];
    y += links[j].length * std::sin(phi);
  }
  phi += q[k];
  return y + a * std::sin(phi) + b * std::cos(phi);
}

TEST(UncertainPlant, PotentialIsTheNominalOnePlusScaledMassesAndThePayload) {
  Arm arm = loadArmFile(kSource + "/tests/data/offaxis-3r.yaml");
  arm.uncertainty.payload = PayloadUncertainty{0.0, 3.0, Eigen::Vector2d(0.3, 0.05)};
  arm.uncertainty.mass_tolerance = 0.2;
  PlantParameters p = PlantParameters::nominal(3);
  p.payload_mass = 2.5;
  p.mass_scale << 0.8, 1.1, 1.2;
  const Arm plant = plantFor(arm, p);
  EXPECT_TRUE(plant.uncertainty.empty());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d q(angle(rng), angle(rng), angle(rng));
    double expected = arm.rigid->potential(q);
    for (int i = 0; i < 3; ++i)
      expected += kG0 * (p.mass_scale[i] - 1.0) * arm.links[i].mass *
                  pointHeight(arm.links, q, i, arm.links[i].com_along, arm.links[i].com_across);
    expected += kG0 * p.payload_mass * pointHeight(arm.links, q, 2, 0.3, 0.05);
    EXPECT_NEAR(plant.rigid->potential(q), expected, 1e-10 * std::abs(expected) + 1e-10);
  }
  // The nominal parameters give the nominal arm back.
  const Arm same = plantFor(arm, PlantParameters::nominal(3));
  const Eigen::Vector3d q(0.3, -1.2, 2.0);
  Eigen::VectorXd g1(3), g2(3);
  arm.rigid->gravity(q, g1);
  same.rigid->gravity(q, g2);
  EXPECT_LT((g1 - g2).norm(), 1e-12 * g1.norm());
}

TEST(UncertainPlant, CornersAndVertices) {
  Arm arm = loadArmFile(kSource + "/arms/seed-3r.yaml");
  arm.uncertainty.payload = PayloadUncertainty{1.0, 3.0, {}};
  arm.uncertainty.stiffness_tolerance = 0.15;
  arm.uncertainty.mass_tolerance = 0.1;
  const PlantParameters heavy = heaviestSoftestCorner(arm), light = lightestStiffestCorner(arm);
  EXPECT_EQ(heavy.payload_mass, 3.0);
  EXPECT_EQ(light.payload_mass, 1.0);
  EXPECT_DOUBLE_EQ(heavy.stiffness_scale.minCoeff(), 0.85);
  EXPECT_DOUBLE_EQ(light.stiffness_scale.maxCoeff(), 1.15);
  EXPECT_DOUBLE_EQ(heavy.mass_scale.minCoeff(), 1.1);
  EXPECT_DOUBLE_EQ(light.mass_scale.maxCoeff(), 0.9);
  EXPECT_LT((plantFor(arm, heavy).drives.stiffness - 0.85 * arm.drives.stiffness).norm(), 1e-9);
  EXPECT_LT((softestStiffness(arm) - 0.85 * arm.drives.stiffness).norm(), 1e-9);
  EXPECT_EQ(gravityParameterVertices(arm).size(), 16u);  // 2 payloads × 2^3 mass corners
  arm.uncertainty.mass_tolerance = 0.0;
  EXPECT_EQ(gravityParameterVertices(arm).size(), 2u);
  std::mt19937_64 rng(11);
  for (int i = 0; i < 50; ++i) {
    const PlantParameters p = samplePlant(arm, rng);
    EXPECT_GE(p.payload_mass, 1.0);
    EXPECT_LE(p.payload_mass, 3.0);
    EXPECT_GE(p.stiffness_scale.minCoeff(), 0.85);
    EXPECT_LE(p.stiffness_scale.maxCoeff(), 1.15);
  }
}

// The planar model and the URDF model of the seed arm are the same robot; with the same payload
// at the tip (planar [l_3, 0], URDF [1, 0, 0] in link 3's frame) and the same mass factors, g and
// M must still agree — which checks the 3-D merge (inertia tensor included) against the planar one.
TEST(UncertainPlant, PlanarAndUrdfPlantsAgree) {
  Arm planar = loadArmFile(kSource + "/arms/seed-3r.yaml");
  Arm urdf = loadArmFile(kSource + "/arms/seed-3r-urdf.yaml");
  planar.uncertainty.payload = PayloadUncertainty{0.0, 3.0, {}};
  urdf.uncertainty.payload = PayloadUncertainty{0.0, 3.0, Eigen::Vector3d(1.0, 0.0, 0.0)};
  PlantParameters p = PlantParameters::nominal(3);
  p.payload_mass = 3.0;
  p.mass_scale << 1.1, 0.9, 1.05;
  const Arm a = plantFor(planar, p), b = plantFor(urdf, p);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector3d q(angle(rng), angle(rng), angle(rng));
    Eigen::VectorXd ga(3), gb(3);
    Eigen::MatrixXd Ma(3, 3), Mb(3, 3);
    a.rigid->gravity(q, ga);
    b.rigid->gravity(q, gb);
    a.rigid->massMatrix(q, Ma);
    b.rigid->massMatrix(q, Mb);
    EXPECT_LT((ga - gb).norm(), 1e-9 * ga.norm()) << q.transpose();
    EXPECT_LT((Ma - Mb).norm(), 1e-9 * Ma.norm()) << q.transpose();
  }
}

// ---------------------------------------------------------------------------------------------
// α over the uncertainty.

AlphaOptions quickOptions() {
  AlphaOptions o;
  o.samples = 4000;
  o.max_seconds = 20.0;
  return o;
}

// One link of mass m, centre of mass at l_c, length l, payload m_p at the tip: g = g0 (m l_c +
// m_p l) cos q, so α = g0 (m l_c + m_p l), largest at the heaviest payload.
TEST(AlphaOverUncertainty, PendulumWithPayloadClosedForm) {
  PlanarLink link;
  link.length = 0.9;
  link.mass = 4.0;
  link.com_along = 0.35;
  link.com_across = 0.0;
  link.inertia = 0.2;
  Arm arm = makePlanarArm("pendulum", {link}, kG0, Eigen::VectorXd::Constant(1, 500.0), Eigen::VectorXd::Ones(1));
  arm.uncertainty.payload = PayloadUncertainty{0.5, 2.0, {}};
  const double expected = kG0 * (4.0 * 0.35 + 2.0 * 0.9);
  const AlphaResult r = computeAlpha(arm, quickOptions());
  ASSERT_TRUE(r.certified);
  EXPECT_LE(r.lower, expected * (1 + 1e-12));
  EXPECT_GE(r.upper, expected);
  EXPECT_LE(r.upper - r.lower, 1e-9 * expected);
  ASSERT_TRUE(r.worst_case);
  EXPECT_EQ(r.worst_case->payload_mass, 2.0);
  // Off the axis, [a, b]: g = g0 ((m l_c + m_p a) cos q − m_p b sin q), α = g0 hypot(m l_c + m_p a, m_p b).
  arm.uncertainty.payload->at = Eigen::Vector2d(0.5, 0.4);
  const double off = kG0 * std::hypot(4.0 * 0.35 + 2.0 * 0.5, 2.0 * 0.4);
  const AlphaResult r2 = computeAlpha(arm, quickOptions());
  EXPECT_LE(r2.lower, off * (1 + 1e-12));
  EXPECT_GE(r2.upper, off);
  EXPECT_LE(r2.upper - r2.lower, 1e-9 * off);
  // The nominal arm alone, when asked.
  AlphaOptions nominal = quickOptions();
  nominal.over_uncertainty = false;
  EXPECT_NEAR(computeAlpha(arm, nominal).lower, kG0 * 4.0 * 0.35, 1e-9);
}

// The seed arm (SPEC §1) with a tip payload m_p: on the torus α is attained straight up, where
// ∂g/∂q_km = −g0 Σ_{j≥max(k,m)} A_j with A_j = m_j l_j/2 + l_j (Σ_{i>j} m_i + m_p) (the payload
// rides beyond every joint, at distance l_3 from joint 3): α = λ_max of that matrix.
double seedStraightUp(double payload) {
  const double m[3] = {10.0, 7.5, 5.0}, l[3] = {1.0, 1.0, 1.0};
  double A[3];
  for (int j = 0; j < 3; ++j) {
    double distal = payload;
    for (int i = j + 1; i < 3; ++i) distal += m[i];
    A[j] = m[j] * l[j] / 2 + l[j] * distal;
  }
  Eigen::Matrix3d W;
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c) {
      double sum = 0.0;
      for (int j = std::max(k, c); j < 3; ++j) sum += A[j];
      W(k, c) = kG0 * sum;
    }
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(W).eigenvalues().maxCoeff();
}

TEST(AlphaOverUncertainty, SeedArmWithTipPayloadMatchesTheStraightUpClosedForm) {
  Arm arm = loadArmFile(kSource + "/arms/seed-3r.yaml");
  EXPECT_NEAR(seedStraightUp(0.0), 339.4365, 1e-4);  // SPEC §1: the closed form is the right one
  arm.uncertainty.payload = PayloadUncertainty{0.0, 3.0, {}};
  const double expected = seedStraightUp(3.0);
  const AlphaResult r = computeAlpha(arm, AlphaOptions{});
  ASSERT_TRUE(r.certified);
  EXPECT_LE(r.lower, expected * (1 + 1e-12));
  EXPECT_GE(r.upper, expected * (1 - 1e-12));
  EXPECT_LE(r.upper - r.lower, 1e-9 * expected) << r.fullReport();  // the issue asks 1 %
  EXPECT_EQ(r.worst_case->payload_mass, 3.0);
  EXPECT_EQ(r.stop_reason, "gap reached");
  // The same arm through the URDF model and the generic enclosure bound: the same α.
  Arm urdf = loadArmFile(kSource + "/arms/seed-3r-urdf.yaml");
  urdf.uncertainty.payload = PayloadUncertainty{0.0, 3.0, Eigen::Vector3d(1.0, 0.0, 0.0)};
  AlphaOptions o = quickOptions();
  o.relative_gap = 1e-6;
  const AlphaResult u = computeAlpha(urdf, o);
  ASSERT_TRUE(u.certified);
  EXPECT_LE(u.lower, expected * (1 + 1e-9));
  EXPECT_GE(u.upper, expected * (1 - 1e-12));
  EXPECT_LE(u.upper - u.lower, 0.01 * expected) << u.fullReport();
}

// Brute force over a grid of q × parameter values, on plants the test builds itself. The arm has
// joint limits and off-axis centres of mass, so the sup is not at a closed-form configuration and
// the vertices do not bind trivially; interior parameter values check the vertex property.
TEST(AlphaOverUncertainty, LimitsAndMassToleranceAgainstBruteForce) {
  Arm arm = loadArmFile(kSource + "/tests/data/2r-offaxis-limits.yaml");
  ASSERT_TRUE(arm.limits);
  arm.uncertainty.payload = PayloadUncertainty{0.0, 1.5, Eigen::Vector2d(0.2, 0.1)};
  arm.uncertainty.mass_tolerance = 0.25;
  const AlphaResult r = computeAlpha(arm, quickOptions());
  ASSERT_TRUE(r.certified) << r.fullReport();
  EXPECT_EQ(r.details["uncertainty"]["vertex_count"], 8);

  // A plant from parameter values, built from the links directly.
  const auto build = [&](double payload, double f0, double f1) {
    std::vector<PlanarLink> links = arm.links;
    links[0].mass *= f0;
    links[1].mass *= f1;
    PlanarLink& last = links[1];
    const double total = last.mass + payload;
    last.com_along = (last.mass * last.com_along + payload * 0.2) / total;
    last.com_across = (last.mass * last.com_across + payload * 0.1) / total;
    last.mass = total;  // (inertia does not enter g)
    const Eigen::VectorXd& m = arm.drives.rotor_mass;
    return PlanarArm(links, arm.gravity, std::vector<double>(m.data(), m.data() + m.size()));
  };
  const auto norm = [](const PlanarArm& model, const Eigen::Vector2d& q) {
    Eigen::MatrixXd H(2, 2);
    model.gravityJacobian(q, H);
    return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues().cwiseAbs().maxCoeff();
  };
  const Eigen::VectorXd lo = arm.limits->lower, hi = arm.limits->upper;
  const int grid = 61;
  double vertex_max = 0.0, interior_max = 0.0;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int corner = 0; corner < 8; ++corner) {
    const PlanarArm model = build(corner & 1 ? 1.5 : 0.0, corner & 2 ? 1.25 : 0.75, corner & 4 ? 1.25 : 0.75);
    const PlanarArm inside = build(1.5 * unit(rng), 0.75 + 0.5 * unit(rng), 0.75 + 0.5 * unit(rng));
    for (int a = 0; a < grid; ++a)
      for (int b = 0; b < grid; ++b) {
        const Eigen::Vector2d q(lo[0] + (hi[0] - lo[0]) * a / (grid - 1), lo[1] + (hi[1] - lo[1]) * b / (grid - 1));
        vertex_max = std::max(vertex_max, norm(model, q));
        interior_max = std::max(interior_max, norm(inside, q));
      }
  }
  EXPECT_GE(r.upper, vertex_max);
  EXPECT_GE(r.upper, interior_max);
  EXPECT_GE(r.lower, vertex_max * (1 - 1e-9));       // the grid is a subset of what was searched
  EXPECT_LE(r.lower, r.upper);
  EXPECT_LE(r.upper - r.lower, 1e-6 * r.lower) << r.fullReport();
  // The bracket contains the α of a sampled plant of the set, computed on its own.
  Arm sampled = arm;
  sampled.uncertainty = Uncertainty{};
  sampled.links = build(0.7, 1.1, 0.9).links();
  rebuildPlanarModel(sampled);
  EXPECT_LE(computeAlpha(sampled, quickOptions()).upper, r.upper);
}

}  // namespace
}  // namespace ejtune
