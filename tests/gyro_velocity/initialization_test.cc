// The starts of the SE(3) gyro-velocity + stereo problem. Incremental
// initialization: on noise-free simulated data it lands exactly on the
// truth, with known and with estimated landmarks, also with lagged windows;
// a lag covering every window is the prefix-wide solve; runs are
// deterministic. The start policies: a start with points behind their
// cameras is replaced by the relative-landmark solution, one that has none is
// kept; the filter start reaches the truth-started optimum; the multi-start
// keeps the lowest final cost and solves from the truth when asked.
#include "lieslam/gyro_velocity/initialization.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "lieslam/gyro_velocity/simulator.h"

namespace lieslam::gyro_velocity {
namespace {

double Distance(const Estimate& a, const Estimate& b) {
  double distance = 0.0;
  for (size_t k = 0; k < a.states.size(); ++k) {
    distance = std::max(
        distance, (a.states[k].Inverse() * b.states[k]).Log().cwiseAbs().maxCoeff());
  }
  for (size_t j = 0; j < a.landmarks.size(); ++j) {
    distance = std::max(distance,
                        (a.landmarks[j] - b.landmarks[j]).cwiseAbs().maxCoeff());
  }
  return distance;
}

InitializationOptions Incremental(const ProblemOptions& problem,
                                  const WindowLength& window, int lag) {
  InitializationOptions options;
  options.problem = problem;
  options.incremental.window = window;
  options.incremental.window_lag = lag;
  return options;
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
    ProblemOptions options;
    options.landmarks = landmarks;
    int windows = 0;
    const Estimate start =
        InitializeIncrementally(data, Incremental(options, ParseWindowLength("1s"), kAllWindows), &windows);
    EXPECT_GE(windows, 4);
    Estimate truth;
    truth.states = data.true_poses;
    truth.landmarks = data.known_landmarks;
    // Exact inputs and pixels: dead reckoning and triangulation are exact up
    // to the rounding of ~64 propagations.
    EXPECT_LT(Distance(start, truth), 1e-9);
  }
}

TEST(GyroVelocityIncrementalInitialization, LaggedWindowsKeepNoiseFreeDataOnTheTruth) {
  const Dataset data = Scenario(0.0);
  ProblemOptions options;
  options.landmarks = LandmarkMode::kEstimated;
  Estimate truth;
  truth.states = data.true_poses;
  truth.landmarks = data.known_landmarks;
  for (int lag : {0, 1}) {
    const Estimate start = InitializeIncrementally(data, Incremental(options, ParseWindowLength("1s"), lag), nullptr);
    EXPECT_LT(Distance(start, truth), 1e-9) << lag;
  }
}

TEST(GyroVelocityIncrementalInitialization, ALagCoveringEveryWindowFreesThePrefix) {
  // 4 s in 1 s windows: at most three earlier windows in a solve.
  const Dataset data = Scenario(1.0);
  ProblemOptions options;
  options.landmarks = LandmarkMode::kEstimated;
  const WindowLength length = ParseWindowLength("1s");
  const Estimate all =
      InitializeIncrementally(data, Incremental(options, length, kAllWindows), nullptr);
  const Estimate lag3 = InitializeIncrementally(data, Incremental(options, length, 3), nullptr);
  EXPECT_EQ(Distance(all, lag3), 0.0);
  const Estimate lag0 = InitializeIncrementally(data, Incremental(options, length, 0), nullptr);
  EXPECT_GT(Distance(all, lag0), 0.0);
  // The lagged start is a start: close to the prefix-wide one on this short run.
  EXPECT_LT(Distance(all, lag0), 0.1);
}

TEST(GyroVelocityIncrementalInitialization, IsDeterministic) {
  const Dataset data = Scenario(1.0);
  ProblemOptions options;
  options.landmarks = LandmarkMode::kEstimated;
  const Estimate a =
      InitializeIncrementally(data, Incremental(options, ParseWindowLength("10"), kAllWindows), nullptr);
  const Estimate b =
      InitializeIncrementally(data, Incremental(options, ParseWindowLength("10"), kAllWindows), nullptr);
  EXPECT_EQ(Distance(a, b), 0.0);
}

TEST(StartInFrontOfCameras, KeepsAStartWithEveryPointInFront) {
  const Dataset data = Scenario(0.0);
  InitializationOptions options;
  const Estimate start = DeadReckon(data, options.problem);
  ASSERT_EQ(CountBehindCamera(data, options.problem, start), 0);
  std::string note;
  const Estimate kept = StartInFrontOfCameras(data, options, start, &note);
  EXPECT_EQ(Distance(kept, start), 0.0);
  EXPECT_TRUE(note.empty());
}

TEST(StartInFrontOfCameras, MovesAStartWithPointsBehindItsCameras) {
  const Dataset data = Scenario(1.0);
  InitializationOptions options;
  Estimate start = DeadReckon(data, options.problem);
  // Turn every pose half a turn about an axis across the camera's optical
  // axis: the landmarks ahead of the camera are now behind it.
  const Eigen::Vector3d optical =
      data.camera.camera_in_vehicle.rotation() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d across =
      optical.cross(Eigen::Vector3d::UnitX()).norm() > 0.5
          ? optical.cross(Eigen::Vector3d::UnitX()).normalized()
          : optical.cross(Eigen::Vector3d::UnitY()).normalized();
  Vector6d half_turn = Vector6d::Zero();
  half_turn.head<3>() = M_PI * across;
  for (SE3d& pose : start.states) pose = pose * SE3d::Exp(half_turn);
  const int behind = CountBehindCamera(data, options.problem, start);
  ASSERT_GT(behind, 0);
  std::string note;
  const Estimate moved = StartInFrontOfCameras(data, options, start, &note);
  EXPECT_NE(note.find("start: " + std::to_string(behind) +
                      " stereo measurements behind their camera"),
            std::string::npos)
      << note;
  EXPECT_LT(CountBehindCamera(data, options.problem, moved), behind);
}

TEST(SolveFromStarts, KeepsTheLowestFinalCostAndSolvesFromTheTruth) {
  const Dataset data = Scenario(1.0);
  InitializationOptions options;
  options.problem.landmarks = LandmarkMode::kEstimated;
  const Comparison c = SolveFromStarts(
      {std::begin(kTruthFreeStrategies), std::end(kTruthFreeStrategies)}, data,
      options, true);
  ASSERT_EQ(c.starts.runs.size(), 3u);
  EXPECT_EQ(c.starts.runs[0].strategy, InitStrategy::kDeadReckoning);
  EXPECT_EQ(c.starts.runs[1].strategy, InitStrategy::kIncremental);
  EXPECT_EQ(c.starts.runs[2].strategy, InitStrategy::kFilter);
  EXPECT_GT(c.starts.runs[1].windows, 0);
  for (const StartRun& run : c.starts.runs) {
    EXPECT_LE(c.starts.solution.report.final_cost, run.report.final_cost);
    EXPECT_GT(run.accuracy.position_rmse, 0.0);
  }
  ASSERT_TRUE(c.starts.solution.problem != nullptr);
  EXPECT_EQ(c.starts.solution.estimate.states.size(),
            static_cast<size_t>(data.num_poses()));
  ASSERT_TRUE(c.truth.has_value());
  EXPECT_TRUE(ReachesOptimum(c.starts.solution.report.final_cost,
                             c.truth->report.final_cost));
}

// The filter start: the filtered poses and, with estimated landmarks, the
// landmarks triangulated through them; it reaches the truth-started optimum
// without ground truth, and needs the surveyed landmarks as its map.
TEST(FilterStart, ReachesTheTruthStartedOptimumWithoutGroundTruth) {
  Dataset data = Scenario(1.0);
  for (LandmarkMode landmarks : {LandmarkMode::kKnown, LandmarkMode::kEstimated}) {
    InitializationOptions options;
    options.problem.landmarks = landmarks;
    StartRun truth_run, filter_run;
    const Solution truth = SolveFrom(InitStrategy::kTruth, data, options, &truth_run);
    Dataset without_truth = data;
    without_truth.true_poses.clear();
    const Solution filtered =
        SolveFrom(InitStrategy::kFilter, without_truth, options, &filter_run);
    EXPECT_GT(filter_run.init_time, 0.0);
    EXPECT_TRUE(ReachesOptimum(filtered.report.final_cost, truth.report.final_cost))
        << filtered.report.final_cost << " vs " << truth.report.final_cost;
  }
  data.known_landmarks.clear();
  InitializationOptions estimated;
  estimated.problem.landmarks = LandmarkMode::kEstimated;
  StartRun run;
  EXPECT_THROW(InitialEstimate(InitStrategy::kFilter, data, estimated, &run),
               std::invalid_argument);
}

TEST(StartsOf, CompareLeavesOutTheFilterWithoutSurveyedLandmarks) {
  Dataset data = Scenario(1.0);
  EXPECT_EQ(StartsOf(InitStrategy::kCompare, data).size(), 3u);
  EXPECT_EQ(StartsOf(InitStrategy::kFilter, data),
            std::vector<InitStrategy>{InitStrategy::kFilter});
  data.known_landmarks.clear();
  EXPECT_EQ(StartsOf(InitStrategy::kCompare, data),
            (std::vector<InitStrategy>{InitStrategy::kDeadReckoning,
                                       InitStrategy::kIncremental}));
}

TEST(SolveFromStarts, RefusesTheTruthStartWithoutGroundTruth) {
  Dataset data = Scenario(1.0);
  data.true_poses.clear();
  StartRun run;
  EXPECT_THROW(InitialEstimate(InitStrategy::kTruth, data,
                               InitializationOptions(), &run),
               std::invalid_argument);
  EXPECT_THROW(InitialEstimate(InitStrategy::kChordal, data,
                               InitializationOptions(), &run),
               std::invalid_argument);
}

}  // namespace
}  // namespace lieslam::gyro_velocity
