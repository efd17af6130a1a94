#include "lieslam/factors/position_fix_factor.h"

#include "lieslam/lie/rotation_math.h"

namespace lieslam {

template <Perturbation kSide>
Eigen::Matrix<double, 3, epb::kDof> PositionFixJacobian(
    const ExtendedPoseBiasd& x, const Eigen::Vector3d& lever_arm) {
  const Eigen::Matrix3d c = x.rotation();
  Eigen::Matrix<double, 3, epb::kDof> j =
      Eigen::Matrix<double, 3, epb::kDof>::Zero();
  if constexpr (kSide == Perturbation::kRight) {
    j.block<3, 3>(0, epb::kRot) = -c * rotation::Skew<double>(lever_arm);
    j.block<3, 3>(0, epb::kPos) = c;
  } else {
    const Eigen::Vector3d antenna = x.vector(epb::kPosition) + c * lever_arm;
    j.block<3, 3>(0, epb::kRot) = -rotation::Skew<double>(antenna);
    j.block<3, 3>(0, epb::kPos).setIdentity();
  }
  return j;
}

template <Perturbation kSide>
bool PositionFixFactor<kSide>::Evaluate(double const* const* parameters,
                                        double* residuals,
                                        double** jacobians) const {
  const ExtendedPoseBiasd x{ExtendedPoseBiasd::ViewType<ConstMap>(parameters[0])};
  const Eigen::Vector3d error =
      x.vector(epb::kPosition) + x.rotation() * lever_arm_ - position_;
  Eigen::Map<Eigen::Vector3d>{residuals} = sqrt_information_ * error;
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Manifold::template TangentToAmbient<3>(
        x, sqrt_information_ * PositionFixJacobian<kSide>(x, lever_arm_),
        jacobians[0]);
  }
  return true;
}

template Eigen::Matrix<double, 3, epb::kDof>
PositionFixJacobian<Perturbation::kLeft>(const ExtendedPoseBiasd&,
                                         const Eigen::Vector3d&);
template Eigen::Matrix<double, 3, epb::kDof>
PositionFixJacobian<Perturbation::kRight>(const ExtendedPoseBiasd&,
                                          const Eigen::Vector3d&);
template class PositionFixFactor<Perturbation::kLeft>;
template class PositionFixFactor<Perturbation::kRight>;

}  // namespace lieslam
