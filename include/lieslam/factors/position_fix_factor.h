// Position fix of the 15-DOF IMU state: a GNSS antenna or a motion-capture
// marker at lever arm l (body frame, from the IMU) measured in the world frame,
//
//   z = r + C l + nu,  nu ~ N(0, R);   e = r + C l - z,  r_res = S e,
//   S^T S = R^{-1} (S upper, constant).
//
// Tangent Jacobians for the +d step, exact at any residual (first order in d
// of X Exp(d) and Exp(d) X, docs/THEORY.md section 12; tangent order
// [phi, nu, rho, beta_g, beta_a]):
//   right X <- X Exp(d):  de/dd = [-C l^, 0, C, 0, 0]
//   left  X <- Exp(d) X:  de/dd = [-(r + C l)^, 0, I, 0, 0]
// (right: C Exp(phi) l = C l - C l^ phi, r + C J(phi) rho = r + C rho;
// left: Exp(phi) (r + C l) + rho = (r + C l) - (r + C l)^ phi + rho).
#ifndef LIESLAM_FACTORS_POSITION_FIX_FACTOR_H_
#define LIESLAM_FACTORS_POSITION_FIX_FACTOR_H_

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "lieslam/lie/extended_pose_bias.h"
#include "lieslam/lie/manifold.h"

namespace lieslam {

// de/dd of e = r + C l - z (the 3 x 15 block above) for one side.
template <Perturbation kSide>
Eigen::Matrix<double, 3, epb::kDof> PositionFixJacobian(
    const ExtendedPoseBiasd& x, const Eigen::Vector3d& lever_arm);

template <Perturbation kSide>
class PositionFixFactor final
    : public ceres::SizedCostFunction<3, ExtendedPoseBiasd::kNumParameters> {
 public:
  using Manifold = PerturbationManifold<ExtendedPoseBiasd, kSide>;

  PositionFixFactor(const Eigen::Vector3d& position,
                    const Eigen::Vector3d& lever_arm,
                    const Eigen::Matrix3d& sqrt_information)
      : position_(position),
        lever_arm_(lever_arm),
        sqrt_information_(sqrt_information) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const Eigen::Vector3d position_;
  const Eigen::Vector3d lever_arm_;
  const Eigen::Matrix3d sqrt_information_;
};

// Autodiff twin of the residual, for tests.
struct PositionFixResidual {
  template <typename T>
  bool operator()(const T* state, T* residuals) const {
    using Group = ExtendedPoseBias<T>;
    const Group x{typename Group::template ViewType<ConstMap>(state)};
    const Vector3<T> error = x.vector(epb::kPosition) +
                             x.rotation() * lever_arm.cast<T>() -
                             position.cast<T>();
    Eigen::Map<Vector3<T>>{residuals} = sqrt_information.cast<T>() * error;
    return true;
  }
  Eigen::Vector3d position;
  Eigen::Vector3d lever_arm;
  Eigen::Matrix3d sqrt_information;
};

extern template class PositionFixFactor<Perturbation::kLeft>;
extern template class PositionFixFactor<Perturbation::kRight>;

}  // namespace lieslam

#endif  // LIESLAM_FACTORS_POSITION_FIX_FACTOR_H_
