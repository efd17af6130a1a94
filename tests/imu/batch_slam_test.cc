// The six approaches in both Jacobian modes as BuildProblem configures them:
// whole-problem Jacobians against central differences, truth recovery from
// noise-free data, and the exact-mode equivalence of all six (docs/THEORY.md key
// finding 7) on noisy data; the factorization library chosen by size.
#include <algorithm>
#include <memory>

#include <ceres/crs_matrix.h>
#include <gmock/gmock.h>
#include <ceres/solver.h>
#include <gtest/gtest.h>

#include "lieslam/imu/batch_slam.h"
#include "lieslam/imu/estimate_csv.h"
#include "lieslam/io/input_error.h"
#include "lieslam/lie/pose_axes.h"
#include "lieslam/imu/simulator.h"
#include "lieslam/solver/solve.h"
#include "testing/command_line.h"

namespace lieslam::imu {
namespace {

constexpr JacobianMode kModes[] = {JacobianMode::kExact, JacobianMode::kThesis};

// Tangent Jacobian of the whole problem (rows: residuals, columns: tangent
// coordinates of every block in order) and, by central differences through
// each block's Plus, its numeric counterpart.
struct ProblemJacobians {
  Eigen::MatrixXd analytic;
  Eigen::MatrixXd numeric;
  std::vector<int> gyro_bias_columns;
};

ProblemJacobians Jacobians(SlamProblem& slam) {
  ceres::Problem& problem = slam.problem();
  ceres::CRSMatrix crs;
  std::vector<double> residuals;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, &residuals,
                   nullptr, &crs);
  ProblemJacobians j;
  j.analytic = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int i = crs.rows[r]; i < crs.rows[r + 1]; ++i) {
      j.analytic(r, crs.cols[i]) = crs.values[i];
    }
  }
  j.numeric = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  constexpr double kStep = 1e-6;
  int column = 0;
  auto differentiate = [&](double* block, int ambient, int tangent,
                           const ceres::Manifold* manifold) {
    const std::vector<double> original(block, block + ambient);
    for (int t = 0; t < tangent; ++t, ++column) {
      std::vector<double> plus[2];
      for (int s = 0; s < 2; ++s) {
        Eigen::VectorXd delta = Eigen::VectorXd::Zero(tangent);
        delta(t) = s == 0 ? kStep : -kStep;
        if (manifold) {
          manifold->Plus(original.data(), delta.data(), block);
        } else {
          block[t] = original[t] + delta(t);
        }
        problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, &plus[s],
                         nullptr, nullptr);
      }
      std::copy(original.begin(), original.end(), block);
      for (int r = 0; r < crs.num_rows; ++r) {
        j.numeric(r, column) = (plus[0][r] - plus[1][r]) / (2.0 * kStep);
      }
    }
  };
  for (int k = 0; k < slam.num_states(); ++k) {
    for (int i = 0; i < 3; ++i) j.gyro_bias_columns.push_back(column + 9 + i);
    differentiate(slam.state(k), 16, 15, problem.GetManifold(slam.state(k)));
  }
  for (int l = 0; l < slam.num_landmarks(); ++l) {
    differentiate(slam.landmark(l), 3, 3, nullptr);
  }
  return j;
}

// Relative to the largest entry of the column. Whitened residuals reach 1e5
// (sigma_r = 1e-3 m), so central differences with step 1e-6 carry a rounding
// error of about eps 1e5 / 1e-6 = 1e-5 against column scales of 1e3 and more:
// at most 1e-8 relative, truncation (h^2 |r'''| / 6) being smaller. 1e-6
// leaves a margin of 100, while a missing J^{-1}(e) at the dead-reckoned
// guess is an error of order 1e-2.
double WorstColumnError(const ProblemJacobians& j, bool skip_gyro_bias) {
  double worst = 0.0;
  for (int c = 0; c < j.analytic.cols(); ++c) {
    if (skip_gyro_bias &&
        std::find(j.gyro_bias_columns.begin(), j.gyro_bias_columns.end(), c) !=
            j.gyro_bias_columns.end()) {
      continue;
    }
    const double scale = std::max(1.0, j.numeric.col(c).cwiseAbs().maxCoeff());
    worst = std::max(
        worst, (j.analytic.col(c) - j.numeric.col(c)).cwiseAbs().maxCoeff() /
                   scale);
  }
  return worst;
}

SimulationOptions TinyScenario(double noise_scale) {
  SimulationOptions options;
  options.duration = 0.3;
  options.num_landmarks = 2;
  options.noise_scale = noise_scale;
  return options;
}

TEST(BuildProblem, ExactJacobiansOfEveryApproachMatchNumeric) {
  // Dead-reckoned initial estimate: every residual non-zero.
  const Dataset data = Simulate(TinyScenario(1.0));
  for (int approach = 1; approach <= kNumApproaches; ++approach) {
    const auto slam =
        BuildProblem(approach, JacobianMode::kExact, data, Initialize(data));
    const ProblemJacobians j = Jacobians(*slam);
    EXPECT_LT(WorstColumnError(j, false), 1e-6) << "approach " << approach;
  }
}

TEST(BuildProblem, ThesisJacobiansEqualExactAtZeroResidual) {
  // Noise-free data and the truth as the estimate: every residual is zero.
  // The thesis's D^L, D^R approximate J(T omega) by I (docs/THEORY.md key finding
  // 3), so the gyro-bias columns differ by O(T^2 |omega|); all other columns
  // must agree (tests/factors/imu_factor_test.cc bounds the gyro-bias ones).
  const Dataset data = Simulate(TinyScenario(0.0));
  const Estimate truth{data.true_states, data.true_landmarks};
  for (int approach = 1; approach <= kNumApproaches; ++approach) {
    const auto slam = BuildProblem(approach, JacobianMode::kThesis, data, truth);
    const ProblemJacobians j = Jacobians(*slam);
    EXPECT_LT(WorstColumnError(j, true), 1e-6) << "approach " << approach;
  }
}

TEST(Solve, NoiseFreeDataRecoversTheTruthInEveryApproachAndMode) {
  // Data without noise, the prior at the truth, but the initial estimate
  // dead-reckoned with biases 0.01 off (Section 5.4's initial bias error):
  // the solver has real work to do.
  const Dataset data = Simulate(SimulationOptions{
      10.0, 100.0, 10.0, 10, 0.0, ImuNoise(), 0.0});
  ExtendedPoseBiasd x0 = data.prior.mean;
  x0.bias(epb::kGyro) += Eigen::Vector3d(0.01, -0.01, 0.01);
  x0.bias(epb::kAccel) += Eigen::Vector3d(-0.01, 0.01, 0.01);
  const Estimate initial = DeadReckon(data, x0);
  ASSERT_GT(EvaluateEstimate(initial, data).position_rmse, 0.1);
  SolveOptions options;
  options.solver = SolverKind::kGaussNewton;
  for (JacobianMode mode : kModes) {
    for (int approach = 1; approach <= kNumApproaches; ++approach) {
      const auto slam = BuildProblem(approach, mode, data, initial);
      const Solution solution = Solve(*slam, options, data);
      EXPECT_TRUE(solution.report.converged);
      EXPECT_LT(solution.accuracy.MaxRmse(), 1e-6)
          << "approach " << approach << " " << JacobianModeName(mode);
    }
  }
}

TEST(Solve, ExactApproachesAreOneMapProblem) {
  const Dataset data = Simulate(SimulationOptions());
  SolveOptions options;
  options.solver = SolverKind::kGaussNewton;
  options.record_iterations = true;
  const Solution reference = RunApproach(1, JacobianMode::kExact, data, options);
  EXPECT_TRUE(reference.report.converged);
  // One entry of the per-iteration record per iteration, with the truth's
  // errors filled in.
  ASSERT_EQ(static_cast<int>(reference.history.size()),
            reference.report.iterations + 1);
  EXPECT_EQ(reference.history.back().state_errors.size(), 1001u);
  EXPECT_GT(reference.history.front().accuracy.position_rmse,
            reference.history.back().accuracy.position_rmse);
  for (int approach = 2; approach <= kNumApproaches; ++approach) {
    const Solution solution =
        RunApproach(approach, JacobianMode::kExact, data, options);
    EXPECT_NEAR(solution.report.final_cost, reference.report.final_cost,
                1e-6 * reference.report.final_cost)
        << "approach " << approach;
    // Same estimate: to far below the estimation error (RMSE ~1e-2).
    EXPECT_LT(EstimateDistance(solution.estimate, reference.estimate), 1e-6)
        << "approach " << approach;
  }
}

// StateSigmas on a solved run, both perturbations: the first state is held
// by the prior (sigma 1e-3 in attitude, velocity and position; its marginal
// can only be tighter), and the errors against the truth in the pose axes
// lie inside three sigmas (data drawn from the model: 99.7% expected; 95%
// leaves room for the sample of 1001 states x 15 axes, which are strongly
// correlated along the trajectory).
TEST(StateSigmas, BoundTheErrorsInThePoseAxesForBothPerturbations) {
  const Dataset data = Simulate(SimulationOptions());
  for (const int approach : {1, 3}) {
    const std::unique_ptr<SlamProblem> problem =
        BuildProblem(approach, JacobianMode::kExact, data, Initialize(data));
    ASSERT_TRUE(Solve(*problem, SolveOptions(), data).report.converged);
    const std::vector<Vector15> sigmas = StateSigmas(*problem);
    ASSERT_EQ(static_cast<int>(sigmas.size()), data.num_states());
    for (int a = 0; a < 9; ++a) {
      EXPECT_GT(sigmas[0](a), 0.0);
      EXPECT_LE(sigmas[0](a), 1e-3);
    }
    const Estimate estimate = problem->estimate();
    int inside = 0;
    for (int k = 0; k < data.num_states(); ++k) {
      const Vector15 error =
          PoseAxesError(estimate.states[k], data.true_states[k]);
      inside += (error.cwiseAbs().array() <= 3.0 * sigmas[k].array()).count();
    }
    EXPECT_GT(inside, 0.95 * 15 * data.num_states()) << "approach " << approach;
  }
}

// Long problems factor with CHOLMOD, short ones with Eigen
// (kSupernodalFromParameters); both reach the same optimum.
TEST(BatchSlamSolverOptions, ChoosesTheLibraryBySizeAndBothAgree) {
  SolveOptions solve;
  solve.solver = SolverKind::kGaussNewton;
  solve.max_iterations = 10;
  EXPECT_EQ(BatchSlamSolverOptions(solve, kSupernodalFromParameters - 1)
                .sparse_linear_algebra_library_type,
            ceres::EIGEN_SPARSE);
  EXPECT_EQ(BatchSlamSolverOptions(solve, kSupernodalFromParameters)
                .sparse_linear_algebra_library_type,
            ceres::SUITE_SPARSE);
  solve.max_iterations = 30;
  SimulationOptions scenario;
  scenario.duration = 2.0;
  const Dataset data = Simulate(scenario);
  double final_cost[2] = {0.0, 0.0};
  for (int large : {0, 1}) {
    const auto problem = BuildProblem(1, JacobianMode::kExact, data,
                                      Initialize(data));
    const ceres::Solver::Options options =
        BatchSlamSolverOptions(solve, large ? kSupernodalFromParameters : 0);
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem->problem(), &summary);
    EXPECT_EQ(summary.termination_type, ceres::CONVERGENCE) << large;
    final_cost[large] = summary.final_cost;
  }
  // Two factorizations of the same normal equations differ by rounding; the
  // solves' tolerances (1e-12 relative) bound the cost difference.
  EXPECT_NEAR(final_cost[1], final_cost[0], 1e-9 * final_cost[0]);
}

// A landmark nothing measures makes the problem singular: refused before the
// solve, in words naming the data and the landmarks.
TEST(RejectUnmeasuredLandmarks, NamesTheDataAndTheUnmeasuredLandmarks) {
  SimulationOptions scenario;
  scenario.duration = 1.0;
  Dataset data = Simulate(scenario);
  EXPECT_NO_THROW(RejectUnmeasuredLandmarks(data, "simulated data"));
  data.measurements.erase(
      std::remove_if(data.measurements.begin(), data.measurements.end(),
                     [](const LandmarkMeasurement& m) {
                       return m.landmark == 2 || m.landmark == 7;
                     }),
      data.measurements.end());
  try {
    RejectUnmeasuredLandmarks(data, "run.log");
    FAIL() << "accepted unmeasured landmarks";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::StartsWith(
                              "run.log: 2 of 10 landmarks have no measurement "
                              "(2, 7)"));
  }
}

TEST(WriteEstimateCsv, WritesOneRowPerStateAndLandmarkAtFullPrecision) {
  Estimate estimate;
  estimate.states.resize(2);
  estimate.landmarks = {Eigen::Vector3d(0.1, -2.0, 1.0 / 3.0)};
  const std::string path = testing::MakeTestDirectory() + "/estimate.csv";
  WriteEstimateCsv(estimate, false, path);
  const std::string text = testing::ReadText(path);
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "type,index,converged,qx,qy,qz,qw,vx,vy,vz,px,py,pz,bgx,bgy,bgz,"
            "bax,bay,baz");
  EXPECT_NE(text.find("\nstate,0,0,0,0,0,1,0,0,0,0,0,0,0,0,0,0,0,0\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\nlandmark,0,0,,,,,,,,0.10000000000000001,-2,"
                      "0.33333333333333331,,,,,,\n"),
            std::string::npos)
      << text;
}

}  // namespace
}  // namespace lieslam::imu
