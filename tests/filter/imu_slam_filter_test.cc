// The IMU EKF-SLAM (lieslam/filter/imu_slam_filter.h): its A and H against
// central differences of the batch's process model and measurement at random
// states (rotations of random size, near zero and near pi) with non-zero
// inputs and biases; landmark placement; a pass over a simulated run stays
// near the truth, well inside dead reckoning's error, and its start reaches
// the truth-started optimum of the batch.
#include "lieslam/filter/imu_slam_filter.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "lieslam/imu/initialization.h"
#include "lieslam/imu/simulator.h"
#include "testing/central_difference.h"
#include "testing/random_states.h"

namespace lieslam::filter {
namespace {

using imu::Matrix15;
using imu::Vector15;
using testing::CentralDifference;

ExtendedPoseBiasd RandomState(std::mt19937& rng, testing::AngleRegime regime) {
  return testing::RandomElement<ExtendedPoseBiasd>(rng, regime, 1.0);
}

// A: e_k = Log(M(X_hat)^-1 M(X_hat Exp(e))) to first order. Propagated
// values are order one over dt = 0.05: the shared tolerance holds.
TEST(ImuSlamFilter, ProcessJacobianMatchesTheModel) {
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  const Eigen::Vector3d gravity(0, 0, -9.81);
  for (testing::AngleRegime regime : testing::kAllRegimes) {
    const ExtendedPoseBiasd x = RandomState(rng, regime);
    imu::ImuInput u;
    u.dt = 0.05;
    u.gyro = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    u.accel = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) - gravity;
    const ExtendedPoseBiasd next = imu::Propagate(x, u, gravity);
    const auto of_error = [&](const Vector15& e) {
      const ExtendedPoseBiasd moved = x * ExtendedPoseBiasd::Exp(e);
      return Vector15((next.Inverse() * imu::Propagate(moved, u, gravity)).Log());
    };
    SCOPED_TRACE(testing::AngleRegimeName(regime));
    EXPECT_LT((ImuProcessJacobian(x, u) - CentralDifference<15, 15>(of_error))
                  .cwiseAbs()
                  .maxCoeff(),
              testing::kCentralDifferenceTolerance);
  }
}

// H: y(X_hat Exp(e_x), p_hat + e_p) - y_hat to first order.
TEST(ImuSlamFilter, LandmarkJacobianMatchesTheMeasurement) {
  std::mt19937 rng(6);
  std::normal_distribution<double> normal;
  for (testing::AngleRegime regime : testing::kAllRegimes) {
    const ExtendedPoseBiasd x = RandomState(rng, regime);
    const Eigen::Vector3d p(normal(rng), normal(rng), normal(rng));
    const ImuLandmarkJacobian j = ImuLandmarkJacobianOf(x, p);
    const auto of_state = [&](const Vector15& e) {
      return Eigen::Vector3d(ImuLandmarkJacobianOf(x * ExtendedPoseBiasd::Exp(e), p).expected -
                             j.expected);
    };
    const auto of_landmark = [&](const Eigen::Vector3d& d) {
      return Eigen::Vector3d(ImuLandmarkJacobianOf(x, p + d).expected - j.expected);
    };
    SCOPED_TRACE(testing::AngleRegimeName(regime));
    EXPECT_LT((j.state - CentralDifference<3, 15>(of_state)).cwiseAbs().maxCoeff(),
              testing::kCentralDifferenceTolerance);
    EXPECT_LT((j.landmark - CentralDifference<3, 3>(of_landmark)).cwiseAbs().maxCoeff(),
              testing::kCentralDifferenceTolerance);
  }
}

// A first sighting places the landmark at r + C y and grows the error
// coordinates by three; a later one corrects.
TEST(ImuSlamFilter, PlacesNewLandmarksAndUpdatesWithSeenOnes) {
  const ExtendedPoseBiasd x = ExtendedPoseBiasd::Identity();
  imu::ImuNoise noise;
  ImuSlamFilter filter(x, 1e-4 * Matrix15::Identity(), 2, 3, noise,
                       Eigen::Vector3d(0, 0, -9.81));
  const imu::LandmarkMeasurement first[1] = {{0, 1, Eigen::Vector3d(1, 2, 3)}};
  filter.Update(first, 1);
  EXPECT_EQ(filter.dimension(), 18);
  EXPECT_TRUE(filter.seen(1));
  EXPECT_FALSE(filter.seen(0));
  EXPECT_LT((filter.landmark(1) - Eigen::Vector3d(1, 2, 3)).norm(), 1e-15);
  const imu::LandmarkMeasurement again[1] = {{0, 1, Eigen::Vector3d(1.01, 2, 3)}};
  filter.Update(again, 1);
  EXPECT_EQ(filter.dimension(), 18);
  EXPECT_GT((filter.landmark(1) - Eigen::Vector3d(1, 2, 3)).norm(), 1e-4);
  EXPECT_TRUE(filter.state_covariance().allFinite());
  // One landmark measured three times at one state (more than the two
  // landmarks): stacked, within the sized workspaces; a fourth is refused.
  const imu::LandmarkMeasurement thrice[4] = {{0, 1, Eigen::Vector3d(1, 2, 3)},
                                              {0, 1, Eigen::Vector3d(1, 2.01, 3)},
                                              {0, 1, Eigen::Vector3d(1, 2, 2.99)},
                                              {0, 1, Eigen::Vector3d(1, 2, 3)}};
  filter.Update(thrice, 3);
  EXPECT_TRUE(filter.state_covariance().allFinite());
  EXPECT_THROW(filter.Update(thrice, 4), std::invalid_argument);
}

TEST(ImuSlamFilter, APassStaysNearTheTruthAndStartsTheBatchAtItsOptimum) {
  imu::SimulationOptions options;
  options.duration = 10.0;
  options.seed = 4;
  const imu::Dataset data = imu::Simulate(options);
  const imu::Estimate filtered = RunImuSlamFilter(data);
  ASSERT_EQ(filtered.states.size(), static_cast<size_t>(data.num_states()));
  const imu::Estimate dead = imu::Initialize(data);
  double filter_error = 0.0, dead_error = 0.0;
  for (int k = 0; k < data.num_states(); ++k) {
    filter_error = std::max(filter_error, (filtered.states[k].vector(1) -
                                           data.true_states[k].vector(1)).norm());
    dead_error = std::max(dead_error, (dead.states[k].vector(1) -
                                       data.true_states[k].vector(1)).norm());
  }
  EXPECT_LT(filter_error, 0.25 * dead_error);
  EXPECT_LT(filter_error, 0.2);
  imu::InitializationOptions init;
  init.approach = 1;
  StartRun truth_run, filter_run;
  imu::SolveFrom(InitStrategy::kTruth, data, init, &truth_run);
  imu::SolveFrom(InitStrategy::kFilter, data, init, &filter_run);
  EXPECT_TRUE(ReachesOptimum(filter_run.report.final_cost, truth_run.report.final_cost));
}

}  // namespace
}  // namespace lieslam::filter
