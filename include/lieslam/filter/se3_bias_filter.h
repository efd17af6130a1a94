// Gyro-bias estimation on SE(3) (thesis Section 4.3): the RIEKF on the group
// G1 = SE(3) x R^3 of elements X = (T, beta) and the MEKF with bias, both with
// the relative-landmark measurement (4.6) (docs/THEORY.md section 10).
//
// Model. The gyro measures u1 = omega - beta - w1, the bias walks as
// beta_k = beta_{k-1} + dt w3, w = [w1; w2; w3] ~ N(0, Q) per sample; the
// estimate moves with u_hat = [u1 + beta_hat; u2]: T_k = T_{k-1} Exp(dt u_hat).
// Errors (9: [phi; rho; beta]):
//   RIEKF  e = [Log(T_hat T^-1); beta_hat - beta]     (X_hat X^-1 on G1)
//   MEKF   e = [Log(C_hat^T C); r - r_hat; beta - beta_hat]
// Exact discrete Jacobians (first order in e and w), with G = J_l(dt u_hat),
// B = [1; 0] (6 x 3, the rate slot):
//   RIEKF  F = [1  dt Ad(T_hat) G B; 0 1],  L = [-dt Ad(T_hat) G  0; 0  -dt 1]
//          (the thesis's A = Ad(X_hat) B, L = -Ad(X_hat));
//   MEKF   F = [D' Ad(Exp(-dt u_hat)) D^T  dt D' J_r(dt u_hat) B; 0 1],
//          L = [dt D' J_r(dt u_hat)  0; 0  dt 1], D = diag(1, C_hat)
//          (the thesis's A, whose L = 1 drops the C_hat that an isotropic Q
//          makes irrelevant).
// Landmark measurement: the SE(3) filters' H (lieslam/filter/se3_filter.h)
// padded with zeros for beta, the same M. Corrections: RIEKF
// T_hat = Exp(-d_T) T_check, beta_hat = beta_check - d_beta; MEKF
// C_hat = C_check Exp(d_phi), r_hat = r_check + d_rho, beta_hat =
// beta_check + d_beta.
#ifndef LIESLAM_FILTER_SE3_BIAS_FILTER_H_
#define LIESLAM_FILTER_SE3_BIAS_FILTER_H_

#include "lieslam/filter/se3_filter.h"

namespace lieslam::filter {

using Vector9 = Eigen::Matrix<double, 9, 1>;
using Matrix9 = Eigen::Matrix<double, 9, 9>;
using Matrix39 = Eigen::Matrix<double, 3, 9>;

struct BiasedPose {
  SE3d pose;
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
};

// kRightInvariant or kMultiplicative; std::invalid_argument for the LIEKF.
Vector9 BiasErrorOf(FilterKind kind, const BiasedPose& estimate,
                    const BiasedPose& truth);
BiasedPose BiasEstimateWithError(FilterKind kind, const BiasedPose& truth,
                                 const Vector9& error);
BiasedPose BiasTruthWithError(FilterKind kind, const BiasedPose& estimate,
                              const Vector9& error);
BiasedPose BiasCorrected(FilterKind kind, const BiasedPose& predicted,
                         const Vector9& correction);

struct BiasProcessJacobians {
  Matrix9 F;
  Matrix9 L;
};
// At the estimate before the step; u = [u1; u2] as measured.
BiasProcessJacobians BiasProcessJacobiansOf(FilterKind kind,
                                            const BiasedPose& estimate,
                                            const Vector6& u, double dt);
// The landmark innovation of the pose part and its Jacobian over the 9 errors.
Matrix39 BiasLandmarkH(FilterKind kind, const BiasedPose& predicted,
                       const Eigen::Vector3d& landmark);

class Se3BiasFilter {
 public:
  Se3BiasFilter(FilterKind kind, const BiasedPose& initial,
                const Matrix9& covariance);

  // input_variances: per-sample variances of [w1; w2; w3].
  void Predict(const Vector6& u, double dt, const Vector9& input_variances);
  void UpdateLandmarks(const Eigen::Vector3d* landmarks,
                       const Eigen::Vector3d* measurements, int count,
                       const Eigen::Matrix3d& r);

  FilterKind kind() const { return kind_; }
  const BiasedPose& estimate() const { return estimate_; }
  const Matrix9& covariance() const { return covariance_; }

 private:
  FilterKind kind_;
  BiasedPose estimate_;
  Matrix9 covariance_;
};

}  // namespace lieslam::filter

#endif  // LIESLAM_FILTER_SE3_BIAS_FILTER_H_
