// Pose fixes of the 15-DOF IMU state: the IMU's pose T = (C, r) from a
// motion-capture system or a visual or LiDAR odometry, absolute or relative
// between two states, with the noise on the right (in the body frame),
//
//   absolute  Z = T Exp(n),              e = Log(Z^-1 T)
//   relative  Z = T_i^-1 T_j Exp(n),     e = Log(Z^-1 T_i^-1 T_j)
//
// n ~ N(0, R) over the SE(3) tangent [phi, rho]; r_res = S e, S^T S = R^-1
// (S upper, constant). Log, J_r and Ad are SE(3)'s (lieslam/lie/se3.h).
//
// The pose part of SE_2(3) is a group homomorphism onto SE(3), and its Exp
// restricted to (phi, rho) is SE(3)'s, so T(X Exp(d)) = T Exp([phi; rho]) and
// T(Exp(d) X) = Exp([phi; rho]) T: every Jacobian below is SE(3)'s, placed in
// the phi and rho columns of the 15-DOF tangent (nu and the biases get zero).
// Exact at any residual (docs/THEORY.md section 12):
//   absolute, right:  de/dd = J_r^-1(e)
//   absolute, left:   de/dd = J_r^-1(e) Ad(T^-1)
//   relative, right:  de/dd_i = -J_r^-1(e) Ad(T_ij^-1),  de/dd_j = J_r^-1(e)
//   relative, left:   de/dd_i = -J_r^-1(e) Ad(T_j^-1),   de/dd_j = J_r^-1(e) Ad(T_j^-1)
// with T_ij = T_i^-1 T_j (right: (T_i Exp(d))^-1 T_j = T_ij Exp(-Ad(T_ij^-1) d);
// left: T_i^-1 Exp(d) T_j = T_ij Exp(Ad(T_j^-1) d)).
#ifndef LIESLAM_FACTORS_POSE_FIX_FACTOR_H_
#define LIESLAM_FACTORS_POSE_FIX_FACTOR_H_

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "lieslam/lie/extended_pose_bias.h"
#include "lieslam/lie/manifold.h"
#include "lieslam/lie/se3.h"

namespace lieslam {

// The pose (C, r) of a 15-DOF state.
template <typename T, class Access>
SE3<T> PosePartOf(const ExtendedPoseBias<T, Access>& x) {
  SE3<T> pose;
  pose.quaternion() = x.quaternion();
  pose.vector(0) = x.vector(epb::kPosition);
  return pose;
}

// An SE(3) tangent Jacobian (rows x [phi, rho]) in the 15-DOF tangent.
Eigen::Matrix<double, 6, epb::kDof> LiftPoseJacobian(
    const Eigen::Matrix<double, 6, 6>& pose_jacobian);

template <Perturbation kSide>
class PoseFixFactor final
    : public ceres::SizedCostFunction<6, ExtendedPoseBiasd::kNumParameters> {
 public:
  using Manifold = PerturbationManifold<ExtendedPoseBiasd, kSide>;
  using SqrtInformation = Eigen::Matrix<double, 6, 6>;

  PoseFixFactor(const SE3d& pose, const SqrtInformation& sqrt_information)
      : inverse_(pose.Inverse()), sqrt_information_(sqrt_information) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const SE3d inverse_;  // Z^-1
  const SqrtInformation sqrt_information_;
};

template <Perturbation kSide>
class RelativePoseFixFactor final
    : public ceres::SizedCostFunction<6, ExtendedPoseBiasd::kNumParameters,
                                      ExtendedPoseBiasd::kNumParameters> {
 public:
  using Manifold = PerturbationManifold<ExtendedPoseBiasd, kSide>;
  using SqrtInformation = Eigen::Matrix<double, 6, 6>;

  RelativePoseFixFactor(const SE3d& relative,
                        const SqrtInformation& sqrt_information)
      : inverse_(relative.Inverse()), sqrt_information_(sqrt_information) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const SE3d inverse_;  // Z^-1
  const SqrtInformation sqrt_information_;
};

// Autodiff twins of the residuals, for tests.
struct PoseFixResidual {
  template <typename T>
  bool operator()(const T* state, T* residuals) const {
    Eigen::Map<Eigen::Matrix<T, 6, 1>>{residuals} =
        sqrt_information.cast<T>() *
        (pose.Inverse().template Cast<T>() * PoseOf<T>(state)).Log();
    return true;
  }
  template <typename T>
  static SE3<T> PoseOf(const T* state) {
    using Group = ExtendedPoseBias<T>;
    return PosePartOf(Group{typename Group::template ViewType<ConstMap>(state)});
  }
  SE3d pose;
  Eigen::Matrix<double, 6, 6> sqrt_information;
};

struct RelativePoseFixResidual {
  template <typename T>
  bool operator()(const T* first, const T* second, T* residuals) const {
    Eigen::Map<Eigen::Matrix<T, 6, 1>>{residuals} =
        sqrt_information.cast<T>() *
        (relative.Inverse().template Cast<T>() *
         (PoseFixResidual::PoseOf<T>(first).Inverse() *
          PoseFixResidual::PoseOf<T>(second)))
            .Log();
    return true;
  }
  SE3d relative;
  Eigen::Matrix<double, 6, 6> sqrt_information;
};

extern template class PoseFixFactor<Perturbation::kLeft>;
extern template class PoseFixFactor<Perturbation::kRight>;
extern template class RelativePoseFixFactor<Perturbation::kLeft>;
extern template class RelativePoseFixFactor<Perturbation::kRight>;

}  // namespace lieslam

#endif  // LIESLAM_FACTORS_POSE_FIX_FACTOR_H_
