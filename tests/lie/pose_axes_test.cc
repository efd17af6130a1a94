// TangentToPoseAxes (lieslam/lie/pose_axes.h) against central differences of
// the pose-axes error of Plus(X, d) from X: attitude Log(C^T C(d)) about the
// body axes, vectors and biases as differences in the world, for SE(2),
// SE(3) and the 15-DOF state, both perturbations, at estimates in the three
// angle regimes and metres from the origin (where the left tangent's lever
// arm matters).
#include "lieslam/lie/pose_axes.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "testing/random_states.h"

namespace lieslam {
namespace {

using testing::AngleRegime;

Eigen::Vector3d AxesError(const SE2d& estimate, const SE2d& x) {
  const Eigen::Matrix2d dc = estimate.rotation().transpose() * x.rotation();
  Eigen::Vector3d e;
  e(0) = std::atan2(dc(1, 0), dc(0, 0));
  e.tail<2>() = x.translation() - estimate.translation();
  return e;
}

Eigen::Matrix<double, 6, 1> AxesError(const SE3d& estimate, const SE3d& x) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = rotation::LogQuaternion<double>(
      estimate.quaternion().conjugate() * x.quaternion());
  e.tail<3>() = x.vector(0) - estimate.vector(0);
  return e;
}

Eigen::Matrix<double, 15, 1> AxesError(const ExtendedPoseBiasd& estimate,
                                       const ExtendedPoseBiasd& x) {
  Eigen::Matrix<double, 15, 1> e;
  e.head<3>() = rotation::LogQuaternion<double>(
      estimate.quaternion().conjugate() * x.quaternion());
  e.segment<3>(epb::kVel) =
      x.vector(epb::kVelocity) - estimate.vector(epb::kVelocity);
  e.segment<3>(epb::kPos) =
      x.vector(epb::kPosition) - estimate.vector(epb::kPosition);
  e.segment<3>(epb::kGyroBias) = x.bias(epb::kGyro) - estimate.bias(epb::kGyro);
  e.segment<3>(epb::kAccelBias) =
      x.bias(epb::kAccel) - estimate.bias(epb::kAccel);
  return e;
}

template <class Group>
Group Plus(const Group& x, const typename Group::Tangent& d, Perturbation side) {
  return side == Perturbation::kRight ? Group(x * Group::Exp(d))
                                      : Group(Group::Exp(d) * x);
}

template <class Group>
void ExpectFirstOrderMap() {
  std::mt19937 rng(5);
  for (AngleRegime regime : testing::kAllRegimes) {
    for (Perturbation side : {Perturbation::kLeft, Perturbation::kRight}) {
      // Translations of a few metres: the left lever arm is then of order 1.
      const Group x = testing::RandomElement<Group>(rng, regime, 3.0);
      const auto a = TangentToPoseAxes(x, side);
      // Step 1e-6: truncation error ~ h^2 |f'''| ~ 1e-12 with |x| ~ 3;
      // rounding ~ 1e-16 * 3 / h ~ 1e-9, which sets the tolerance.
      const double h = 1e-6;
      for (int k = 0; k < Group::kDof; ++k) {
        typename Group::Tangent plus = Group::Tangent::Zero();
        plus(k) = h;
        const typename Group::Tangent minus = -plus;
        const Group x_plus = Plus(x, plus, side);
        const Group x_minus = Plus(x, minus, side);
        const Eigen::VectorXd column =
            (AxesError(x, x_plus) - AxesError(x, x_minus)) / (2 * h);
        EXPECT_LT((column - a.col(k)).cwiseAbs().maxCoeff(), 1e-8)
            << testing::AngleRegimeName(regime) << " "
            << PerturbationName(side) << " column " << k;
      }
    }
  }
}

TEST(TangentToPoseAxes, IsTheFirstOrderMapOfTheSE2Tangent) {
  ExpectFirstOrderMap<SE2d>();
}

TEST(TangentToPoseAxes, IsTheFirstOrderMapOfTheSE3Tangent) {
  ExpectFirstOrderMap<SE3d>();
}

TEST(TangentToPoseAxes, IsTheFirstOrderMapOfTheExtendedPoseBiasTangent) {
  ExpectFirstOrderMap<ExtendedPoseBiasd>();
}

}  // namespace
}  // namespace lieslam
