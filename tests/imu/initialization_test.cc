// Initialization of the IMU batch SLAM: incremental initialization on
// noise-free data lands on the truth, --init=compare keeps the lowest final
// cost and reports the truth-started cost, runs are deterministic, and the
// slam command's --init, --window_length and --window_lag flags; windows
// with a lag.
#include "lieslam/imu/initialization.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "lieslam/imu/simulator.h"
#include "testing/command_line.h"

namespace lieslam::imu {
namespace {

Estimate Truth(const Dataset& data) {
  return {data.true_states, data.true_landmarks};
}

SimulationOptions ShortScenario() {
  SimulationOptions scenario;
  scenario.duration = 3.0;
  return scenario;
}

// A start that dead reckoning gets wrong under Levenberg-Marquardt: 10 s
// with the gyro noise at the top of the Table 5.3 sweep (seed 3 of seeds
// 1-6, all alike).
SimulationOptions LargeGyroNoiseScenario() {
  SimulationOptions scenario;
  scenario.noise.gyro = 1.0;
  scenario.seed = 3;
  return scenario;
}

InitializationOptions Options(int approach, const std::string& window) {
  InitializationOptions options;
  options.approach = approach;
  // The slam command's default solver. From a far start Gauss-Newton (no
  // trust region) converges where Levenberg-Marquardt does not within 100
  // iterations (docs/notebook/2026-12-13-initialization.md, "Basin study").
  options.solve.solver = SolverKind::kLevenbergMarquardt;
  options.solve.record_iterations = false;
  options.incremental.window = ParseWindowLength(window);
  return options;
}

// The start of `strategy` and the solve from it.
Solution SolveFromStart(InitStrategy strategy, const Dataset& data,
                        const InitializationOptions& options) {
  StartRun run;
  return SolveFrom(strategy, data, options, &run);
}

TEST(IncrementalInitialization, NoiseFreeDataLandsExactlyOnTheTruth) {
  SimulationOptions scenario = ShortScenario();
  scenario.noise_scale = 0.0;
  const Dataset data = Simulate(scenario);
  for (int approach : {1, 3}) {
    int windows = 0;
    const Estimate initial =
        InitializeIncrementallyImu(data, Options(approach, "0.5s"), &windows);
    EXPECT_EQ(windows, 7);  // 301 states: six of 50, then the last one
    // Noise-free data: dead reckoning from the exact prior is the truth up
    // to the rounding of 300 propagations, and each window solve keeps it.
    EXPECT_LT(EstimateDistance(initial, Truth(data)), 1e-9) << approach;
    const Solution run =
        SolveFromStart(InitStrategy::kIncremental, data, Options(approach, "0.5s"));
    EXPECT_LT(EstimateDistance(run.estimate, Truth(data)), 1e-9);
    EXPECT_LT(run.report.final_cost, 1e-16);
  }
}

TEST(IncrementalInitialization, WindowsOfStatesAndOfSecondsAgree) {
  // 100 Hz: 50 states and 0.5 s give the same windows, so the same estimate.
  const Dataset data = Simulate(ShortScenario());
  int by_states = 0, by_seconds = 0;
  const Estimate a =
      InitializeIncrementallyImu(data, Options(1, "50"), &by_states);
  const Estimate b =
      InitializeIncrementallyImu(data, Options(1, "0.5s"), &by_seconds);
  EXPECT_EQ(by_states, by_seconds);
  EXPECT_EQ(EstimateDistance(a, b), 0.0);
}

TEST(IncrementalInitialization, ReachesTheTruthStartedOptimumWhereDeadReckoningFails) {
  const Dataset data = Simulate(LargeGyroNoiseScenario());
  const Comparison c = CompareInitializations(data, Options(1, "1s"));
  ASSERT_TRUE(c.truth.has_value());
  const double truth_cost = c.truth->report.final_cost;
  ASSERT_EQ(c.starts.runs[0].strategy, InitStrategy::kDeadReckoning);
  ASSERT_EQ(c.starts.runs[1].strategy, InitStrategy::kIncremental);
  EXPECT_FALSE(ReachesOptimum(c.starts.runs[0].report.final_cost, truth_cost));
  EXPECT_TRUE(ReachesOptimum(c.starts.runs[1].report.final_cost, truth_cost));
  // The filter start reaches it too; either is kept (their costs differ by
  // rounding), never dead reckoning.
  ASSERT_EQ(c.starts.runs[2].strategy, InitStrategy::kFilter);
  EXPECT_TRUE(ReachesOptimum(c.starts.runs[2].report.final_cost, truth_cost));
  EXPECT_NE(c.starts.kept, 0);
}

InitializationOptions LaggedOptions(int approach, const std::string& window,
                                    int lag) {
  InitializationOptions options = Options(approach, window);
  options.incremental.window_lag = lag;
  return options;
}

TEST(IncrementalInitialization, ALagCoveringEveryEarlierWindowFreesThePrefix) {
  // 0.5 s windows of a 3 s run: at most five earlier windows in a solve.
  const Dataset data = Simulate(ShortScenario());
  const Estimate all =
      InitializeIncrementallyImu(data, Options(1, "0.5s"), nullptr);
  const Estimate lag5 =
      InitializeIncrementallyImu(data, LaggedOptions(1, "0.5s", 5), nullptr);
  EXPECT_EQ(EstimateDistance(all, lag5), 0.0);
  const Estimate lag0 =
      InitializeIncrementallyImu(data, LaggedOptions(1, "0.5s", 0), nullptr);
  EXPECT_GT(EstimateDistance(all, lag0), 0.0);
}

TEST(IncrementalInitialization, LaggedWindowsKeepNoiseFreeDataOnTheTruth) {
  SimulationOptions scenario = ShortScenario();
  scenario.noise_scale = 0.0;
  const Dataset data = Simulate(scenario);
  for (int approach : {1, 3}) {
    for (int lag : {0, 1}) {
      const Estimate initial = InitializeIncrementallyImu(
          data, LaggedOptions(approach, "0.5s", lag), nullptr);
      EXPECT_LT(EstimateDistance(initial, Truth(data)), 1e-9)
          << approach << " " << lag;
    }
  }
}

TEST(IncrementalInitialization, LaggedWindowsReachTheTruthStartedOptimum) {
  // The start dead reckoning gets wrong: windows that free only the newest
  // one or two seconds still land in the optimum's basin.
  const Dataset data = Simulate(LargeGyroNoiseScenario());
  const Solution truth =
      SolveFromStart(InitStrategy::kTruth, data, Options(1, "1s"));
  for (int lag : {0, 1}) {
    const Solution run = SolveFromStart(InitStrategy::kIncremental, data,
                                        LaggedOptions(1, "1s", lag));
    EXPECT_TRUE(ReachesOptimum(run.report.final_cost, truth.report.final_cost))
        << "lag " << lag << ": " << run.report.final_cost << " vs "
        << truth.report.final_cost;
  }
}

TEST(IncrementalInitialization, RejectsANegativeLag) {
  const Dataset data = Simulate(ShortScenario());
  EXPECT_THROW(
      InitializeIncrementallyImu(data, LaggedOptions(1, "1s", -2), nullptr),
      std::invalid_argument);
}

TEST(CompareInitializations, KeepsTheLowestFinalCost) {
  // Both starts reach the same optimum here, to rounding: whichever is kept
  // is the lower (the large-noise case above, where they differ, keeps the
  // incremental start).
  const Dataset data = Simulate(ShortScenario());
  const Comparison c = CompareInitializations(data, Options(3, "1s"));
  ASSERT_EQ(c.starts.runs.size(), 3u);
  EXPECT_EQ(c.starts.runs[2].strategy, InitStrategy::kFilter);
  for (const StartRun& run : c.starts.runs) {
    EXPECT_LE(c.starts.runs[c.starts.kept].report.final_cost, run.report.final_cost);
  }
}

TEST(CompareInitializations, WithoutTruthHasNoTruthRun) {
  Dataset data = Simulate(ShortScenario());
  data.true_states.clear();
  data.true_landmarks.clear();
  const Comparison c = CompareInitializations(data, Options(1, "1s"));
  EXPECT_FALSE(c.truth.has_value());
  EXPECT_THROW(SolveFromStart(InitStrategy::kTruth, data, Options(1, "1s")),
               std::invalid_argument);
}

TEST(CompareInitializations, IsDeterministic) {
  SimulationOptions scenario = ShortScenario();
  scenario.noise.gyro = 1.0;
  const Dataset data = Simulate(scenario);
  const Comparison a = CompareInitializations(data, Options(1, "1s"));
  const Comparison b = CompareInitializations(data, Options(1, "1s"));
  EXPECT_EQ(a.starts.kept, b.starts.kept);
  for (size_t i = 0; i < a.starts.runs.size(); ++i) {
    EXPECT_EQ(a.starts.runs[i].report.final_cost,
              b.starts.runs[i].report.final_cost);
    EXPECT_EQ(a.starts.runs[i].report.iterations,
              b.starts.runs[i].report.iterations);
    // Each start's own estimate, through its errors against the truth.
    EXPECT_EQ(a.starts.runs[i].accuracy.position_rmse,
              b.starts.runs[i].accuracy.position_rmse);
    EXPECT_EQ(a.starts.runs[i].accuracy.attitude_rmse_deg,
              b.starts.runs[i].accuracy.attitude_rmse_deg);
  }
  EXPECT_EQ(EstimateDistance(a.starts.solution.estimate,
                             b.starts.solution.estimate),
            0.0);
  EXPECT_EQ(a.truth->report.final_cost, b.truth->report.final_cost);
}

TEST(RelativeCostDifference, IsSignedAndRelativeToTheTruthCost) {
  EXPECT_DOUBLE_EQ(RelativeCostDifference(101.0, 100.0), 0.01);
  EXPECT_DOUBLE_EQ(RelativeCostDifference(99.0, 100.0), -0.01);
  EXPECT_TRUE(ReachesOptimum(100.0 + 1e-5, 100.0));
  EXPECT_FALSE(ReachesOptimum(100.0 + 1e-3, 100.0));
  EXPECT_TRUE(ReachesOptimum(90.0, 100.0));
  EXPECT_FALSE(ReachesOptimum(std::nan(""), 100.0));
}

TEST(ParseInitStrategy, ReadsTheImuStartsAndRejectsOthers) {
  EXPECT_EQ(ParseInitStrategy("dead_reckoning", kImuStarts),
            InitStrategy::kDeadReckoning);
  EXPECT_EQ(ParseInitStrategy("incremental", kImuStarts),
            InitStrategy::kIncremental);
  EXPECT_EQ(ParseInitStrategy("truth", kImuStarts), InitStrategy::kTruth);
  EXPECT_EQ(ParseInitStrategy("compare", kImuStarts), InitStrategy::kCompare);
  EXPECT_THROW(ParseInitStrategy("chordal", kImuStarts), std::invalid_argument);
}

using testing::MakeTestDirectory;
using testing::RunLieslam;

TEST(SlamCommand, CompareReportsEveryStartAndTheTruthCost) {
  const std::string dir = MakeTestDirectory();
  const testing::CommandResult r =
      RunLieslam("slam --duration=2 --init=compare", dir);
  EXPECT_EQ(r.exit_status, 0) << r.err;
  for (const char* text :
       {"init dead_reckoning ", "init incremental ", "init truth ",
        "dead_reckoning vs truth start: relative cost difference",
        "incremental vs truth start: relative cost difference",
        " (lowest final cost)", "final cost "}) {
    EXPECT_NE(r.out.find(text), std::string::npos) << text << "\n" << r.out;
  }
}

TEST(SlamCommand, IncrementalAndTruthStartsRun) {
  const std::string dir = MakeTestDirectory();
  for (const char* init : {"incremental --window_length=50",
                           "incremental --window_length=50 --window_lag=1",
                           "truth"}) {
    const testing::CommandResult r =
        RunLieslam(std::string("slam --duration=2 --init=") + init, dir);
    EXPECT_EQ(r.exit_status, 0) << init << r.err;
    EXPECT_NE(r.out.find("RMSE: attitude"), std::string::npos) << init;
  }
}

TEST(SlamCommand, RejectsBadInitAndWindowLength) {
  const std::string dir = MakeTestDirectory();
  const testing::CommandResult bad_init =
      RunLieslam("slam --duration=1 --init=chordal", dir);
  EXPECT_NE(bad_init.exit_status, 0);
  EXPECT_NE(bad_init.err.find("--init must be"), std::string::npos)
      << bad_init.err;
  const testing::CommandResult bad_window =
      RunLieslam("slam --duration=1 --init=incremental --window_length=0s", dir);
  EXPECT_NE(bad_window.exit_status, 0);
  EXPECT_NE(bad_window.err.find("--window_length must be"), std::string::npos)
      << bad_window.err;
  const testing::CommandResult bad_lag =
      RunLieslam("slam --duration=1 --init=incremental --window_lag=-2", dir);
  EXPECT_NE(bad_lag.exit_status, 0);
  EXPECT_NE(bad_lag.err.find("--window_lag must be >= -1"), std::string::npos)
      << bad_lag.err;
}

}  // namespace
}  // namespace lieslam::imu
