// Kalman filters on SE(3) for the gyro + velocity model of thesis Section
// 4.1 (docs/THEORY.md section 10): the left-invariant EKF (LIEKF), the
// right-invariant EKF (RIEKF) and the multiplicative EKF (MEKF), each with
// the position ("GPS") measurement (4.1) and the relative-landmark
// measurement (4.6).
//
// Model. T = [C r; 0 1] (body to world), tangent xi = [phi; rho] as the rest
// of lieslam. Input u = [omega; v] (gyro, body velocity) held over dt, with
// per-sample noise w ~ N(0, Q): the truth moves as T_k = T_{k-1} Exp(dt (u +
// w)), the estimate as T_k = T_{k-1} Exp(dt u) (exact for a constant input,
// one step per sample).
//
// Errors (the thesis's definitions):
//   LIEKF  e = Log(T^-1 T_hat)                 (T_hat = T Exp(e))
//   RIEKF  e = Log(T_hat T^-1)                 (T_hat = Exp(e) T)
//   MEKF   e = [Log(C_hat^T C); r - r_hat]     (C = C_hat Exp(e_phi))
// Propagation e_k = F e_{k-1} + L w, the exact discretization of the thesis's
// continuous A, L (first order in e and w, any dt):
//   LIEKF  F = Ad(Exp(-dt u)),  L = -dt J_r(dt u)            (A = -ad(u), L = -1)
//   RIEKF  F = 1,               L = -dt Ad(T_hat) J_l(dt u)  (A = 0, L = -Ad(T_hat))
//   MEKF   F = D_k Ad(Exp(-dt u)) D_{k-1}^T, L = dt D_k J_r(dt u),
//          D = diag(1, C_hat)                                (the thesis's A, L)
// Measurements, innovation z = H e + M v to first order:
//   position y = r + v:     LIEKF z = C^T (y - r) (H = [0 -1], M = C^T);
//                           MEKF  z = y - r       (H = [0 1],  M = 1)
//   landmark y = C^T (p - r) + v:
//                           RIEKF z = C (y - y_check) (H = [-p^x 1], M = C)
//                           MEKF  z = y - y_check (H = [(C^T (p - r))^x  -C^T],
//                                                  M = 1)
// (all at the predicted estimate). Update with the stacked measurements of
// one time, K = P H^T (H P H^T + M R M^T)^-1, correction d = K z, Joseph
// form P = (1 - K H) P (1 - K H)^T + K M R M^T K^T; every product is formed
// in the 6 x 6 information form (P^-1 + sum H_i^T R_i^-1 H_i), identical
// algebra without the 3m x 3m innovation covariance, so a step does not
// allocate. The correction removes d from the error:
//   LIEKF  T_hat = T_check Exp(-d)     RIEKF  T_hat = Exp(-d) T_check
//   MEKF   C_hat = C_check Exp(d_phi), r_hat = r_check + d_rho.
// The thesis prints the RIEKF's correction as T_check Exp(-d) and its M as
// C^T; both are errata (docs/THEORY.md section 10, tested).
//
// Stereo camera (Section 4.2, lieslam/models/stereo_camera.h): pixels
// y = g(p_c) + v, v ~ N(0, diag(pixel variances)), of the landmark in the
// camera frame p_c = C_v_c^T (C^T (p - r) - t_v_c) (4.13), (4.14). Neither
// invariant error makes it invariant, so the standard innovation
// z = y - g(p_c_check) is used (M = 1) with H = dg/dp_c C_v_c^T B, where
// B = d(C^T (p - r))/de is the landmark Jacobian in the vehicle frame:
//   RIEKF  B = C_check^T [-p^x  1]                    (4.16)
//   MEKF   B = [(C_check^T (p - r_check))^x  -C_check^T]  (4.17)
// (the LIEKF is refused, as for landmarks). A landmark predicted behind the
// camera (depth below kMinStereoDepth) or measured with a non-positive
// disparity is skipped and counted, so the state never sees the singular
// projection.
#ifndef LIESLAM_FILTER_SE3_FILTER_H_
#define LIESLAM_FILTER_SE3_FILTER_H_

#include <Eigen/Core>

#include "lieslam/lie/se3.h"
#include "lieslam/models/stereo_camera.h"

namespace lieslam::filter {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Matrix36 = Eigen::Matrix<double, 3, 6>;

enum class FilterKind { kLeftInvariant, kRightInvariant, kMultiplicative };
// "liekf" | "riekf" | "mekf".
const char* FilterKindName(FilterKind kind);

// The error of `estimate` against `truth` in the filter's definition.
Vector6 ErrorOf(FilterKind kind, const SE3d& estimate, const SE3d& truth);
// The estimate whose error against `truth` is `error` (initialization).
SE3d EstimateWithError(FilterKind kind, const SE3d& truth, const Vector6& error);
// The truth against which `estimate` has error `error`.
SE3d TruthWithError(FilterKind kind, const SE3d& estimate, const Vector6& error);
// The estimate after removing the correction d from its error.
SE3d Corrected(FilterKind kind, const SE3d& predicted, const Vector6& correction);

// The map from the filter's error e to the pose-axes error of the truth
// from the estimate (lieslam/lie/pose_axes.h: attitude about the body axes,
// position along the world axes), to first order: PoseAxesError(estimate,
// TruthWithError(kind, estimate, e)) = G e. LIEKF: the truth is
// estimate Exp(-e), G = -TangentToPoseAxes(estimate, right); RIEKF:
// Exp(-e) estimate, G = -TangentToPoseAxes(estimate, left); MEKF: G = 1. The
// sigmas every command writes are sqrt(diag(G P G^T)).
Matrix6 ErrorToPoseAxes(FilterKind kind, const SE3d& estimate);

struct ProcessJacobians {
  Matrix6 F;
  Matrix6 L;
};
// At the estimate before the step; u = [omega; v].
ProcessJacobians ProcessJacobiansOf(FilterKind kind, const SE3d& estimate,
                                    const Vector6& u, double dt);

struct MeasurementJacobians {
  Matrix36 H;
  Eigen::Matrix3d M;
};
// Position y = r + v (LIEKF and MEKF; the RIEKF's error does not make it
// invariant, so it is refused with std::invalid_argument).
Eigen::Vector3d PositionInnovation(FilterKind kind, const SE3d& predicted,
                                   const Eigen::Vector3d& y);
MeasurementJacobians PositionJacobians(FilterKind kind, const SE3d& predicted);
// Landmark p measured as y = C^T (p - r) + v (RIEKF and MEKF; refused for
// the LIEKF).
Eigen::Vector3d LandmarkInnovation(FilterKind kind, const SE3d& predicted,
                                   const Eigen::Vector3d& landmark,
                                   const Eigen::Vector3d& y);
MeasurementJacobians LandmarkJacobians(FilterKind kind, const SE3d& predicted,
                                       const Eigen::Vector3d& landmark);

// Why a stereo measurement was not used.
enum class StereoCheck { kAccepted, kBehindCamera, kNonPositiveDisparity };
// The counts of skipped stereo measurements.
struct StereoRejections {
  int behind_camera = 0;
  int non_positive_disparity = 0;
  int total() const { return behind_camera + non_positive_disparity; }
};

struct StereoJacobian {
  Vector4d expected;  // g(p_c_check)
  Eigen::Matrix<double, 4, 6> H;
};
// The expected pixels of `landmark` and H at the predicted estimate, or
// kBehindCamera (nothing written). RIEKF and MEKF; the LIEKF is refused
// with std::invalid_argument.
StereoCheck StereoJacobians(FilterKind kind, const SE3d& predicted,
                            const StereoCamera& camera,
                            const Eigen::Vector3d& landmark,
                            StereoJacobian* jacobian);

class Se3Filter {
 public:
  Se3Filter(FilterKind kind, const SE3d& initial, const Matrix6& covariance);

  // One input sample; input_variances: per-sample variances of [omega; v].
  void Predict(const Vector6& u, double dt, const Vector6& input_variances);
  // One position measurement with covariance r.
  void UpdatePosition(const Eigen::Vector3d& y, const Eigen::Matrix3d& r);
  // `count` landmarks measured at one time, each with covariance r.
  void UpdateLandmarks(const Eigen::Vector3d* landmarks,
                       const Eigen::Vector3d* measurements, int count,
                       const Eigen::Matrix3d& r);
  // The same with covariance r[i] for measurement i.
  void UpdateLandmarks(const Eigen::Vector3d* landmarks,
                       const Eigen::Vector3d* measurements, int count,
                       const Eigen::Matrix3d* r);
  // `count` stereo measurements of one time, pixels [u_l v_l u_r v_r] with
  // per-pixel variances; skipped ones are added to *rejections.
  void UpdateStereo(const StereoCamera& camera, const Eigen::Vector3d* landmarks,
                    const Vector4d* pixels, int count,
                    const Vector4d& pixel_variances,
                    StereoRejections* rejections);

  FilterKind kind() const { return kind_; }
  const SE3d& estimate() const { return estimate_; }
  const Matrix6& covariance() const { return covariance_; }

 private:
  // Measurement i has covariance r[i * r_stride] (stride 0: one for all).
  void UpdateLandmarks(const Eigen::Vector3d* landmarks,
                       const Eigen::Vector3d* measurements, int count,
                       const Eigen::Matrix3d* r, int r_stride);
  // The stacked update from sum H_i^T R_i^-1 H_i and sum H_i^T R_i^-1 z_i.
  void Update(const Matrix6& information, const Vector6& weighted_innovation);

  FilterKind kind_;
  SE3d estimate_;
  Matrix6 covariance_;
};

}  // namespace lieslam::filter

#endif  // LIESLAM_FILTER_SE3_FILTER_H_
