// The solver module shared by every problem: the option parsers and their
// messages, the report built from Ceres's summary, the multi-start rule (the
// lowest finite final cost, ties keep the first) and the accuracy summary.
#include "lieslam/solver/solve.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <ceres/autodiff_cost_function.h>
#include <ceres/problem.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "lieslam/solver/estimate.h"
#include "lieslam/solver/init_strategy.h"
#include "lieslam/solver/multi_start.h"
#include "lieslam/solver/robust_loss.h"

namespace lieslam {
namespace {

using ::testing::HasSubstr;

TEST(SolverKind, NamesRoundTripAndBadNamesAreRefusedInWords) {
  for (SolverKind kind : {SolverKind::kGaussNewton,
                          SolverKind::kLevenbergMarquardt, SolverKind::kDogleg}) {
    EXPECT_EQ(ParseSolverKind(SolverKindName(kind)), kind);
  }
  try {
    ParseSolverKind("newton");
    FAIL() << "accepted 'newton'";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("gauss_newton, lm or dogleg, got 'newton'"));
  }
}

TEST(InitStrategy, ParsesOnlyTheAllowedStartsAndNamesThemWhenRefusing) {
  for (InitStrategy s :
       {InitStrategy::kFile, InitStrategy::kSpanningTree, InitStrategy::kChordal,
        InitStrategy::kDeadReckoning, InitStrategy::kIncremental,
        InitStrategy::kTruth, InitStrategy::kCompare}) {
    EXPECT_EQ(ParseInitStrategy(InitStrategyName(s), {s}), s);
  }
  try {
    ParseInitStrategy("chordal",
                      {InitStrategy::kDeadReckoning, InitStrategy::kTruth});
    FAIL() << "accepted a start outside the allowed ones";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "--init must be dead_reckoning or truth, got 'chordal'");
  }
}

TEST(RobustLoss, ParsesTheThreeLossesAndBuildsThem) {
  EXPECT_EQ(MakeRobustLoss(ParseRobustLoss("none"), 1.0), nullptr);
  EXPECT_NE(MakeRobustLoss(ParseRobustLoss("huber"), 1.0), nullptr);
  EXPECT_NE(MakeRobustLoss(ParseRobustLoss("cauchy"), 1.0), nullptr);
  EXPECT_THROW(ParseRobustLoss("tukey"), std::invalid_argument);
}

// 0.5 (x - 3)^2 from x = 0: Gauss-Newton converges in one step.
struct Quadratic {
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    residual[0] = x[0] - T(3.0);
    return true;
  }
};

TEST(ReportFromSummary, CopiesCostsIterationsAndTermination) {
  double x = 0.0;
  ceres::Problem problem;
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<Quadratic, 1, 1>(new Quadratic), nullptr,
      &x);
  SolveOptions options;
  options.solver = SolverKind::kGaussNewton;
  ceres::Solver::Summary summary;
  ceres::Solve(BatchSlamSolverOptions(options, 1), &problem, &summary);
  const SolveReport report = ReportFromSummary(summary);
  EXPECT_DOUBLE_EQ(report.initial_cost, 4.5);
  EXPECT_LT(report.final_cost, 1e-20);
  EXPECT_TRUE(report.converged);
  EXPECT_FALSE(report.failed);
  EXPECT_EQ(report.termination, "CONVERGENCE");
  EXPECT_FALSE(report.message.empty());
  EXPECT_EQ(report.iterations + 1, static_cast<int>(summary.iterations.size()));
  EXPECT_EQ(report.iteration_times.size(),
            static_cast<size_t>(report.iterations));
  EXPECT_EQ(TerminationWithMessage(report), "CONVERGENCE: " + report.message);
  EXPECT_EQ(ConvergenceStatus(true, report.termination),
            "converged: yes (CONVERGENCE)");
}

// A chain factors without fill (every block column holds itself and its
// successor); a complete graph factors dense whatever the ordering. Both
// counts are exact, so the comparison is too.
TEST(CholeskyFactorMultiplyAdds, CountsAChainWithoutFillAndACliqueDense) {
  const int n = 10;
  const int b = 6;
  std::vector<std::pair<int, int>> chain;
  for (int i = 0; i + 1 < n; ++i) chain.emplace_back(i, i + 1);
  EXPECT_EQ(CholeskyFactorMultiplyAdds(std::vector<int>(n, b), chain),
            (n - 1) * b * (2.0 * b) * (2.0 * b) + b * b * b);

  std::vector<std::pair<int, int>> clique;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) clique.emplace_back(j, i);
  }
  double dense = 0.0;
  for (int rows = 1; rows <= n; ++rows) dense += b * (rows * b) * (rows * b);
  EXPECT_EQ(CholeskyFactorMultiplyAdds(std::vector<int>(n, b), clique), dense);
  EXPECT_EQ(CholeskyFactorMultiplyAdds({}, {}), 0.0);
}

// Mixed block sizes count each block column by its own size: a 2-block and a
// 3-block joined are eliminated in either order at 2 (2+3)^2 + 3 3^2 or
// 3 (3+2)^2 + 2 2^2; AMD's tie order is its own, so either is right.
TEST(CholeskyFactorMultiplyAdds, WeighsEachBlockBySize) {
  const double count = CholeskyFactorMultiplyAdds({2, 3}, {{0, 1}});
  EXPECT_TRUE(count == 2.0 * 25 + 27 || count == 3.0 * 25 + 8) << count;
}

TEST(MultiStart, KeepsTheLowestFiniteFinalCostAndTheFirstOfEqualOnes) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto run = [](std::vector<double> costs) {
    std::vector<InitStrategy> strategies(costs.size(),
                                         InitStrategy::kDeadReckoning);
    size_t next = 0;
    return SolveFromEach<int>(strategies, [&](InitStrategy, StartRun* start) {
      start->report.final_cost = costs[next];
      return static_cast<int>(next++);
    });
  };
  EXPECT_EQ(run({3.0, 1.0, 2.0}).solution, 1);
  EXPECT_EQ(run({1.0, 1.0}).solution, 0);
  EXPECT_EQ(run({nan, 2.0}).solution, 1);
  EXPECT_EQ(run({2.0, nan}).solution, 0);
  EXPECT_EQ(run({std::numeric_limits<double>::infinity(), 5.0}).kept, 1);
  const MultiStart<int> all = run({4.0, 3.0});
  EXPECT_EQ(all.runs.size(), 2u);
  EXPECT_EQ(all.kept, 1);
  EXPECT_FALSE(LowerFinalCost(nan, 1.0));
  EXPECT_TRUE(LowerFinalCost(1.0, nan));
}

TEST(Accuracy, MaxRmseIsTheLargestRmseWhateverItsUnit) {
  Accuracy accuracy;
  EXPECT_EQ(accuracy.MaxRmse(), 0.0);
  EXPECT_TRUE(std::isnan(accuracy.within_3_sigma));
  accuracy.position_rmse = 0.5;
  accuracy.landmark_rmse = 0.7;
  accuracy.position_max = 9.0;  // not an RMSE
  EXPECT_EQ(accuracy.MaxRmse(), 0.7);
}

}  // namespace
}  // namespace lieslam
