#include "lieslam/factors/pose_fix_factor.h"

namespace lieslam {

Eigen::Matrix<double, 6, epb::kDof> LiftPoseJacobian(
    const Eigen::Matrix<double, 6, 6>& pose_jacobian) {
  Eigen::Matrix<double, 6, epb::kDof> j =
      Eigen::Matrix<double, 6, epb::kDof>::Zero();
  j.middleCols<3>(epb::kRot) = pose_jacobian.middleCols<3>(se3::kRot);
  j.middleCols<3>(epb::kPos) = pose_jacobian.middleCols<3>(se3::kTrans);
  return j;
}

template <Perturbation kSide>
bool PoseFixFactor<kSide>::Evaluate(double const* const* parameters,
                                    double* residuals,
                                    double** jacobians) const {
  const ExtendedPoseBiasd x{ExtendedPoseBiasd::ViewType<ConstMap>(parameters[0])};
  const SE3d pose = PosePartOf(x);
  const SE3d::Tangent error = (inverse_ * pose).Log();
  Eigen::Map<SE3d::Tangent>{residuals} = sqrt_information_ * error;
  if (jacobians == nullptr || jacobians[0] == nullptr) return true;
  SE3d::Jacobian j = SE3d::JrInv(error);
  if constexpr (kSide == Perturbation::kLeft) {
    j = j * pose.Inverse().Adjoint();
  }
  Manifold::template TangentToAmbient<6>(
      x, sqrt_information_ * LiftPoseJacobian(j), jacobians[0]);
  return true;
}

template <Perturbation kSide>
bool RelativePoseFixFactor<kSide>::Evaluate(double const* const* parameters,
                                            double* residuals,
                                            double** jacobians) const {
  const ExtendedPoseBiasd x_i{ExtendedPoseBiasd::ViewType<ConstMap>(parameters[0])};
  const ExtendedPoseBiasd x_j{ExtendedPoseBiasd::ViewType<ConstMap>(parameters[1])};
  const SE3d t_j = PosePartOf(x_j);
  const SE3d t_ij = PosePartOf(x_i).Inverse() * t_j;
  const SE3d::Tangent error = (inverse_ * t_ij).Log();
  Eigen::Map<SE3d::Tangent>{residuals} = sqrt_information_ * error;
  if (jacobians == nullptr ||
      (jacobians[0] == nullptr && jacobians[1] == nullptr)) {
    return true;
  }
  const SE3d::Jacobian jr_inv = SE3d::JrInv(error);
  SE3d::Jacobian j_i;
  SE3d::Jacobian j_j;
  if constexpr (kSide == Perturbation::kRight) {
    j_i.noalias() = -jr_inv * t_ij.Inverse().Adjoint();
    j_j = jr_inv;
  } else {
    j_j.noalias() = jr_inv * t_j.Inverse().Adjoint();
    j_i = -j_j;
  }
  if (jacobians[0] != nullptr) {
    Manifold::template TangentToAmbient<6>(
        x_i, sqrt_information_ * LiftPoseJacobian(j_i), jacobians[0]);
  }
  if (jacobians[1] != nullptr) {
    Manifold::template TangentToAmbient<6>(
        x_j, sqrt_information_ * LiftPoseJacobian(j_j), jacobians[1]);
  }
  return true;
}

template class PoseFixFactor<Perturbation::kLeft>;
template class PoseFixFactor<Perturbation::kRight>;
template class RelativePoseFixFactor<Perturbation::kLeft>;
template class RelativePoseFixFactor<Perturbation::kRight>;

}  // namespace lieslam
