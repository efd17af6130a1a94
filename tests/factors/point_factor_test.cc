// SE2PointFactor and SE3PointFactor (with a sensor offset), both
// perturbations: tangent Jacobians against central differences through Plus
// and ceres::GradientChecker, at non-zero residuals and poses at random
// angles, near zero and near pi; whitening; the autodiff twins.
#include <ceres/autodiff_cost_function.h>
#include <gtest/gtest.h>

#include <random>

#include "factors/se2_point_factor.h"
#include "factors/se3_point_factor.h"
#include "testing/gradient_check.h"
#include "testing/jacobian_check.h"
#include "testing/random_states.h"

namespace lieslam {
namespace {

using testing::AngleRegime;
using testing::RandomElement;

template <class G>
Eigen::VectorXd Ambient(const G& x) {
  Eigen::VectorXd v(G::kNumParameters);
  x.ToArray(v.data());
  return v;
}

template <int N>
Eigen::Matrix<double, N, 1> RandomVector(std::mt19937& rng, double scale) {
  std::normal_distribution<double> normal(0.0, scale);
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = normal(rng);
  return v;
}

// Residuals of both twins agree to rounding, and so do the tangent pose
// Jacobians and the point Jacobians (1e-10 relative to max(1, |J|)).
template <class Manifold, int kRes, int kPoint>
void ExpectSameResidualAndJacobians(const ceres::CostFunction& analytic,
                                    const ceres::CostFunction& autodiff,
                                    const std::vector<double*>& parameters) {
  using PoseAmbient = RowMajorMatrix<double, kRes, Manifold::kAmbient>;
  using PointJacobian = RowMajorMatrix<double, kRes, kPoint>;
  PoseAmbient pose_a, pose_b;
  PointJacobian point_a, point_b;
  double* a_ptrs[] = {pose_a.data(), point_a.data()};
  double* b_ptrs[] = {pose_b.data(), point_b.data()};
  Eigen::Matrix<double, kRes, 1> r_a, r_b;
  ASSERT_TRUE(analytic.Evaluate(parameters.data(), r_a.data(), a_ptrs));
  ASSERT_TRUE(autodiff.Evaluate(parameters.data(), r_b.data(), b_ptrs));
  EXPECT_LT((r_a - r_b).cwiseAbs().maxCoeff(),
            1e-10 * std::max(1.0, r_a.norm()));
  const typename Manifold::GroupType pose{
      typename Manifold::ConstView(parameters[0])};
  const auto plus = Manifold::PlusJacobianAt(pose);
  const Eigen::MatrixXd tangent_a = pose_a * plus;
  const Eigen::MatrixXd tangent_b = pose_b * plus;
  EXPECT_LT((tangent_a - tangent_b).cwiseAbs().maxCoeff(),
            1e-10 * std::max(1.0, tangent_a.cwiseAbs().maxCoeff()));
  EXPECT_LT((point_a - point_b).cwiseAbs().maxCoeff(),
            1e-10 * std::max(1.0, point_a.cwiseAbs().maxCoeff()));
}

template <class M>
class SE2PointFactorTest : public ::testing::Test {};
using SE2Manifolds =
    ::testing::Types<LeftPerturbation<SE2d>, RightPerturbation<SE2d>>;
TYPED_TEST_SUITE(SE2PointFactorTest, SE2Manifolds);

TYPED_TEST(SE2PointFactorTest, JacobiansWhiteningAndTwin) {
  using M = TypeParam;
  std::mt19937 rng(41);
  const M manifold;
  for (AngleRegime regime : testing::kAllRegimes) {
    SCOPED_TRACE(testing::AngleRegimeName(regime));
    const SE2d pose = RandomElement<SE2d>(rng, regime, 3.0);
    Eigen::Vector2d point = RandomVector<2>(rng, 5.0);
    const Eigen::Vector2d z =
        pose.Inverse().Act(point) + RandomVector<2>(rng, 0.5);
    const Eigen::Matrix2d information = testing::RandomInformation<2>(rng);
    const Eigen::Matrix2d sqrt_information = information.llt().matrixU();
    const SE2PointFactor<M::kPerturbation> factor(z, sqrt_information);
    Eigen::VectorXd x = Ambient(pose);
    const std::vector<double*> parameters = {x.data(), point.data()};
    const std::vector<const ceres::Manifold*> manifolds = {&manifold, nullptr};
    EXPECT_TRUE(
        testing::TangentJacobiansMatchNumeric(factor, parameters, manifolds));
    EXPECT_TRUE(testing::GradientCheckerPasses(factor, parameters, manifolds));

    Eigen::Vector2d residual;
    ASSERT_TRUE(factor.Evaluate(parameters.data(), residual.data(), nullptr));
    const Eigen::Vector2d error = pose.Inverse().Act(point) - z;
    ASSERT_GT(error.norm(), 1e-3);
    // 1e-12 relative: a few hundred ulps of the sums of squares.
    const double weighted = error.dot(information * error);
    EXPECT_NEAR(residual.squaredNorm(), weighted, 1e-12 * weighted);

    const ceres::AutoDiffCostFunction<SE2PointResidual, 2, 4, 2> autodiff(
        new SE2PointResidual{z, sqrt_information});
    ExpectSameResidualAndJacobians<M, 2, 2>(factor, autodiff, parameters);
  }
}

template <class M>
class SE3PointFactorTest : public ::testing::Test {};
using SE3Manifolds =
    ::testing::Types<LeftPerturbation<SE3d>, RightPerturbation<SE3d>>;
TYPED_TEST_SUITE(SE3PointFactorTest, SE3Manifolds);

TYPED_TEST(SE3PointFactorTest, JacobiansWhiteningAndTwin) {
  using M = TypeParam;
  std::mt19937 rng(42);
  const M manifold;
  for (AngleRegime regime : testing::kAllRegimes) {
    SCOPED_TRACE(testing::AngleRegimeName(regime));
    const SE3d pose = RandomElement<SE3d>(rng, regime, 3.0);
    const SE3d offset = RandomElement<SE3d>(rng, AngleRegime::kRandom, 0.5);
    Eigen::Vector3d point = RandomVector<3>(rng, 5.0);
    const Eigen::Vector3d z =
        (pose * offset).Inverse().Act(point) + RandomVector<3>(rng, 0.5);
    const Eigen::Matrix3d information = testing::RandomInformation<3>(rng);
    const Eigen::Matrix3d sqrt_information = information.llt().matrixU();
    const SE3PointFactor<M::kPerturbation> factor(z, offset, sqrt_information);
    Eigen::VectorXd x = Ambient(pose);
    const std::vector<double*> parameters = {x.data(), point.data()};
    const std::vector<const ceres::Manifold*> manifolds = {&manifold, nullptr};
    EXPECT_TRUE(
        testing::TangentJacobiansMatchNumeric(factor, parameters, manifolds));
    EXPECT_TRUE(testing::GradientCheckerPasses(factor, parameters, manifolds));

    Eigen::Vector3d residual;
    ASSERT_TRUE(factor.Evaluate(parameters.data(), residual.data(), nullptr));
    const Eigen::Vector3d error = (pose * offset).Inverse().Act(point) - z;
    ASSERT_GT(error.norm(), 1e-3);
    const double weighted = error.dot(information * error);
    EXPECT_NEAR(residual.squaredNorm(), weighted, 1e-12 * weighted);

    const ceres::AutoDiffCostFunction<SE3PointResidual, 3, 7, 3> autodiff(
        new SE3PointResidual{z, offset, sqrt_information});
    ExpectSameResidualAndJacobians<M, 3, 3>(factor, autodiff, parameters);
  }
}

}  // namespace
}  // namespace lieslam
