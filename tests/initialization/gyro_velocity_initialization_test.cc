// Incremental initialization of the SE(3) gyro-velocity + stereo problem:
// on noise-free simulated data it lands exactly on the truth, with known and
// with estimated landmarks, and runs are deterministic.
#include "lieslam/gyro_velocity/incremental_initialization.h"

#include <gtest/gtest.h>

#include "lieslam/gyro_velocity/simulator.h"

namespace lieslam::gyro_velocity {
namespace {

double Distance(const Trajectory& a, const Trajectory& b) {
  double distance = 0.0;
  for (size_t k = 0; k < a.poses.size(); ++k) {
    distance = std::max(
        distance, (a.poses[k].Inverse() * b.poses[k]).Log().cwiseAbs().maxCoeff());
  }
  for (size_t j = 0; j < a.landmarks.size(); ++j) {
    distance = std::max(distance,
                        (a.landmarks[j] - b.landmarks[j]).cwiseAbs().maxCoeff());
  }
  return distance;
}

Dataset Scenario(double noise_scale) {
  SimulationOptions scenario;
  scenario.duration = 4.0;
  scenario.noise_scale = noise_scale;
  return Simulate(scenario);
}

TEST(GyroVelocityIncrementalInitialization, NoiseFreeDataLandsOnTheTruth) {
  const Dataset data = Scenario(0.0);
  for (LandmarkMode landmarks : {LandmarkMode::kKnown, LandmarkMode::kEstimated}) {
    SlamOptions options;
    options.landmarks = landmarks;
    int windows = 0;
    const Trajectory start =
        InitializeIncrementally(data, options, ParseWindowLength("1s"), &windows);
    EXPECT_GE(windows, 4);
    Trajectory truth;
    truth.poses = data.true_poses;
    truth.landmarks = data.known_landmarks;
    // Exact inputs and pixels: dead reckoning and triangulation are exact up
    // to the rounding of ~64 propagations.
    EXPECT_LT(Distance(start, truth), 1e-9);
  }
}

TEST(GyroVelocityIncrementalInitialization, IsDeterministic) {
  const Dataset data = Scenario(1.0);
  SlamOptions options;
  options.landmarks = LandmarkMode::kEstimated;
  const Trajectory a =
      InitializeIncrementally(data, options, ParseWindowLength("10"), nullptr);
  const Trajectory b =
      InitializeIncrementally(data, options, ParseWindowLength("10"), nullptr);
  EXPECT_EQ(Distance(a, b), 0.0);
}

}  // namespace
}  // namespace lieslam::gyro_velocity
