// The gyro-velocity batch SLAM: exact recovery on noise-free data, the
// command line (simulate, slam, outputs, bad input), and the real Starry
// Night data end to end (converter + a short window).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "lieslam/filter/stereo_filter.h"
#include "lieslam/gyro_velocity/batch_slam.h"
#include "lieslam/gyro_velocity/gyro_velocity_log.h"
#include "lieslam/gyro_velocity/simulator.h"
#include "testing/command_line.h"
#include "testing/data_folder.h"

namespace lieslam::gyro_velocity {
namespace {

using testing::CommandResult;
using testing::DataFile;
using testing::FileExists;
using testing::MakeTestDirectory;
using testing::ReadText;
using testing::RunLieslam;
using testing::WriteText;

TEST(GyroVelocitySlam, NoiseFreeDataGivesTheTruth) {
  SimulationOptions simulation;
  simulation.duration = 3.0;
  simulation.noise_scale = 0.0;
  const Dataset data = Simulate(simulation);
  for (const Perturbation side : {Perturbation::kLeft, Perturbation::kRight}) {
    for (const MeasurementModel measurement :
         {MeasurementModel::kStereo, MeasurementModel::kRelative}) {
      ProblemOptions options;
      options.perturbation = side;
      options.measurement = measurement;
      options.landmarks = LandmarkMode::kEstimated;
      SlamProblem problem(data, options, DeadReckon(data, options));
      const SolveReport report = Solve(problem, SolveOptions());
      EXPECT_TRUE(report.converged);
      // Noise-free data and dead reckoning from the true first pose: the
      // start is the truth, and the solve keeps it (to rounding).
      const Accuracy accuracy =
          EvaluateAgainstTruth(data, options, problem.estimate().states, {});
      EXPECT_LT(accuracy.attitude_max_deg, 1e-6);
      EXPECT_LT(accuracy.position_max, 1e-8);
    }
  }
}

// The left- and right-invariant process errors give the same residuals and
// Jacobians (docs/THEORY.md key finding 7), so the same solve: the costs
// agree to 1e-9 relative (the residuals differ only by the rounding of
// Ad(M^-1) Log(M T^-1) against Log(T^-1 M)) and the poses to 1e-6, what the
// solver's 1e-12 relative stopping tolerance leaves, far below the
// estimation error of centimetres.
TEST(GyroVelocitySlam, LeftAndRightInvariantProcessErrorsGiveTheSameSolve) {
  SimulationOptions simulation;
  simulation.duration = 5.0;
  const Dataset data = Simulate(simulation);
  double cost[2];
  Estimate estimate[2];
  int k = 0;
  for (const InvariantError error : {InvariantError::kLeft, InvariantError::kRight}) {
    ProblemOptions options;
    options.error = error;
    SlamProblem problem(data, options, DeadReckon(data, options));
    const SolveReport report = Solve(problem, SolveOptions());
    ASSERT_TRUE(report.converged) << InvariantErrorName(error);
    cost[k] = report.final_cost;
    estimate[k++] = problem.estimate();
  }
  EXPECT_NEAR(cost[0], cost[1], 1e-9 * cost[1]);
  for (size_t i = 0; i < estimate[0].states.size(); ++i) {
    EXPECT_LT((estimate[0].states[i].Inverse() * estimate[1].states[i])
                  .Log()
                  .norm(),
              1e-6)
        << i;
  }
}

TEST(GyroVelocitySlam, SimulatorRejectsRunsLongerThanTheStepLimit) {
  SimulationOptions simulation;
  simulation.duration = 1e12;
  EXPECT_THROW(Simulate(simulation), std::invalid_argument);
}

TEST(GyroVelocitySlam, NoisyDataIsConsistent) {
  SimulationOptions simulation;
  simulation.duration = 20.0;
  const Dataset data = Simulate(simulation);
  ProblemOptions options;
  const Estimate dead_reckoning = DeadReckon(data, options);
  SlamProblem problem(data, options, dead_reckoning);
  const SolveReport report = Solve(problem, SolveOptions());
  ASSERT_TRUE(report.converged);
  const std::vector<Vector6d> sigmas = PoseSigmas(problem, options.perturbation);
  const Accuracy estimate =
      EvaluateAgainstTruth(data, options, problem.estimate().states, sigmas);
  const Accuracy drift =
      EvaluateAgainstTruth(data, options, dead_reckoning.states, {});
  EXPECT_LT(estimate.position_rmse, 0.5 * drift.position_rmse);
  // Data drawn from the model: 99.7% expected; 95% leaves room for the
  // sample of 320 poses x 6 axes and the first-order covariance.
  EXPECT_GT(estimate.within_3_sigma, 0.95);
}

// Both perturbations describe the same posterior; PoseSigmas maps each
// tangent covariance to the physical axes of PoseAxesError, so the sigmas
// must agree to first order. The residual difference is second order in the
// posterior spread (sigmas of a few mrad and mm here), hence 2%; mapping the
// left tangent without its lever-arm term -r_hat^ phi misses by far more
// (the trajectory runs metres from the world origin).
TEST(GyroVelocitySlam, PoseSigmasDoNotDependOnThePerturbation) {
  SimulationOptions simulation;
  simulation.duration = 20.0;
  const Dataset data = Simulate(simulation);
  std::vector<Vector6d> sigmas[2];
  int k = 0;
  for (const Perturbation side : {Perturbation::kLeft, Perturbation::kRight}) {
    ProblemOptions options;
    options.perturbation = side;
    SlamProblem problem(data, options, DeadReckon(data, options));
    ASSERT_TRUE(Solve(problem, SolveOptions()).converged);
    sigmas[k++] = PoseSigmas(problem, side);
  }
  ASSERT_EQ(sigmas[0].size(), sigmas[1].size());
  for (size_t i = 0; i < sigmas[0].size(); ++i) {
    for (int a = 0; a < 6; ++a) {
      EXPECT_NEAR(sigmas[0][i](a), sigmas[1][i](a), 0.02 * sigmas[1][i](a))
          << "pose " << i << " axis " << a;
    }
  }
}

class GyroVelocityCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = MakeTestDirectory();
    log_ = dir_ + "/sim.log";
    const CommandResult simulate = RunLieslam(
        "simulate --model=gyro_velocity --duration=3 --out=" + log_, dir_);
    ASSERT_EQ(simulate.exit_status, 0) << simulate.err;
  }
  std::string dir_, log_;
};

TEST_F(GyroVelocityCommand, SimulateWritesTheInMemoryScenario) {
  SimulationOptions options;
  options.duration = 3.0;
  const Dataset in_memory = Simulate(options);
  const Dataset read = ReadGyroVelocityLog(log_);
  std::ostringstream a, b;
  WriteGyroVelocityLog(in_memory, a);
  WriteGyroVelocityLog(read, b);
  EXPECT_TRUE(a.str() == b.str());
  ProblemOptions slam;
  slam.landmarks = LandmarkMode::kEstimated;
  SlamProblem from_memory(in_memory, slam, DeadReckon(in_memory, slam));
  SlamProblem from_file(read, slam, DeadReckon(read, slam));
  const SolveReport x = Solve(from_memory, SolveOptions());
  const SolveReport y = Solve(from_file, SolveOptions());
  EXPECT_EQ(x.final_cost, y.final_cost);
  EXPECT_EQ(from_memory.estimate().states.back().vectors(),
            from_file.estimate().states.back().vectors());
}

TEST_F(GyroVelocityCommand, SlamWritesTumAndSigmas) {
  const std::string est = dir_ + "/est.tum", truth = dir_ + "/truth.tum",
                    sigmas = dir_ + "/sigmas.csv";
  const CommandResult slam = RunLieslam(
      "slam --data=" + log_ + " --landmarks=estimated --window=2:40 "
      "--perturbation=left --output=" + est + " --truth_output=" + truth +
          " --sigma_output=" + sigmas,
      dir_);
  ASSERT_EQ(slam.exit_status, 0) << slam.out << slam.err;
  EXPECT_NE(slam.out.find("poses 2:40 (39)"), std::string::npos) << slam.out;
  EXPECT_NE(slam.out.find("within 3 sigma"), std::string::npos);
  EXPECT_NE(slam.out.find("from the truth"), std::string::npos);
  const std::string tum = ReadText(est);
  EXPECT_EQ(tum.rfind("# converged: yes (CONVERGENCE)\n", 0), 0u);
  EXPECT_EQ(std::count(tum.begin(), tum.end(), '\n'), 1 + 39);
  const std::string truth_text = ReadText(truth);
  EXPECT_EQ(std::count(truth_text.begin(), truth_text.end(), '\n'), 39);
  EXPECT_EQ(ReadText(sigmas).rfind("# marginal sigmas of the attitude error",
                                    0),
            0u);
  // The truth file's first stamp is pose 2's time.
  const Dataset data = ReadGyroVelocityLog(log_);
  EXPECT_EQ(std::stod(truth_text), data.PoseTimes()[2]);
}

TEST_F(GyroVelocityCommand, NotConvergedIsReportedButUsable) {
  const std::string est = dir_ + "/est.tum";
  const CommandResult slam = RunLieslam(
      "slam --data=" + log_ + " --max_iterations=1 --init=truth --output=" +
          est,
      dir_);
  EXPECT_EQ(slam.exit_status, 3) << slam.err;
  EXPECT_NE(slam.out.find("NOT CONVERGED"), std::string::npos) << slam.out;
  ASSERT_TRUE(FileExists(est));
  EXPECT_EQ(ReadText(est).rfind("# converged: no (NO_CONVERGENCE)\n", 0), 0u);
}

TEST_F(GyroVelocityCommand, BadInputExitsNonZeroAndWritesNothing) {
  const std::string est = dir_ + "/est.tum";
  const std::string text = ReadText(log_);
  struct Case {
    std::string from, to, message;
  };
  const Case cases[] = {
      {"camera ", "camera 1 1 1 1", "'camera' needs 5 values, got 4"},
      {"noise ", "noise 1 1 1 1 1 1 1 1 1 0", "noise variances must be positive"},
      {"gyrovel ", "gyrovel 7 0.05 0 0 0 0 0 0", "gyrovel time 7 out of order"},
      {"stereo ", "stereo 0 99 1 1 1 1", "landmark 99 out of range"},
      {"true_pose 0", "true_pose 0 0 0 0 0 0 0 0", "quaternion is not unit"},
      {"landmark 0", "landmark 0 0 x 0", "is not a finite number: 'x'"},
  };
  for (const Case& c : cases) {
    const size_t at = text.find("\n" + c.from) + 1;
    const std::string bad = text.substr(0, at) + c.to +
                            text.substr(text.find('\n', at));
    WriteText(dir_ + "/bad.log", bad);
    const CommandResult slam =
        RunLieslam("slam --data=" + dir_ + "/bad.log --output=" + est, dir_);
    EXPECT_NE(slam.exit_status, 0) << c.to;
    EXPECT_EQ(slam.err.rfind("slam: " + dir_ + "/bad.log:", 0), 0u) << slam.err;
    EXPECT_NE(slam.err.find(c.message), std::string::npos) << slam.err;
    EXPECT_EQ(std::count(slam.err.begin(), slam.err.end(), '\n'), 1) << slam.err;
    EXPECT_FALSE(FileExists(est)) << c.to;
  }
  for (const std::string flags :
       {"--window=5:2", "--window=0:100000", "--landmarks=some",
        "--measurement=mono", "--init=chordal", "--approach=2"}) {
    const CommandResult slam =
        RunLieslam("slam --data=" + log_ + " " + flags + " --output=" + est, dir_);
    EXPECT_NE(slam.exit_status, 0) << flags;
    EXPECT_FALSE(FileExists(est)) << flags;
  }
}

// The real data: converter (python3-scipy) on dataset3.mat of the benchmark
// data folder, then solves of 100 poses (the command with landmarks
// estimated; the library with known landmarks, checked against dead
// reckoning and its 3-sigma bounds).
TEST(StarryNight, ConvertAndSolveAWindow) {
  LIESLAM_SKIP_WITHOUT_DATA("starry_night/dataset3.mat");
  const std::string mat = DataFile("starry_night/dataset3.mat");
  const std::string dir = MakeTestDirectory();
  const std::string log = dir + "/starry_night.log";
  ASSERT_EQ(std::system(("/usr/bin/python3 scripts/convert_starry_night.py " +
                         mat + " " + log + " > " + dir + "/convert.txt")
                            .c_str()),
            0);
  EXPECT_NE(ReadText(dir + "/convert.txt").find("1900 poses, 20 landmarks"),
            std::string::npos);
  const Dataset data = ReadGyroVelocityLog(log);
  ASSERT_EQ(data.num_poses(), 1900);
  const CommandResult slam = RunLieslam(
      "slam --data=" + log + " --window=1215:1314 --landmarks=estimated", dir);
  ASSERT_EQ(slam.exit_status, 0) << slam.out << slam.err;
  ProblemOptions options;
  options.window = {1215, 1314};
  SlamProblem problem(data, options, DeadReckon(data, options));
  const SolveReport report = Solve(problem, SolveOptions());
  ASSERT_TRUE(report.converged);
  const std::vector<Vector6d> sigmas = PoseSigmas(problem, options.perturbation);
  const Accuracy accuracy =
      EvaluateAgainstTruth(data, options, problem.estimate().states, sigmas);
  const Accuracy drift = EvaluateAgainstTruth(
      data, options, DeadReckon(data, options).states, {});
  EXPECT_LT(accuracy.position_rmse, 0.5 * drift.position_rmse);
  EXPECT_LT(accuracy.attitude_rmse_deg, 0.5 * drift.attitude_rmse_deg);
  // docs/RESULTS.md: 96 to 98% on the long runs; 100 poses x 6 axes.
  EXPECT_GT(accuracy.within_3_sigma, 0.9);
}

// Section 4.2.4 on the real data (lieslam/filter/stereo_filter.h): the
// pseudo-measurement noise statistics against the thesis's printed ones, and
// a filter pass of `lieslam filter` and the filter start of `slam`. Erratum: the thesis defines
// nu = upsilon - upsilon_hat but prints E[nu] = [0.0047 0.0031 -0.0024] m,
// which is the mean of upsilon_hat - upsilon; R (sign-free) matches within
// 4.1% in every entry (the diagonal to its three printed digits).
TEST(StarryNight, PseudoMeasurementNoiseAndAFilterPass) {
  LIESLAM_SKIP_WITHOUT_DATA("starry_night/dataset3.mat");
  const std::string dir = MakeTestDirectory();
  const std::string log = dir + "/starry_night.log";
  ASSERT_EQ(std::system(("/usr/bin/python3 scripts/convert_starry_night.py " +
                         DataFile("starry_night/dataset3.mat") + " " + log +
                         " > /dev/null")
                            .c_str()),
            0);
  const Dataset data = ReadGyroVelocityLog(log);
  const filter::PseudoMeasurementNoise noise =
      filter::EstimatePseudoMeasurementNoise(data);
  EXPECT_EQ(noise.count, 9410);
  const Eigen::Vector3d thesis_mean(0.0047, 0.0031, -0.0024);
  // Printed to 1e-4: half a unit of rounding, and one unit for the z entry
  // (ours -0.00234 rounds to -0.0023).
  EXPECT_LT((noise.mean + thesis_mean).cwiseAbs().maxCoeff(), 1.01e-4);
  EXPECT_GT((noise.mean - thesis_mean).norm(), 0.01);
  Eigen::Matrix3d thesis_r;
  thesis_r << 1.11e-3, 1.59e-4, -1.23e-4,  //
      1.59e-4, 2.42e-4, -1.07e-4,           //
      -1.23e-4, -1.07e-4, 7.00e-4;
  // Three printed digits: within 5% of each entry (the largest deviation,
  // -1.28e-4 against -1.23e-4, is 4.1%).
  EXPECT_LT(((noise.covariance - thesis_r).array() / thesis_r.array()).abs().maxCoeff(),
            0.05);
  const std::string est = dir + "/filter.tum", sigma = dir + "/filter_sigma.csv";
  const CommandResult run = RunLieslam("filter --data=" + log +
                                           " --filter=riekf-c --window=1215:1714 "
                                           "--output=" + est + " --sigma_output=" + sigma,
                                       dir);
  ASSERT_EQ(run.exit_status, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("poses 1215:1714 (500)"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("estimate:"), std::string::npos) << run.out;
  EXPECT_TRUE(FileExists(est));
  EXPECT_TRUE(FileExists(sigma));
  // --init=filter reaches the truth-started optimum over the whole run.
  for (const char* landmarks : {"known", "estimated"}) {
    const CommandResult slam = RunLieslam(
        "slam --data=" + log + " --init=filter --landmarks=" + landmarks, dir);
    ASSERT_EQ(slam.exit_status, 0) << slam.out << slam.err;
    const size_t at = slam.out.find("relative difference ");
    ASSERT_NE(at, std::string::npos) << slam.out;
    EXPECT_LT(std::stod(slam.out.substr(at + 20)), 1e-6) << slam.out;
  }
  const CommandResult bad = RunLieslam("filter --data=" + log + " --filter=riekf", dir);
  EXPECT_NE(bad.exit_status, 0);
  EXPECT_NE(bad.err.find("--filter must be mekf-c, riekf-c, mekf-rl or riekf-rl"),
            std::string::npos)
      << bad.err;
}

}  // namespace
}  // namespace lieslam::gyro_velocity
