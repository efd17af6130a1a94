// The pose axes of an error: attitude in the body frame, Log(C_hat^T C), and
// position in the world frame, r - r_hat, as the thesis reports errors and
// sigmas. To first order they are A d for a tangent perturbation d of the
// estimate (rotation first):
//   right, T = T_hat Exp(d):  d_phi_body = phi,            d_r = C_hat rho
//   left,  T = Exp(d) T_hat:  d_phi_body = C_hat^T phi,    d_r = rho + phi^ r_hat
// and for the 15-DOF state [phi, nu, rho, beta_g, beta_a] the velocity maps
// like the position (C_hat nu; nu + phi^ v_hat) and the biases are additive
// (in 2D the attitude is the heading angle, the same in both frames, and
// phi^ r_hat = phi (-y, x)). A covariance P of d is A P A^T in these axes.
// The left tangent's rho mixes attitude into position through the lever arm
// r_hat, which depends on where the world origin is; the axes do not.
#ifndef LIESLAM_LIE_POSE_AXES_H_
#define LIESLAM_LIE_POSE_AXES_H_

#include <Eigen/Core>
#include <cmath>

#include "lieslam/lie/extended_pose_bias.h"
#include "lieslam/lie/manifold.h"
#include "lieslam/lie/rotation_math.h"
#include "lieslam/lie/se2.h"
#include "lieslam/lie/se3.h"

namespace lieslam {

// The error of `truth` from `estimate` in the pose axes, the same for both
// perturbations: [Log(C_hat^T C); r - r_hat] (2D: the heading difference),
// and for the 15-DOF state velocity and biases as differences too.
inline Eigen::Vector3d PoseAxesError(const SE2d& estimate, const SE2d& truth) {
  const Eigen::Matrix2d dc = estimate.rotation().transpose() * truth.rotation();
  Eigen::Vector3d e;
  e(0) = std::atan2(dc(1, 0), dc(0, 0));
  e.tail<2>() = truth.translation() - estimate.translation();
  return e;
}

inline Eigen::Matrix<double, 6, 1> PoseAxesError(const SE3d& estimate,
                                                 const SE3d& truth) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = rotation::LogQuaternion<double>(
      estimate.quaternion().conjugate() * truth.quaternion());
  e.tail<3>() = truth.vector(0) - estimate.vector(0);
  return e;
}

inline Eigen::Matrix<double, 15, 1> PoseAxesError(
    const ExtendedPoseBiasd& estimate, const ExtendedPoseBiasd& truth) {
  Eigen::Matrix<double, 15, 1> e;
  e.head<3>() = rotation::LogQuaternion<double>(
      estimate.quaternion().conjugate() * truth.quaternion());
  e.segment<3>(epb::kVel) =
      truth.vector(epb::kVelocity) - estimate.vector(epb::kVelocity);
  e.segment<3>(epb::kPos) =
      truth.vector(epb::kPosition) - estimate.vector(epb::kPosition);
  e.segment<3>(epb::kGyroBias) =
      truth.bias(epb::kGyro) - estimate.bias(epb::kGyro);
  e.segment<3>(epb::kAccelBias) =
      truth.bias(epb::kAccel) - estimate.bias(epb::kAccel);
  return e;
}

// The first-order map A from a tangent perturbation d of the estimate to
// PoseAxesError: PoseAxesError(X, Plus(X, d)) = A d + O(|d|^2).
inline Eigen::Matrix<double, 6, 6> TangentToPoseAxes(const SE3d& estimate,
                                                     Perturbation side) {
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
  if (side == Perturbation::kRight) {
    a.topLeftCorner<3, 3>().setIdentity();
    a.bottomRightCorner<3, 3>() = estimate.rotation();
  } else {
    a.topLeftCorner<3, 3>() = estimate.rotation().transpose();
    a.bottomLeftCorner<3, 3>() = -rotation::Skew<double>(estimate.vector(0));
    a.bottomRightCorner<3, 3>().setIdentity();
  }
  return a;
}

inline Eigen::Matrix3d TangentToPoseAxes(const SE2d& estimate,
                                         Perturbation side) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  a(0, 0) = 1.0;
  if (side == Perturbation::kRight) {
    a.bottomRightCorner<2, 2>() = estimate.rotation();
  } else {
    a(1, 0) = -estimate.translation()(1);
    a(2, 0) = estimate.translation()(0);
    a.bottomRightCorner<2, 2>().setIdentity();
  }
  return a;
}

inline Eigen::Matrix<double, 15, 15> TangentToPoseAxes(
    const ExtendedPoseBiasd& estimate, Perturbation side) {
  Eigen::Matrix<double, 15, 15> a = Eigen::Matrix<double, 15, 15>::Identity();
  const Eigen::Matrix3d c = estimate.rotation();
  if (side == Perturbation::kRight) {
    a.block<3, 3>(epb::kVel, epb::kVel) = c;
    a.block<3, 3>(epb::kPos, epb::kPos) = c;
  } else {
    a.block<3, 3>(epb::kRot, epb::kRot) = c.transpose();
    a.block<3, 3>(epb::kVel, epb::kRot) =
        -rotation::Skew<double>(estimate.vector(epb::kVelocity));
    a.block<3, 3>(epb::kPos, epb::kRot) =
        -rotation::Skew<double>(estimate.vector(epb::kPosition));
  }
  return a;
}

}  // namespace lieslam

#endif  // LIESLAM_LIE_POSE_AXES_H_
