// The absolute and relative pose fixes (lieslam/factors/pose_fix_factor.h):
// their tangent Jacobians for both perturbations against central differences
// through the manifold's Plus, at states with rotation angles random, near
// zero and near pi and residuals of about 0.2 in every component; residuals
// equal to the autodiff twins'; the residual of Z = T Exp(n) is -S n (the
// noise enters on the right, as documented).
#include <random>

#include <gtest/gtest.h>

#include "lieslam/factors/pose_fix_factor.h"
#include "testing/jacobian_check.h"
#include "testing/random_states.h"

namespace lieslam {
namespace {

using Group = ExtendedPoseBiasd;
using testing::AngleRegime;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

Vector6 RandomTangent(std::mt19937& rng, double scale) {
  std::normal_distribution<double> normal(0.0, scale);
  Vector6 v;
  for (int i = 0; i < 6; ++i) v(i) = normal(rng);
  return v;
}

template <Perturbation kSide>
void ExpectJacobiansMatch() {
  const PerturbationManifold<Group, kSide> manifold;
  std::mt19937 rng(71);
  for (AngleRegime regime : testing::kAllRegimes) {
    for (int trial = 0; trial < 5; ++trial) {
      const Group x_i = testing::RandomElement<Group>(rng, regime, 3.0);
      const Group x_j = testing::RandomElement<Group>(rng, regime, 3.0);
      // Order-one whitening (cond <= 100): the check measures the Jacobians
      // on the error's own scale.
      const Matrix6 s = testing::RandomInformation<6>(rng).llt().matrixU();
      const SE3d pose = PosePartOf(x_i) * SE3d::Exp(RandomTangent(rng, 0.2));
      const SE3d relative = PosePartOf(x_i).Inverse() * PosePartOf(x_j) *
                            SE3d::Exp(RandomTangent(rng, 0.2));
      double di[16], dj[16];
      x_i.ToArray(di);
      x_j.ToArray(dj);
      const PoseFixFactor<kSide> absolute(pose, s);
      EXPECT_TRUE(
          testing::TangentJacobiansMatchNumeric(absolute, {di}, {&manifold}))
          << "absolute " << PerturbationName(kSide) << " "
          << testing::AngleRegimeName(regime);
      const RelativePoseFixFactor<kSide> between(relative, s);
      EXPECT_TRUE(testing::TangentJacobiansMatchNumeric(
          between, {di, dj}, {&manifold, &manifold}))
          << "relative " << PerturbationName(kSide) << " "
          << testing::AngleRegimeName(regime);

      double residual[6], twin[6];
      const double* one[] = {di};
      ASSERT_TRUE(absolute.Evaluate(one, residual, nullptr));
      PoseFixResidual{pose, s}(di, twin);
      for (int k = 0; k < 6; ++k) EXPECT_NEAR(residual[k], twin[k], 1e-12);
      const double* two[] = {di, dj};
      ASSERT_TRUE(between.Evaluate(two, residual, nullptr));
      RelativePoseFixResidual{relative, s}(di, dj, twin);
      for (int k = 0; k < 6; ++k) EXPECT_NEAR(residual[k], twin[k], 1e-12);
    }
  }
}

TEST(PoseFixFactor, JacobiansMatchCentralDifferences) {
  ExpectJacobiansMatch<Perturbation::kRight>();
  ExpectJacobiansMatch<Perturbation::kLeft>();
}

TEST(PoseFixFactor, NoiseEntersOnTheRight) {
  std::mt19937 rng(73);
  const Group x = testing::RandomElement<Group>(rng, AngleRegime::kRandom, 3.0);
  const Vector6 n = RandomTangent(rng, 0.1);
  const Matrix6 s = Matrix6::Identity() * 3.0;
  const PoseFixFactor<Perturbation::kLeft> factor(
      PosePartOf(x) * SE3d::Exp(n), s);
  double data[16], residual[6];
  x.ToArray(data);
  const double* parameters[] = {data};
  ASSERT_TRUE(factor.Evaluate(parameters, residual, nullptr));
  EXPECT_LT((Eigen::Map<Vector6>(residual) + s * n).norm(), 1e-12);
}

}  // namespace
}  // namespace lieslam
