// An extended Kalman filter for the IMU + landmark SLAM problem of thesis
// Chapter 5 (lieslam/imu/dataset.h): the 15-DOF state X in G2 = SE_2(3) x R^3
// x R^3 (attitude, velocity, position, gyro and accelerometer biases) and the
// landmarks seen so far, on the batch's own process model
// (lieslam/models/imu_process_model.h). It is not in the thesis; it is the
// filter the framework gives for this model, used as the batch's start
// (`slam --init=filter` on IMU data, a row of `init-basin`).
//
// Error. e = [Log(X_hat^-1 X); p_1 - p_hat_1; ...] (X = X_hat Exp(e_x): the
// batch's right perturbation; landmarks additive), tangent order
// [phi nu rho beta_g beta_a].
// Propagation. X_hat_k = M(X_hat_{k-1}) and, from X_k = M(X_{k-1}) Exp(w),
// w ~ N(0, Q) (ProcessCovariance), to first order
//   e_k = A e_{k-1} + w,  A = Ad(Xi(X_hat)^-1) B^L + D~
// (F(X Exp(xi)) = F(X) Exp(B^L xi), Xi(b + d) = Xi(b) Exp(D~ d); the
// landmarks are constant, so P_xx = A P_xx A^T + Q, P_xl = A P_xl).
// Measurement. y = C^T (p - r) + nu, nu ~ N(0, s_y^2 1), z = y - y_hat with
// y_hat = C_hat^T (p_hat - r_hat):
//   H_x = [y_hat^x  0  -1  0  0],  H_p = C_hat^T,  M = 1.
// Update over the stacked measurements of one state: W = P H^T,
// S = H W + R, K = W S^-1, d = K z, P = P - K W^T (symmetrized); the
// correction X_hat = X_hat Exp(d_x), p_hat = p_hat + d_p.
// New landmarks. A landmark's first measurement places it, p_hat = r_hat +
// C_hat y, with p - p_hat = G e_x + C_hat nu, G = [-C_hat y^x  0  C_hat  0  0]:
// P_pp = G P_xx G^T + C_hat R C_hat^T, P_p. = G P_x. (that measurement is
// spent on the placement, not used again in the update).
//
// Storage is sized once for every landmark of the problem; the steps work on
// its leading blocks in place (no allocation).
#ifndef LIESLAM_FILTER_IMU_SLAM_FILTER_H_
#define LIESLAM_FILTER_IMU_SLAM_FILTER_H_

#include <vector>

#include <Eigen/Core>

#include "lieslam/imu/batch_slam.h"
#include "lieslam/imu/dataset.h"

namespace lieslam::filter {

// A above at the state before the step.
imu::Matrix15 ImuProcessJacobian(const ExtendedPoseBiasd& state, const imu::ImuInput& u);
// H_x and H_p above, and y_hat, for `landmark` seen from `state`.
struct ImuLandmarkJacobian {
  Eigen::Vector3d expected;
  Eigen::Matrix<double, 3, 15> state;
  Eigen::Matrix3d landmark;
};
ImuLandmarkJacobian ImuLandmarkJacobianOf(const ExtendedPoseBiasd& state,
                                          const Eigen::Vector3d& landmark);

class ImuSlamFilter {
 public:
  // `covariance` of e_x at the start; landmarks 0..num_landmarks-1 unseen;
  // at most `max_measurements` measurements at one state (the workspaces'
  // size). Throws std::invalid_argument for negative counts or a
  // non-positive landmark noise.
  ImuSlamFilter(const ExtendedPoseBiasd& initial, const imu::Matrix15& covariance,
                int num_landmarks, int max_measurements, const imu::ImuNoise& noise,
                const Eigen::Vector3d& gravity);

  void Predict(const imu::ImuInput& u);
  // The measurements of the current state, at most max_measurements (a
  // landmark may be measured more than once); std::invalid_argument for more.
  void Update(const imu::LandmarkMeasurement* measurements, int count);

  // A position fix z = r + C l + nu (lieslam/factors/position_fix_factor.h):
  // H_x = [-C l^, 0, C, 0, 0], the landmarks' columns zero, R its covariance;
  // the same update as above with one 3-row measurement.
  void UpdatePositionFix(const imu::PositionFix& fix);
  const ExtendedPoseBiasd& state() const { return state_; }
  // The 15 x 15 covariance of e_x.
  Eigen::Block<const Eigen::MatrixXd> state_covariance() const {
    return covariance_.topLeftCorner(15, 15);
  }
  bool seen(int landmark) const { return slot_[landmark] >= 0; }
  // The estimate of a seen landmark.
  Eigen::Vector3d landmark(int landmark) const;
  // Error coordinates in use: 15 + 3 x seen landmarks.
  int dimension() const { return dimension_; }

 private:
  void Place(const imu::LandmarkMeasurement& m);
  // After P -= K W^T: symmetrizes P and applies d = correction_ to the state
  // and the landmarks.
  void ApplyCorrection();

  ExtendedPoseBiasd state_;
  imu::ImuNoise noise_;
  Eigen::Vector3d gravity_;
  // slot_[j]: offset of landmark j's error in e, or -1 while unseen.
  std::vector<int> slot_;
  std::vector<Eigen::Vector3d> landmarks_;
  int dimension_ = 15;
  int max_measurements_ = 0;
  Eigen::MatrixXd covariance_;  // the leading dimension_ x dimension_ block
  // Workspaces of the update (3 rows per landmark measured at once).
  Eigen::MatrixXd h_, w_, s_;
  Eigen::VectorXd z_, correction_;
  std::vector<int> used_;
};

// One forward pass over the data from its prior (the covariance of e_x is
// diag(prior sigma^2): X = mean Exp(-eta) has e_x = -eta). The filtered
// states, and every landmark at its estimate at the end of the pass
// (landmarks never measured at the origin, as imu::DeadReckon leaves them).
// The map is the filter's own: no landmark positions are given to it.
// The data's position fixes are used at their states after its landmark
// measurements. With `covariances`, the 15 x 15 covariance of e_x after each
// state's update (right-perturbation tangent).
imu::Estimate RunImuSlamFilter(const imu::Dataset& data,
                               std::vector<imu::Matrix15>* covariances = nullptr);

}  // namespace lieslam::filter

#endif  // LIESLAM_FILTER_IMU_SLAM_FILTER_H_
