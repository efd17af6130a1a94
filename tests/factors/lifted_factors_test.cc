// The two residuals of SE-Sync's relaxed objective over lifted poses: their
// values are the objective's terms, and their Jacobians through the Stiefel
// manifold's Plus match central differences at random lifted poses (non-zero
// residuals) for measured rotations near identity, random and near pi.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <random>

#include "lieslam/factors/lifted_rotation_factor.h"
#include "lieslam/factors/lifted_translation_factor.h"
#include "lieslam/lie/stiefel_manifold.h"
#include "testing/jacobian_check.h"

namespace lieslam {
namespace {

Eigen::MatrixXd RandomStiefel(std::mt19937& rng, int rank, int dim) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd a(rank, dim);
  for (int k = 0; k < a.size(); ++k) a.data()[k] = normal(rng);
  return Eigen::HouseholderQR<Eigen::MatrixXd>(a).householderQ() *
         Eigen::MatrixXd::Identity(rank, dim);
}

// A measured rotation at angle `angle` about a random axis (2D: in the plane).
Eigen::Matrix3d MeasuredRotation(std::mt19937& rng, int dim, double angle) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  if (dim == 2) {
    r.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(angle).matrix();
    return r;
  }
  std::normal_distribution<double> normal;
  const Eigen::Vector3d axis =
      Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

class LiftedFactorsTest : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(LiftedFactorsTest, ResidualsAreTheObjectiveTermsAndJacobiansMatch) {
  const auto [rank, dim] = GetParam();
  std::mt19937 rng(50 + rank + dim);
  std::normal_distribution<double> normal;
  const StiefelManifold stiefel(rank, dim);
  for (double angle : {1e-9, 0.7, M_PI - 1e-6}) {
    const Eigen::Matrix3d rotation = MeasuredRotation(rng, dim, angle);
    const Eigen::Vector3d translation(normal(rng), normal(rng), normal(rng));
    const double kappa = 3.7, tau = 0.6;
    Eigen::MatrixXd yi = RandomStiefel(rng, rank, dim);
    Eigen::MatrixXd yj = RandomStiefel(rng, rank, dim);
    Eigen::VectorXd ti = Eigen::VectorXd::NullaryExpr(rank, [&] { return normal(rng); });
    Eigen::VectorXd tj = Eigen::VectorXd::NullaryExpr(rank, [&] { return normal(rng); });
    const LiftedRotationFactor rotation_factor(rotation, dim, kappa, rank);
    const LiftedTranslationFactor translation_factor(translation, dim, tau, rank);

    Eigen::VectorXd residual(rank * dim);
    const double* rotation_blocks[] = {yi.data(), yj.data()};
    ASSERT_TRUE(rotation_factor.Evaluate(rotation_blocks, residual.data(), nullptr));
    const Eigen::MatrixXd r = rotation.topLeftCorner(dim, dim);
    // Both sides are sums of a few products of order-one numbers.
    EXPECT_NEAR(residual.squaredNorm(), kappa * (yj - yi * r).squaredNorm(), 1e-12);
    Eigen::VectorXd t_residual(rank);
    const double* translation_blocks[] = {ti.data(), tj.data(), yi.data()};
    ASSERT_TRUE(translation_factor.Evaluate(translation_blocks, t_residual.data(),
                                            nullptr));
    EXPECT_NEAR(t_residual.squaredNorm(),
                tau * (tj - ti - yi * translation.head(dim)).squaredNorm(), 1e-12);

    SCOPED_TRACE(::testing::Message() << "r " << rank << ", d " << dim
                                      << ", angle " << angle);
    // The residuals are linear in the ambient coordinates, so central
    // differences through Plus are exact up to the retraction's curvature
    // (h^2) and rounding: the shared 1e-8 tolerance applies unchanged.
    EXPECT_TRUE(testing::TangentJacobiansMatchNumeric(
        rotation_factor, {yi.data(), yj.data()}, {&stiefel, &stiefel}));
    EXPECT_TRUE(testing::TangentJacobiansMatchNumeric(
        translation_factor, {ti.data(), tj.data(), yi.data()},
        {nullptr, nullptr, &stiefel}));
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, LiftedFactorsTest,
                         ::testing::Values(std::make_pair(2, 2),
                                           std::make_pair(5, 2),
                                           std::make_pair(3, 3),
                                           std::make_pair(5, 3)));

}  // namespace
}  // namespace lieslam
