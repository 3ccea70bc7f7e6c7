// The pieces the certified α bound rests on (analysis/alpha_structure, alpha_planar,
// alpha_certified, PlanarArm::gravityJacobianEnclosure): each checked against a test-side
// computation (dense Eigen solves, the body-by-body Hessian, finite differences).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "analysis/alpha.hpp"
#include "analysis/alpha_certified.hpp"
#include "analysis/alpha_objective.hpp"
#include "analysis/alpha_planar.hpp"
#include "analysis/alpha_structure.hpp"
#include "model/arm_file.hpp"
#include "tests/alpha_reference.hpp"

namespace ejtune {
namespace {

Arm loadData(const std::string& name) { return loadArmFile(std::string(EJTUNE_SOURCE_DIR) + "/" + name); }

struct Box {
  Eigen::VectorXd lower, upper;
};

Box randomBox(int n, std::mt19937& rng, double width) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Box b{Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (int i = 0; i < n; ++i) {
    b.lower[i] = -8.0 + 16.0 * unit(rng);  // beyond one period too
    b.upper[i] = b.lower[i] + width * (0.1 + unit(rng));
  }
  return b;
}

Eigen::VectorXd pointIn(const Box& b, std::mt19937& rng, bool corner) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd q(b.lower.size());
  for (int i = 0; i < q.size(); ++i) {
    const double t = corner ? std::round(unit(rng)) : unit(rng);
    q[i] = b.lower[i] + t * (b.upper[i] - b.lower[i]);
  }
  return q;
}

// ∂g/∂q = −Σ_j s_j u_j u_jᵀ with u_j = ones in entries 0..j: the structure matrix, checked
// against the test's body-by-body Hessian.
TEST(AlphaStructure, PlanarHessianIsMinusStructureMatrix) {
  std::mt19937 rng(3);
  for (int n = 1; n <= 7; ++n) {
    const Arm arm = test::randomArm(n, rng, false);
    const PlanarArm& planar = *arm.planar();
    const Eigen::VectorXd q = Eigen::VectorXd::Random(n) * 3.0;
    VecN s(n);
    double phi = 0.0;
    for (int j = 0; j < n; ++j) {
      phi += q[j];
      s[j] = planar.gravitySineMoments()[j] * std::sin(phi) + planar.gravityCosineMoments()[j] * std::cos(phi);
    }
    const Eigen::MatrixXd H = test::handHessian(arm, q);
    EXPECT_LE((H + Eigen::MatrixXd(structureMatrix(s))).cwiseAbs().maxCoeff(), 1e-12 * H.norm());
  }
}

TEST(AlphaStructure, LargestEigenvalueAndPivotTestMatchDenseSolver) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 1 + trial % kMaxDof;
    VecN s(n);
    for (int j = 0; j < n; ++j) s[j] = 300.0 * unit(rng) * (trial % 3 == 0 ? 1.0 : std::abs(unit(rng)));
    if (trial % 7 == 0) s.tail(n / 2).setZero();  // repeated eigenvalues
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> dense(Eigen::MatrixXd(structureMatrix(s)), Eigen::EigenvaluesOnly);
    const double lambda = dense.eigenvalues().maxCoeff();
    const double scale = dense.eigenvalues().cwiseAbs().maxCoeff() + 1e-300;
    EXPECT_NEAR(structureLargestEigenvalue(s), lambda, 1e-11 * scale) << "n = " << n;
    EXPECT_TRUE(structureBelow(s, lambda + 1e-9 * scale));
    EXPECT_FALSE(structureBelow(s, lambda - 1e-9 * scale));
    const double bound = certifiedStructureBound(s);
    EXPECT_GE(bound, lambda);
    EXPECT_LE(bound, lambda + 1e-10 * scale);
  }
}

TEST(AlphaObjective, ValueMatchesDenseNormAndGradientMatchesFiniteDifferences) {
  std::mt19937 rng(17);
  for (int n = 1; n <= 6; ++n) {
    const Arm arm = test::randomArm(n, rng, false);
    const AlphaObjective f(*arm.rigid);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = Eigen::VectorXd::Random(n) * 3.0;
      const double reference = test::handNorm(arm, q);
      EXPECT_NEAR(f.value(q), reference, 1e-12 * reference);
      EXPECT_NEAR(gravityJacobianNorm(*arm.rigid, q), reference, 1e-12 * reference);
      Eigen::VectorXd gradient(n);
      EXPECT_NEAR(f.valueAndGradient(q, gradient), reference, 1e-12 * reference);
      for (int l = 0; l < n; ++l) {
        const double h = 1e-6;
        Eigen::VectorXd a = q, b = q;
        a[l] += h, b[l] -= h;
        const double fd = (test::handNorm(arm, a) - test::handNorm(arm, b)) / (2 * h);
        EXPECT_NEAR(gradient[l], fd, 1e-5 * reference) << "n = " << n << ", l = " << l;
      }
    }
  }
}

TEST(AlphaObjective, MayExceedNeverHidesALargerValue) {
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> unit(0.5, 1.5);
  for (int n = 1; n <= 6; ++n) {
    const Arm arm = test::randomArm(n, rng, false);
    const AlphaObjective f(*arm.rigid);
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::VectorXd q = Eigen::VectorXd::Random(n) * 3.0;
      const double reference = test::handNorm(arm, q);
      const double t = reference * (trial % 2 ? unit(rng) : 1.0 + 1e-9 * (trial % 4 == 1 ? 1 : -1));
      if (!f.mayExceed(q, t)) {
        EXPECT_LT(reference, t * (1 + 1e-12)) << "n = " << n;
      }
      if (t < reference * (1 - 1e-9)) {
        EXPECT_TRUE(f.mayExceed(q, t));
      }
    }
  }
}

TEST(PlanarEnclosure, ContainsTheHessianOnRandomBoxes) {
  std::mt19937 rng(23);
  for (int n = 1; n <= 6; ++n) {
    const Arm arm = test::randomArm(n, rng, false);
    for (double width : {1e-6, 1e-2, 0.5, 3.0, 8.0}) {
      const Box box = randomBox(n, rng, width);
      Eigen::MatrixXd center(n, n), radius(n, n);
      ASSERT_TRUE(arm.rigid->gravityJacobianEnclosure(box.lower, box.upper, center, radius));
      EXPECT_TRUE((radius.array() >= 0).all());
      for (int k = 0; k < 200; ++k) {
        const Eigen::MatrixXd H = test::handHessian(arm, pointIn(box, rng, k % 4 == 0));
        EXPECT_TRUE(((H - center).cwiseAbs().array() <= radius.array()).all()) << "n = " << n << ", width " << width;
      }
      if (width < 1e-3) {
        EXPECT_LE(radius.maxCoeff(), 1e-4 * center.cwiseAbs().maxCoeff() + 1e-9);
      }
    }
  }
}

TEST(PlanarEnclosure, TermBoundsAreTightForSmallBoxes) {
  std::mt19937 rng(29);
  const Arm arm = test::randomArm(4, rng, false);
  const PlanarArm& planar = *arm.planar();
  const Box box = randomBox(4, rng, 1e-3);
  VecN s_lower(4), s_upper(4);
  planar.gravityTermBounds(box.lower, box.upper, s_lower, s_upper);
  VecN seen_lower = VecN::Constant(4, 1e300), seen_upper = VecN::Constant(4, -1e300);
  for (int k = 0; k < 4000; ++k) {
    const Eigen::VectorXd q = pointIn(box, rng, k % 2 == 0);
    double phi = 0.0;
    for (int j = 0; j < 4; ++j) {
      phi += q[j];
      const double s = planar.gravitySineMoments()[j] * std::sin(phi) + planar.gravityCosineMoments()[j] * std::cos(phi);
      seen_lower[j] = std::min(seen_lower[j], s);
      seen_upper[j] = std::max(seen_upper[j], s);
    }
  }
  for (int j = 0; j < 4; ++j) {
    EXPECT_LE(s_lower[j], seen_lower[j]);
    EXPECT_GE(s_upper[j], seen_upper[j]);
    // The φ_j ranges are exact interval sums, so the s ranges are close to what the box reaches.
    EXPECT_LE(seen_lower[j] - s_lower[j], 1e-3 * (s_upper[j] - s_lower[j]) + 1e-12);
  }
}

// Per-box bounds (planar structure with its second-order corner bound, and the enclosure one)
// hold on random boxes of every size, and the planar one tightens like w² on small boxes.
TEST(AlphaBoxBounds, HoldOnRandomBoxesAndTighten) {
  std::mt19937 rng(31);
  for (int n = 2; n <= 6; ++n) {
    const Arm arm = test::randomArm(n, rng, false);
    AlphaDomain domain;
    domain.lower = Eigen::VectorXd::Constant(n, -M_PI);
    domain.upper = Eigen::VectorXd::Constant(n, M_PI);
    const auto planar = makePlanarBoxBound(*arm.planar());
    const auto enclosure = makeEnclosureBoxBound(*arm.rigid, domain);
    ASSERT_TRUE(enclosure);
    for (double width : {1e-4, 1e-2, 0.1, 0.4, 2.0}) {
      const Box box = randomBox(n, rng, width);
      VecN candidate(n);
      const double b_planar = planar->bound(box.lower, box.upper, candidate);
      EXPECT_TRUE(((candidate.array() >= box.lower.array()) && (candidate.array() <= box.upper.array())).all());
      const double b_enclosure = enclosure->bound(box.lower, box.upper, candidate);
      double seen = 0.0;
      for (int k = 0; k < 500; ++k) seen = std::max(seen, test::handNorm(arm, pointIn(box, rng, k % 3 == 0)));
      EXPECT_GE(b_planar, seen) << "n = " << n << ", width " << width;
      EXPECT_GE(b_enclosure, seen) << "n = " << n << ", width " << width;
      if (width <= 1e-2) {
        const double center = test::handNorm(arm, 0.5 * (box.lower + box.upper));
        const double w = (box.upper - box.lower).sum();
        // First order in w for the enclosure, second order (plus the first-order rise of f
        // itself across the box) for the planar bound.
        EXPECT_LE(b_planar - center, 2.0 * seen - 2.0 * center + 10.0 * center * w * w + 1e-9 * center);
        EXPECT_LE(b_enclosure - center, 100.0 * center * w);
      }
    }
  }
}

// On a box of width w the planar bound exceeds the box's maximum by O(w²) (its corner bound),
// where the interval bound alone would exceed it by O(w). On tiny boxes f is linear up to
// O(w²), so its maximum there is the largest corner value.
TEST(AlphaBoxBounds, PlanarBoundIsSecondOrderOnSmallBoxes) {
  std::mt19937 rng(37);
  for (int n = 2; n <= 6; ++n) {
    const Arm arm = test::randomArm(n, rng, false);
    const auto planar = makePlanarBoxBound(*arm.planar());
    for (int trial = 0; trial < 10; ++trial) {
      Box box = randomBox(n, rng, 1.0);
      box.upper = box.lower + Eigen::VectorXd::Constant(n, 1e-4);
      double corners = 0.0;
      for (unsigned c = 0; c < (1u << n); ++c) {
        Eigen::VectorXd q = box.lower;
        for (int i = 0; i < n; ++i)
          if ((c >> i) & 1u) q[i] = box.upper[i];
        corners = std::max(corners, test::handNorm(arm, q));
      }
      VecN candidate(n);
      const double bound = planar->bound(box.lower, box.upper, candidate);
      EXPECT_GE(bound, corners);
      EXPECT_LE(bound, corners * (1 + 1e-6)) << "n = " << n;  // first order would be ~1e-4·n
    }
  }
}

// A model without an enclosure (here: a planar arm seen only through RigidBodyModel).
class OpaqueModel final : public RigidBodyModel {
 public:
  explicit OpaqueModel(std::shared_ptr<const RigidBodyModel> inner) : inner_(std::move(inner)) {}
  int dof() const override { return inner_->dof(); }
  double potential(const ConstVecRef& q) const override { return inner_->potential(q); }
  void gravity(const ConstVecRef& q, VecRef g) const override { inner_->gravity(q, g); }
  void gravityJacobian(const ConstVecRef& q, MatRef G) const override { inner_->gravityJacobian(q, G); }
  void massMatrix(const ConstVecRef& q, MatRef M) const override { inner_->massMatrix(q, M); }
  void coriolis(const ConstVecRef& q, const ConstVecRef& v, VecRef c) const override { inner_->coriolis(q, v, c); }

 private:
  std::shared_ptr<const RigidBodyModel> inner_;
};

TEST(AlphaGeneric, ModelWithoutEnclosureGivesNoCertifiedUpperBound) {
  Arm arm = loadData("arms/seed-3r.yaml");
  const double alpha = test::straightUpAlpha(arm);
  arm.rigid = std::make_shared<OpaqueModel>(arm.rigid);
  arm.kind = ArmKind::urdf;
  arm.links.clear();
  ASSERT_EQ(arm.planar(), nullptr);
  AlphaOptions o;
  o.samples = 2000;
  const AlphaResult r = computeAlpha(arm, o);
  EXPECT_FALSE(r.certified);
  EXPECT_EQ(r.upper, std::numeric_limits<double>::infinity());
  EXPECT_NE(r.stop_reason.find("no enclosure"), std::string::npos);
  EXPECT_TRUE(r.toJson()["upper"].is_null());
  EXPECT_NE(r.briefReport().find("no certified upper bound"), std::string::npos);
  // Sampling and optimization still work, with finite-difference gradients.
  EXPECT_NEAR(r.lower, alpha, 1e-9 * alpha);
  const AlphaObjective f(*arm.rigid);
  Eigen::VectorXd gradient(3);
  const Eigen::Vector3d q(0.3, -1.1, 2.0);
  f.valueAndGradient(q, gradient);
  const Arm seed = loadData("arms/seed-3r.yaml");
  const AlphaObjective planar(*seed.rigid);
  Eigen::VectorXd exact(3);
  planar.valueAndGradient(q, exact);
  EXPECT_LE((gradient - exact).norm(), 1e-6 * exact.norm());
}

}  // namespace
}  // namespace ejtune
