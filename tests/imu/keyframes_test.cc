// Keyframe SLAM (lieslam/imu/keyframes.h): schedules and their bad forms,
// the keyframe selection, exact recovery of noise-free data whose truth
// follows the preintegrated model, the left- and right-invariant errors
// reaching one optimum, and re-integration.
#include <cmath>
#include <iterator>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "lieslam/imu/keyframes.h"
#include "lieslam/imu/continuous_simulator.h"
#include "lieslam/imu/simulator.h"

namespace lieslam::imu {
namespace {

TEST(KeyframeSchedule, ParsesAndRefuses) {
  EXPECT_EQ(ParseKeyframeSchedule("every:10").every, 10);
  EXPECT_EQ(ParseKeyframeSchedule("dt:0.25").interval, 0.25);
  EXPECT_EQ(ParseKeyframeSchedule("measurements").kind,
            KeyframeSchedule::Kind::kMeasurements);
  for (const char* bad : {"", "every", "every:", "every:0", "every:1", "every:-3",
                          "every:2.5", "dt:", "dt:0", "dt:-1", "dt:nan",
                          "dt:inf", "dt:1x", "often", "measurement"}) {
    EXPECT_THROW(ParseKeyframeSchedule(bad), std::invalid_argument) << bad;
  }
  EXPECT_EQ(KeyframeScheduleName(ParseKeyframeSchedule("dt:0.5")), "dt:0.5");
}

SimulationOptions ShortRun(double noise_scale) {
  SimulationOptions options;
  options.duration = 4.0;
  options.noise_scale = noise_scale;
  options.seed = 5;
  return options;
}

TEST(KeyframeSelection, SchedulesAndMeasurementStates) {
  Dataset data = Simulate(ShortRun(1.0));  // 100 Hz, measurements at 10 Hz
  const std::vector<int> every = SelectKeyframes(data, ParseKeyframeSchedule("every:10"));
  ASSERT_EQ(every.size(), 41u);
  for (size_t i = 0; i < every.size(); ++i) EXPECT_EQ(every[i], 10 * static_cast<int>(i));
  EXPECT_EQ(SelectKeyframes(data, ParseKeyframeSchedule("dt:0.1")), every);
  EXPECT_EQ(SelectKeyframes(data, ParseKeyframeSchedule("measurements")), every);
  // A measurement off the schedule adds its state; the last state is kept.
  data.measurements.insert(data.measurements.begin() + 1,
                           LandmarkMeasurement{5, 0, Eigen::Vector3d::Zero()});
  const std::vector<int> with_extra =
      SelectKeyframes(data, ParseKeyframeSchedule("every:30"));
  EXPECT_TRUE(std::count(with_extra.begin(), with_extra.end(), 5) == 1);
  EXPECT_EQ(with_extra.back(), data.num_states() - 1);
  EXPECT_THROW(SelectKeyframes(data, ParseKeyframeSchedule("dt:0.005")),
               std::invalid_argument);
  // Every interval holds two samples: a scheduled keyframe next to a
  // measurement state (7 before 8) or the last state (399 before 400)
  // gives way.
  Dataset fresh = Simulate(ShortRun(1.0));
  fresh.measurements.insert(fresh.measurements.begin() + 1,
                            LandmarkMeasurement{8, 0, Eigen::Vector3d::Zero()});
  const std::vector<int> spaced =
      SelectKeyframes(fresh, ParseKeyframeSchedule("every:7"));
  for (size_t i = 1; i < spaced.size(); ++i) {
    EXPECT_GE(spaced[i] - spaced[i - 1], 2) << spaced[i];
  }
  EXPECT_EQ(std::count(spaced.begin(), spaced.end(), 7), 0);
  EXPECT_EQ(std::count(spaced.begin(), spaced.end(), 8), 1);
  EXPECT_EQ(std::count(spaced.begin(), spaced.end(), 399), 0);
  EXPECT_EQ(spaced.back(), 400);
}

TEST(KeyframeSelection, RefusesMeasurementsOneSampleApart) {
  Dataset data = Simulate(ShortRun(1.0));
  data.measurements.insert(data.measurements.begin() + 1,
                           LandmarkMeasurement{1, 0, Eigen::Vector3d::Zero()});
  EXPECT_THROW(SelectKeyframes(data, ParseKeyframeSchedule("every:10")),
               std::invalid_argument);
}

TEST(KeyframeSlam, ThreadsGiveTheSameProblem) {
  const Dataset data = Simulate(ShortRun(1.0));
  KeyframeOptions one;
  KeyframeOptions two = one;
  two.threads = 2;
  KeyframeProblem a(data, one);
  KeyframeProblem b(data, two);
  double cost_a = 0.0, cost_b = 0.0;
  a.problem().Evaluate(ceres::Problem::EvaluateOptions(), &cost_a, nullptr,
                       nullptr, nullptr);
  b.problem().Evaluate(ceres::Problem::EvaluateOptions(), &cost_b, nullptr,
                       nullptr, nullptr);
  EXPECT_EQ(cost_a, cost_b);
}

// Noise-free data whose truth follows the preintegrated model exactly: the
// thesis simulator's inputs, the truth re-integrated sample by sample with
// the exact per-sample motion, the measurements recomputed from it.
Dataset ExactNoiseFree() {
  Dataset data = Simulate(ShortRun(0.0));
  data.noise_density = ImuNoiseDensity{5e-3, 5e-3, 5e-4, 5e-4};
  const ExtendedPoseBiasd x0 = data.true_states[0];
  for (size_t k = 0; k < data.inputs.size(); ++k) {
    ImuPreintegration p(x0.bias(epb::kGyro), x0.bias(epb::kAccel),
                        *data.noise_density);
    p.Integrate(data.inputs[k]);
    data.true_states[k + 1] = p.Predict(data.true_states[k], data.gravity);
  }
  for (LandmarkMeasurement& m : data.measurements) {
    const ExtendedPoseBiasd& x = data.true_states[m.state];
    m.position = x.rotation().transpose() *
                 (data.true_landmarks[m.landmark] - x.vector(epb::kPosition));
  }
  data.prior.mean = x0;
  return data;
}

TEST(KeyframeSlam, RecoversNoiseFreeTruthInEveryFormulation) {
  const Dataset data = ExactNoiseFree();
  SolveOptions solve;
  solve.solver = SolverKind::kGaussNewton;
  for (int approach = 1; approach <= kNumApproaches; ++approach) {
    for (const char* error : {"left", "right", "forster"}) {
      KeyframeOptions options;
      options.approach = approach;
      options.schedule = ParseKeyframeSchedule("every:10");
      options.error = ParsePreintegratedError(error);
      const KeyframeSolution s = SolveKeyframes(data, options, solve);
      const Accuracy& a = s.solution.accuracy;
      // Forster's sums are first order in each 10 ms sample (rotation held
      // at the sample's start): about 1e-4 m/s of velocity error per 0.1 s
      // keyframe at these rates; the invariant forms are exact to rounding.
      const bool forster = std::string(error) == "forster";
      EXPECT_LT(a.position_rmse, forster ? 2e-2 : 1e-7)
          << "approach " << approach << " " << error;
      EXPECT_LT(a.attitude_rmse_deg, forster ? 0.1 : 1e-6)
          << "approach " << approach << " " << error;
    }
  }
}

TEST(KeyframeSlam, InvariantErrorsReachOneOptimum) {
  const Dataset data = Simulate(ShortRun(1.0));
  SolveOptions solve;
  solve.solver = SolverKind::kGaussNewton;
  KeyframeOptions left;
  left.approach = 1;
  left.max_reintegration_rounds = 0;  // the same factors on both sides
  KeyframeOptions right = left;
  right.approach = 3;
  const KeyframeSolution a = SolveKeyframes(data, left, solve);
  const KeyframeSolution b = SolveKeyframes(data, right, solve);
  EXPECT_EQ(a.error, PreintegratedError::kLeftInvariant);
  EXPECT_EQ(b.error, PreintegratedError::kRightInvariant);
  ASSERT_TRUE(a.solution.report.converged && b.solution.report.converged);
  EXPECT_NEAR(a.solution.report.final_cost, b.solution.report.final_cost,
              1e-6 * a.solution.report.final_cost);
  EXPECT_LT(EstimateDistance(a.solution.estimate, b.solution.estimate), 1e-5);
}

TEST(KeyframeSlam, ReintegratesWhenTheBiasMovesFar) {
  Dataset data = Simulate(ShortRun(1.0));
  // A prior gyro bias far from the truth: the solve moves it by ~0.26 rad/s,
  // a rotation correction of 0.026 rad per 0.1 s interval whose neglected
  // square (3e-4 rad) exceeds a tenth of the interval's 1.6e-3 rad sigma.
  data.prior.mean.bias(epb::kGyro) += Eigen::Vector3d(0.15, -0.15, 0.15);
  data.prior.sigma.tail<6>().setConstant(1.0);
  SolveOptions solve;
  solve.solver = SolverKind::kGaussNewton;
  KeyframeOptions options;
  const KeyframeSolution s = SolveKeyframes(data, options, solve);
  EXPECT_GT(s.reintegrated_intervals, 0);
  EXPECT_GE(s.solves, 2);
  EXPECT_TRUE(s.solution.report.converged);
}

// The accelerometer bias enters the motion linearly at a fixed rotation:
// however far it moves, the first-order correction stays exact.
TEST(KeyframeSlam, AnAccelerometerBiasAloneNeedsNoReintegration) {
  std::mt19937 rng(3);
  ImuPreintegration p(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                      ImuNoiseDensity{5e-3, 5e-3, 5e-4, 5e-4});
  for (int k = 0; k < 20; ++k) {
    ImuInput u;
    u.dt = 0.005;
    u.gyro = Eigen::Vector3d(0.3, -0.2, 1.0);
    u.accel = Eigen::Vector3d(0.5, 0.1, 9.81);
    p.Integrate(u);
  }
  EXPECT_FALSE(p.NeedsReintegration(Eigen::Vector3d::Zero(),
                                    Eigen::Vector3d(1.0, -1.0, 1.0)));
  EXPECT_TRUE(p.NeedsReintegration(Eigen::Vector3d(0.2, 0.0, 0.0),
                                   Eigen::Vector3d::Zero()));
}

TEST(KeyframeSlam, RefusesBadSamples) {
  Dataset data = Simulate(ShortRun(1.0));
  data.inputs[7].dt = 0.0;
  EXPECT_THROW(KeyframeProblem(data, KeyframeOptions{}), std::invalid_argument);
  data.inputs[7].dt = 0.01;
  data.inputs[9].accel.y() = std::nan("");
  EXPECT_THROW(KeyframeProblem(data, KeyframeOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace lieslam::imu

namespace lieslam::imu {
namespace {

// The incremental start (windows of keyframes, lag 1, older landmarks held)
// and the forward filter's states reach the optimum the truth start reaches;
// the incremental start in fewer iterations than dead reckoning needs.
TEST(KeyframeSlam, EveryStartReachesTheTruthOptimum) {
  ContinuousSimulationOptions scenario;
  scenario.duration = 20.0;
  scenario.substeps = 10;
  const Dataset data = SimulateContinuous(scenario);
  SolveOptions solve;
  solve.solver = SolverKind::kGaussNewton;
  KeyframeOptions options;
  options.schedule = ParseKeyframeSchedule("dt:0.1");
  options.incremental.window_lag = 1;
  const InitStrategy starts[] = {InitStrategy::kTruth, InitStrategy::kIncremental,
                                 InitStrategy::kDeadReckoning,
                                 InitStrategy::kFilter};
  double costs[std::size(starts)];
  int iterations[std::size(starts)];
  for (size_t i = 0; i < std::size(starts); ++i) {
    options.start = starts[i];
    const KeyframeSolution s = SolveKeyframes(data, options, solve);
    ASSERT_TRUE(s.solution.report.converged) << InitStrategyName(starts[i]);
    costs[i] = s.solution.report.final_cost;
    iterations[i] = s.solution.report.iterations;
    // 1 s windows [0, 1), ..., [19, 20) and the last keyframe at 20 s.
    if (starts[i] == InitStrategy::kIncremental) {
      EXPECT_EQ(s.windows, 21);
    }
  }
  for (size_t i = 1; i < std::size(starts); ++i) {
    EXPECT_NEAR(costs[i], costs[0], 1e-9 * costs[0]) << InitStrategyName(starts[i]);
  }
  EXPECT_LE(iterations[1], iterations[2]);
}


// The keyframes' marginal sigmas are consistent with the errors: on the
// continuous simulator's data nearly every per-axis error lies within three
// sigma (99.7% for Gaussian errors; 25 keyframes x 15 axes per trial, so a
// few percent of spread).
TEST(KeyframeSlam, MarginalSigmasCoverTheErrors) {
  ContinuousSimulationOptions scenario;
  scenario.duration = 5.0;
  scenario.substeps = 10;
  const Dataset data = SimulateContinuous(scenario);
  SolveOptions solve;
  solve.solver = SolverKind::kGaussNewton;
  for (int approach : {1, 3}) {
    KeyframeOptions options;
    options.approach = approach;
    options.schedule = ParseKeyframeSchedule("every:20");
    options.marginals = true;
    const KeyframeSolution s = SolveKeyframes(data, options, solve);
    ASSERT_EQ(s.sigmas.size(), s.keyframes.size()) << s.marginals_error;
    for (const Vector15& sigma : s.sigmas) {
      EXPECT_TRUE((sigma.array() > 0.0).all());
    }
    EXPECT_GT(s.solution.accuracy.within_3_sigma, 0.95) << approach;
  }
}

}  // namespace
}  // namespace lieslam::imu
