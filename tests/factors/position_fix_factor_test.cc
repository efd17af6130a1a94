// The position fix (lieslam/factors/position_fix_factor.h): its tangent
// Jacobian for both perturbations against central differences through the
// manifold's Plus, at states with rotation angles random, near zero and near
// pi, a lever arm of half a metre and a residual of tens of centimetres; its
// residual equal to the autodiff twin's and zero at the noise-free fix.
#include <random>

#include <gtest/gtest.h>

#include "lieslam/factors/position_fix_factor.h"
#include "testing/jacobian_check.h"
#include "testing/random_states.h"

namespace lieslam {
namespace {

using Group = ExtendedPoseBiasd;
using testing::AngleRegime;

Eigen::Vector3d RandomVector(std::mt19937& rng, double scale) {
  std::normal_distribution<double> normal(0.0, scale);
  return Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
}

template <Perturbation kSide>
void ExpectJacobianMatches() {
  const PerturbationManifold<Group, kSide> manifold;
  std::mt19937 rng(61);
  for (AngleRegime regime : testing::kAllRegimes) {
    for (int trial = 0; trial < 5; ++trial) {
      const Group x = testing::RandomElement<Group>(rng, regime, 3.0);
      const Eigen::Vector3d lever_arm = RandomVector(rng, 0.5);
      const Eigen::Vector3d fix = x.vector(epb::kPosition) +
                                  x.rotation() * lever_arm +
                                  RandomVector(rng, 0.3);
      // An order-one whitening (cond <= 100) keeps the check on the error's
      // own scale.
      const Eigen::Matrix3d sqrt_information =
          testing::RandomInformation<3>(rng).llt().matrixU();
      const PositionFixFactor<kSide> factor(fix, lever_arm, sqrt_information);
      double data[16];
      x.ToArray(data);
      EXPECT_TRUE(
          testing::TangentJacobiansMatchNumeric(factor, {data}, {&manifold}))
          << PerturbationName(kSide) << " " << testing::AngleRegimeName(regime);
      double residual[3];
      const double* parameters[] = {data};
      ASSERT_TRUE(factor.Evaluate(parameters, residual, nullptr));
      double twin[3];
      PositionFixResidual{fix, lever_arm, sqrt_information}(data, twin);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(residual[i], twin[i], 1e-12);
    }
  }
}

TEST(PositionFixFactor, JacobianMatchesCentralDifferences) {
  ExpectJacobianMatches<Perturbation::kRight>();
  ExpectJacobianMatches<Perturbation::kLeft>();
}

TEST(PositionFixFactor, ZeroAtTheNoiseFreeFix) {
  std::mt19937 rng(67);
  const Group x = testing::RandomElement<Group>(rng, AngleRegime::kRandom, 3.0);
  const Eigen::Vector3d lever_arm(0.1, -0.2, 0.3);
  const PositionFixFactor<Perturbation::kRight> factor(
      x.vector(epb::kPosition) + x.rotation() * lever_arm, lever_arm,
      Eigen::Matrix3d::Identity() * 50.0);
  double data[16];
  x.ToArray(data);
  double residual[3];
  const double* parameters[] = {data};
  ASSERT_TRUE(factor.Evaluate(parameters, residual, nullptr));
  EXPECT_LT(Eigen::Map<Eigen::Vector3d>(residual).norm(), 1e-12);
}

}  // namespace
}  // namespace lieslam
