// The nominal path both IMU simulators follow (lieslam/imu/simulator.h,
// lieslam/imu/continuous_simulator.h): p(t) = [R sin(a t), R (1 - cos(a t)),
// h sin(b t)], a loop of radius R at R a = 1 m/s with a vertical
// oscillation, and its derivatives.
#ifndef LIESLAM_SRC_IMU_NOMINAL_PATH_H_
#define LIESLAM_SRC_IMU_NOMINAL_PATH_H_

#include <cmath>

#include <Eigen/Core>

namespace lieslam::imu::nominal_path {

constexpr double kRadius = 2.0;     // m
constexpr double kTurnRate = 0.5;   // rad/s, so R a = 1 m/s
constexpr double kHeave = 0.5;      // m
constexpr double kHeaveRate = 0.8;  // rad/s

inline Eigen::Vector3d Position(double t) {
  return {kRadius * std::sin(kTurnRate * t),
          kRadius * (1.0 - std::cos(kTurnRate * t)),
          kHeave * std::sin(kHeaveRate * t)};
}

inline Eigen::Vector3d Velocity(double t) {
  return {kRadius * kTurnRate * std::cos(kTurnRate * t),
          kRadius * kTurnRate * std::sin(kTurnRate * t),
          kHeave * kHeaveRate * std::cos(kHeaveRate * t)};
}

inline Eigen::Vector3d Acceleration(double t) {
  const double a2 = kTurnRate * kTurnRate;
  return {-kRadius * a2 * std::sin(kTurnRate * t),
          kRadius * a2 * std::cos(kTurnRate * t),
          -kHeave * kHeaveRate * kHeaveRate * std::sin(kHeaveRate * t)};
}

}  // namespace lieslam::imu::nominal_path

#endif  // LIESLAM_SRC_IMU_NOMINAL_PATH_H_
