#include "lieslam/filter/simulator.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "lieslam/filter/se3_bias_filter.h"
#include "lieslam/lie/rotation_math.h"
#include "lieslam/models/simulation_length.h"
#include "src/models/random_streams.h"

namespace lieslam::filter {
namespace {

using rotation::LogQuaternion;

constexpr double kRoll = 0.1;          // rad
constexpr double kYawRate = 0.2;       // rad/s
constexpr double kPitchAmplitude = 0.25;  // rad
constexpr double kPitchPeriod = 15.7;  // s
constexpr double kLandmarkRadius = 8.0;   // m
constexpr double kLandmarkHeight = 1.5;   // m

// The true input at time t: body angular velocity of the Euler angles
// (psi = kYawRate t, theta = kPitchAmplitude sin(2 pi t / kPitchPeriod),
// roll constant) and the body velocity [1 0 0]:
//   omega_b = Rx^T (Ry^T [0 0 psi_dot] + [0 theta_dot 0]).
Vector6 TrueInput(double t) {
  const double w = 2 * M_PI / kPitchPeriod;
  const double theta = kPitchAmplitude * std::sin(w * t);
  const double theta_dot = kPitchAmplitude * w * std::cos(w * t);
  const Eigen::Matrix3d rx =
      Eigen::AngleAxisd(kRoll, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d ry =
      Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Vector6 u;
  u.head<3>() = rx.transpose() * (ry.transpose() * Eigen::Vector3d(0, 0, kYawRate) +
                                  Eigen::Vector3d(0, theta_dot, 0));
  u.tail<3>() = Eigen::Vector3d(1, 0, 0);
  return u;
}

// Appends the thesis's attitude error |Log(C_hat^T C)|, the position error
// |r - r_hat| and the NEES of one state to *run.
void RecordErrors(const SE3d& estimate, const SE3d& truth, double nees, FilterRun* run) {
  run->estimates.push_back(estimate);
  run->attitude_errors.push_back(
      LogQuaternion(Eigen::Quaterniond(estimate.quaternion().conjugate() *
                                       truth.quaternion()))
          .norm());
  run->position_errors.push_back((truth.vector(0) - estimate.vector(0)).norm());
  run->nees.push_back(nees);
}

// The RMSEs of the recorded errors.
void SetRmse(FilterRun* run) {
  const auto rms = [](const std::vector<double>& errors) {
    double sum = 0.0;
    for (double e : errors) sum += e * e;
    return std::sqrt(sum / errors.size());
  };
  run->attitude_rmse = rms(run->attitude_errors);
  run->position_rmse = rms(run->position_errors);
}

}  // namespace

Scenario Simulate(const ScenarioOptions& o) {
  const double stride = o.input_rate / o.correction_rate;
  if (!(o.duration > 0) || !(o.input_rate > 0) || !(o.correction_rate > 0) ||
      std::abs(stride - std::round(stride)) > 1e-9 || o.num_landmarks < 0 ||
      !(o.sigma_gyro >= 0) || !(o.sigma_velocity >= 0) ||
      !(o.sigma_measurement > 0) || !(o.sigma_gyro_bias >= 0)) {
    throw std::invalid_argument(
        "filter scenario: need positive duration and rates, a correction rate "
        "dividing the input rate, non-negative input noise and a positive "
        "measurement noise");
  }
  const int steps = SimulatedSteps(o.duration, o.input_rate, "filter scenario");
  Scenario s;
  s.dt = 1.0 / o.input_rate;
  s.correction_stride = static_cast<int>(std::round(stride));
  s.input_variances << Eigen::Vector3d::Constant(o.sigma_gyro * o.sigma_gyro),
      Eigen::Vector3d::Constant(o.sigma_velocity * o.sigma_velocity);
  s.measurement_variance = o.sigma_measurement * o.sigma_measurement;
  s.bias_variance = o.sigma_gyro_bias * o.sigma_gyro_bias;
  // The circle's centre: the yaw turns left about z, starting along x.
  const Eigen::Vector3d centre(0, 1 / kYawRate, 0);
  for (int i = 0; i < o.num_landmarks; ++i) {
    const double a = 2 * M_PI * i / o.num_landmarks;
    s.landmarks.push_back(centre + Eigen::Vector3d(kLandmarkRadius * std::cos(a),
                                                   kLandmarkRadius * std::sin(a),
                                                   i % 2 == 0 ? kLandmarkHeight
                                                              : -kLandmarkHeight));
  }
  std::mt19937_64 input_noise = Stream(o.seed, 0);
  std::mt19937_64 measurement_noise = Stream(o.seed, 1);
  std::mt19937_64 bias_noise = Stream(o.seed, 2);
  std::normal_distribution<double> normal(0.0, 1.0);
  s.truth.push_back(SE3d::Exp(
      (Vector6() << kRoll, 0, 0, 0, 0, 0).finished()));
  s.gyro_biases.push_back(Eigen::Vector3d::Zero());
  for (int k = 0; k < steps; ++k) {
    const Vector6 u = TrueInput(k * s.dt);
    s.truth.push_back(s.truth.back() * SE3d::Exp(s.dt * u));
    Vector6 w;
    w.head<3>() = o.sigma_gyro * Normal3(input_noise, normal);
    w.tail<3>() = o.sigma_velocity * Normal3(input_noise, normal);
    Vector6 measured = u - w;
    measured.head<3>() -= s.gyro_biases.back();
    s.inputs.push_back(measured);
    const Eigen::Vector3d walk =
        o.sigma_gyro_bias > 0 ? Eigen::Vector3d(s.dt * o.sigma_gyro_bias *
                                                Normal3(bias_noise, normal))
                              : Eigen::Vector3d::Zero();
    s.gyro_biases.push_back(s.gyro_biases.back() + walk);
    if ((k + 1) % s.correction_stride == 0) {
      const SE3d& x = s.truth.back();
      s.positions.push_back(x.vector(0) +
                            o.sigma_measurement * Normal3(measurement_noise, normal));
      std::vector<Eigen::Vector3d> seen;
      for (const Eigen::Vector3d& p : s.landmarks) {
        seen.push_back(x.rotation().transpose() * (p - x.vector(0)) +
                       o.sigma_measurement * Normal3(measurement_noise, normal));
      }
      s.landmark_measurements.push_back(seen);
    }
  }
  return s;
}

FilterRun RunFilter(const Scenario& s, const FilterRunOptions& o) {
  if (o.measurement != Measurement::kPosition &&
      o.measurement != Measurement::kLandmarks) {
    throw std::invalid_argument(
        "RunFilter takes position or landmark measurements; the stereo "
        "filters run on gyro_velocity logs");
  }
  if (o.measurement == Measurement::kPosition &&
      o.kind == FilterKind::kRightInvariant) {
    throw std::invalid_argument("the RIEKF takes landmark measurements");
  }
  if (o.measurement == Measurement::kLandmarks &&
      o.kind == FilterKind::kLeftInvariant) {
    throw std::invalid_argument("the LIEKF takes position measurements");
  }
  Se3Filter filter(o.kind,
                   EstimateWithError(o.initial_error_kind, s.truth[0], o.initial_error),
                   o.initial_covariance);
  const Eigen::Matrix3d r = s.measurement_variance * Eigen::Matrix3d::Identity();
  FilterRun run;
  for (size_t k = 0; k < s.truth.size(); ++k) {
    if (k > 0) {
      filter.Predict(s.inputs[k - 1], s.dt, s.input_variances);
      if (k % s.correction_stride == 0) {
        const size_t c = k / s.correction_stride - 1;
        if (o.measurement == Measurement::kPosition) {
          filter.UpdatePosition(s.positions[c], r);
        } else {
          filter.UpdateLandmarks(s.landmarks.data(),
                                 s.landmark_measurements[c].data(),
                                 static_cast<int>(s.landmarks.size()), r);
        }
      }
    }
    const Vector6 e = ErrorOf(o.kind, filter.estimate(), s.truth[k]);
    RecordErrors(filter.estimate(), s.truth[k], e.dot(filter.covariance().llt().solve(e)),
                 &run);
  }
  SetRmse(&run);
  return run;
}

FilterRun RunBiasFilter(const Scenario& s, const BiasFilterRunOptions& o) {
  const BiasedPose truth_0{s.truth[0], s.gyro_biases[0]};
  Se3BiasFilter filter(o.kind,
                       BiasEstimateWithError(o.initial_error_kind, truth_0,
                                             o.initial_error),
                       o.initial_covariance);
  const Eigen::Matrix3d r = s.measurement_variance * Eigen::Matrix3d::Identity();
  Vector9 variances;
  variances << s.input_variances, Eigen::Vector3d::Constant(s.bias_variance);
  FilterRun run;
  for (size_t k = 0; k < s.truth.size(); ++k) {
    if (k > 0) {
      filter.Predict(s.inputs[k - 1], s.dt, variances);
      if (k % s.correction_stride == 0) {
        const size_t c = k / s.correction_stride - 1;
        filter.UpdateLandmarks(s.landmarks.data(), s.landmark_measurements[c].data(),
                               static_cast<int>(s.landmarks.size()), r);
      }
    }
    const BiasedPose& x = filter.estimate();
    const BiasedPose truth{s.truth[k], s.gyro_biases[k]};
    const Vector9 e = BiasErrorOf(o.kind, x, truth);
    run.gyro_bias_errors.push_back((truth.gyro_bias - x.gyro_bias).norm());
    RecordErrors(x.pose, truth.pose, e.dot(filter.covariance().llt().solve(e)), &run);
  }
  SetRmse(&run);
  return run;
}

}  // namespace lieslam::filter
