// Preintegrated IMU factor between keyframes X_i and X_j on the 15-DOF group
// (docs/THEORY.md section 11), combined with the bias random walk: one
// 15-dimensional residual r = S [e; b_j - b_i], S^T S the inverse of the
// joint covariance of the motion error and the bias drift over the interval
// (the preintegration propagates them together: the bias drifts while the
// samples are integrated at b_i, so the two are correlated, which separate
// factors would drop).
//
// With P_i = (C_i, v_i, r_i), T = t_j - t_i, W = Gamma Phi_T(P_i) =
// (C_i, v_i + g T, r_i + T v_i + g T^2 / 2), Z = W^{-1} P_j, the bias
// correction c = J_b (b_i - b_bar) and U = Upsilon Exp(c):
//   kLeftInvariant   e = Log(Z^{-1} U)
//   kRightInvariant  e = Log(U Z^{-1})
//   kForster         e = [Log(dR_c^T C_i^T C_j);
//                         C_i^T (v_j - v_i - g T) - dv_c;
//                         C_i^T (r_j - r_i - v_i T - g T^2 / 2) - dp_c]
//                    with dR_c = dR Exp(c_phi), dv_c = dv + c_nu,
//                    dp_c = dp + c_rho (Upsilon = (dR, dv, dp) then holds
//                    Forster's deltas and J_b his bias Jacobians).
//
// Tangent Jacobians of e (B_T = I + T E_{rho,nu}, Phi = Phi_T(P_i),
// J_c = J_r(c) J_b; right: X <- X Exp(d), left: X <- Exp(d) X):
//   left-invariant   d_i: J_r^{-1}(e) Ad(U^{-1}) B_T            (right)
//                         J_r^{-1}(e) Ad(U^{-1}) Ad(Phi^{-1}) B_T (left)
//                    b_i: J_r^{-1}(e) J_c
//                    d_j: -J_l^{-1}(e)                          (right)
//                         -J_l^{-1}(e) Ad(P_j^{-1})             (left)
//   right-invariant  d_i: J_r^{-1}(e) B_T  |  J_r^{-1}(e) Ad(Phi^{-1}) B_T
//                    b_i: J_l^{-1}(e) Ad(U) J_c
//                    d_j: -J_l^{-1}(e) Ad(U)  |  -J_l^{-1}(e) Ad(U) Ad(P_j^{-1})
//   Forster          in the physical perturbations (right rotation, world
//                    velocity and position) then mapped to each side's
//                    tangent (factors/preintegrated_imu_factor.cc).
// The bias rows: d(b_j - b_i)/d b_i = -I, / d b_j = I.
#ifndef LIESLAM_FACTORS_PREINTEGRATED_IMU_FACTOR_H_
#define LIESLAM_FACTORS_PREINTEGRATED_IMU_FACTOR_H_

#include <stdexcept>
#include <string>

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "lieslam/lie/extended_pose_bias.h"
#include "lieslam/lie/manifold.h"
#include "lieslam/lie/se23.h"

namespace lieslam {

// Which error of the preintegrated motion a keyframe factor uses (above).
enum class PreintegratedError { kLeftInvariant, kRightInvariant, kForster };

// "left" | "right" | "forster".
inline const char* PreintegratedErrorName(PreintegratedError error) {
  switch (error) {
    case PreintegratedError::kLeftInvariant:
      return "left";
    case PreintegratedError::kRightInvariant:
      return "right";
    case PreintegratedError::kForster:
      return "forster";
  }
  return "left";
}

// Throws std::invalid_argument for any other name.
inline PreintegratedError ParsePreintegratedError(const std::string& name) {
  if (name == "left") return PreintegratedError::kLeftInvariant;
  if (name == "right") return PreintegratedError::kRightInvariant;
  if (name == "forster") return PreintegratedError::kForster;
  throw std::invalid_argument(
      "preintegration must be left, right or forster, got '" + name + "'");
}

// The pose part (C, v, r) of a 15-DOF state.
inline SE23d PoseOf(const ExtendedPoseBiasd& x) {
  SE23d::Vectors v;
  v << x.vector(epb::kVelocity), x.vector(epb::kPosition);
  return SE23d::FromUnitQuaternionAndVectors(x.quaternion(), v);
}

// Gamma Phi_T(P): (C, v + g T, r + T v + g T^2 / 2).
inline SE23d GravityAndDrift(const SE23d& pose, double elapsed,
                             const Eigen::Vector3d& gravity) {
  SE23d out = pose;
  out.vector(se23::kPosition) += elapsed * pose.vector(se23::kVelocity) +
                                 0.5 * elapsed * elapsed * gravity;
  out.vector(se23::kVelocity) += elapsed * gravity;
  return out;
}

// What a keyframe factor needs of a preintegration, at its linearization
// biases: Upsilon (or Forster's deltas as (dR, dv, dp)), the bias Jacobian in
// the matching tangent, and the whitening of [e; b_j - b_i].
struct PreintegratedMotion {
  double elapsed = 0.0;
  SE23d delta;
  Eigen::Matrix<double, 9, 6> bias_jacobian =
      Eigen::Matrix<double, 9, 6>::Zero();
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 15, 15> sqrt_information =
      Eigen::Matrix<double, 15, 15>::Identity();
};

template <Perturbation kSide>
class PreintegratedImuFactor final
    : public ceres::SizedCostFunction<15, ExtendedPoseBiasd::kNumParameters,
                                      ExtendedPoseBiasd::kNumParameters> {
 public:
  using Manifold = PerturbationManifold<ExtendedPoseBiasd, kSide>;
  using Matrix15 = Eigen::Matrix<double, 15, 15>;
  using Vector15 = Eigen::Matrix<double, 15, 1>;

  // `motion` is read at every Evaluate and must outlive the factor; its
  // owner may reintegrate it between solves.
  PreintegratedImuFactor(const PreintegratedMotion* motion,
                         PreintegratedError error,
                         const Eigen::Vector3d& gravity)
      : motion_(motion), error_(error), gravity_(gravity) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  // The unwhitened error [e; b_j - b_i] and its tangent Jacobians (either
  // may be null), for the keyframe problem's evaluation and the tests.
  Vector15 Error(const ExtendedPoseBiasd& x_i, const ExtendedPoseBiasd& x_j,
                 Matrix15* jacobian_i, Matrix15* jacobian_j) const;

 private:
  const PreintegratedMotion* motion_;
  const PreintegratedError error_;
  const Eigen::Vector3d gravity_;
};

extern template class PreintegratedImuFactor<Perturbation::kLeft>;
extern template class PreintegratedImuFactor<Perturbation::kRight>;

}  // namespace lieslam

#endif  // LIESLAM_FACTORS_PREINTEGRATED_IMU_FACTOR_H_
