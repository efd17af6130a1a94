// The simulated scenario of thesis Section 4.1.5.1 for the SE(3) filters
// (lieslam/filter/se3_filter.h), and one filter run over it.
//
// Trajectory (the shape of Figure 4.3, chosen to match its description):
// body velocity [1 0 0] m/s (constant speed 1 m/s along the body x axis);
// attitude C = Rz(psi) Ry(theta) Rx(roll) with constant roll 0.1 rad, yaw
// rate 0.2 rad/s (one turn of a 5 m radius in 10 pi = 31.4 s, "slightly over
// 30 s") and pitch theta = 0.25 sin(2 pi t / 15.7) (two climbs and descents);
// the body angular velocity is that of these Euler angles. The truth is
// integrated with the filters' own discrete model T_k = T_{k-1} Exp(dt u(t_{k-1}))
// at the input rate (100 Hz), so the model is exact up to the noise; the
// measured input is u - w, w ~ N(0, diag(s_gyro^2 1, s_velocity^2 1)) per
// sample. Corrections at 10 Hz: the position y = r + v and every landmark
// y_i = C^T (p_i - r) + v, v ~ N(0, s_measurement^2 1); the landmarks sit on
// a ring of radius 8 m around the circle's centre at heights +-1.5 m, all
// visible at all times.
#ifndef LIESLAM_FILTER_SIMULATOR_H_
#define LIESLAM_FILTER_SIMULATOR_H_

#include <cstdint>
#include <vector>

#include "lieslam/filter/se3_filter.h"

namespace lieslam::filter {

struct ScenarioOptions {
  double duration = 31.4;       // s
  double input_rate = 100.0;    // Hz
  double correction_rate = 10.0;  // Hz; divides input_rate
  int num_landmarks = 10;
  double sigma_gyro = 0.05;         // rad/s per sample
  double sigma_velocity = 0.05;     // m/s per sample
  double sigma_measurement = 0.05;  // m
  // Gyro-bias random walk (Section 4.3): beta_k = beta_{k-1} + dt w3,
  // w3 ~ N(0, s_bias^2 1) per sample, beta_0 = 0; the gyro then measures
  // omega - beta - w1. 0: no bias (the Section 4.1 scenario).
  double sigma_gyro_bias = 0.0;  // rad/s^2 per sample
  std::uint64_t seed = 1;
};

struct Scenario {
  double dt = 0.01;
  // inputs[k] (measured) drives state k to k + 1; truth has one more entry.
  std::vector<Vector6> inputs;
  std::vector<SE3d> truth;
  // Every correction_stride-th state (from state correction_stride) has a
  // position and a landmark measurement set.
  int correction_stride = 10;
  std::vector<Eigen::Vector3d> positions;               // per correction
  std::vector<std::vector<Eigen::Vector3d>> landmark_measurements;
  std::vector<Eigen::Vector3d> landmarks;
  // The true gyro bias at every state (zero without a bias walk).
  std::vector<Eigen::Vector3d> gyro_biases;
  Vector6 input_variances = Vector6::Ones();
  double bias_variance = 0.0;  // of w3, per sample
  double measurement_variance = 1.0;
};

// Throws std::invalid_argument for inconsistent options.
Scenario Simulate(const ScenarioOptions& options);

// kStereoPixels and kPseudoLandmarks are the measurements of the stereo
// filters (lieslam/filter/stereo_filter.h), named here for the studies;
// RunFilter takes only kPosition and kLandmarks.
enum class Measurement { kPosition, kLandmarks, kStereoPixels, kPseudoLandmarks };

struct FilterRunOptions {
  FilterKind kind = FilterKind::kLeftInvariant;
  Measurement measurement = Measurement::kPosition;
  Matrix6 initial_covariance = Matrix6::Identity();
  // The initial estimate is EstimateWithError(initial_error_kind, truth_0,
  // initial_error): the filter's own error definition, or the MEKF's.
  FilterKind initial_error_kind = FilterKind::kLeftInvariant;
  Vector6 initial_error = Vector6::Zero();
};

struct FilterRun {
  std::vector<SE3d> estimates;  // one per state
  // Per state: |Log(C_hat^T C)| (rad) and |r - r_hat| (m), the thesis's
  // metrics, and the NEES e^T P^-1 e in the filter's own error.
  std::vector<double> attitude_errors;
  std::vector<double> position_errors;
  std::vector<double> nees;
  // Bias runs only: |beta - beta_hat| (rad/s) per state.
  std::vector<double> gyro_bias_errors;
  double attitude_rmse = 0.0;
  double position_rmse = 0.0;
};

FilterRun RunFilter(const Scenario& scenario, const FilterRunOptions& options);

// The bias filters (lieslam/filter/se3_bias_filter.h) on the landmarks:
// kind kRightInvariant (the RIEKF on G1) or kMultiplicative; the initial
// estimate from a 9-error in initial_error_kind's definition against
// (truth_0, beta_0). NEES over the 9 errors.
struct BiasFilterRunOptions {
  FilterKind kind = FilterKind::kRightInvariant;
  Eigen::Matrix<double, 9, 9> initial_covariance =
      Eigen::Matrix<double, 9, 9>::Identity();
  FilterKind initial_error_kind = FilterKind::kRightInvariant;
  Eigen::Matrix<double, 9, 1> initial_error = Eigen::Matrix<double, 9, 1>::Zero();
};
FilterRun RunBiasFilter(const Scenario& scenario,
                        const BiasFilterRunOptions& options);

}  // namespace lieslam::filter

#endif  // LIESLAM_FILTER_SIMULATOR_H_
