// lieslam bench-slam: one timed solve from each start it accepts, and the
// --scaling table (three lengths, the steady-state iteration time per state
// compared on the last line), on trajectories short enough for a unit test.
#include <gtest/gtest.h>

#include <string>

#include "testing/command_line.h"

namespace lieslam {
namespace {

using testing::MakeTestDirectory;
using testing::RunLieslam;

int CountOf(const std::string& text, const std::string& what) {
  int count = 0;
  for (size_t at = text.find(what); at != std::string::npos;
       at = text.find(what, at + 1)) {
    ++count;
  }
  return count;
}

TEST(BenchSlam, TimesTheSolveFromEachStart) {
  const std::string dir = MakeTestDirectory();
  for (const char* init : {"dead_reckoning", "truth",
                           "incremental --window_length=0.5s --window_lag=0"}) {
    const testing::CommandResult r = RunLieslam(
        std::string("bench-slam --duration=1 --repeats=2 --init=") + init, dir);
    EXPECT_EQ(r.exit_status, 0) << init << "\n" << r.err;
    const std::string name = std::string(init).substr(0, std::string(init).find(' '));
    EXPECT_NE(r.out.find("init " + name + " "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("median of 2: solve "), std::string::npos) << r.out;
  }
}

TEST(BenchSlam, ScalingPrintsThreeLengthsAndTheirPerStateRatio) {
  const std::string dir = MakeTestDirectory();
  // 0.2 s at 100 Hz: 21, 201 and 2001 states.
  const testing::CommandResult r = RunLieslam(
      "bench-slam --scaling --duration=0.2 --repeats=1 --init=truth "
      "--solver=gauss_newton",
      dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("init truth, median of 1"), std::string::npos) << r.out;
  for (const char* states : {"\n| 21 |", "\n| 201 |", "\n| 2001 |"}) {
    EXPECT_NE(r.out.find(states), std::string::npos) << states << "\n" << r.out;
  }
  EXPECT_EQ(CountOf(r.out, " | yes | "), 3) << r.out;
  EXPECT_NE(r.out.find("later iteration per state: "), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(" x the time for 95.3 x the states\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("per state, 2001 against 21 states: later iteration "),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("inf"), std::string::npos) << r.out;
}

// With no iteration there is nothing per iteration to compare: dashes, not
// NaN.
TEST(BenchSlam, ScalingWithoutIterationsPrintsDashes) {
  const std::string dir = MakeTestDirectory();
  const testing::CommandResult r = RunLieslam(
      "bench-slam --scaling --duration=0.2 --repeats=1 --init=truth "
      "--max_iterations=0",
      dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_EQ(r.out.find("later iteration per state: "), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("later iteration - (step solve -, rest -)"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
}

TEST(BenchSlam, ScalingRefusesALongestRunOverTheSimulatorsLimit) {
  const std::string dir = MakeTestDirectory();
  // 100 x 1e5 s at 100 Hz: 1e9 states, refused before any solve.
  const testing::CommandResult r =
      RunLieslam("bench-slam --scaling --duration=1e5", dir);
  EXPECT_EQ(r.exit_status, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err,
            "bench-slam: --scaling (100 x --duration): duration 1e+07 s x "
            "rate 100 Hz = 1e+09 steps; a simulated run has 0 to 1e+06\n");
}

TEST(BenchSlam, RejectsCompareAndABadLag) {
  const std::string dir = MakeTestDirectory();
  const testing::CommandResult compare =
      RunLieslam("bench-slam --duration=1 --init=compare", dir);
  EXPECT_NE(compare.exit_status, 0);
  EXPECT_NE(compare.err.find("--init=compare solves from several starts"),
            std::string::npos)
      << compare.err;
  const testing::CommandResult lag =
      RunLieslam("bench-slam --duration=1 --window_lag=-3", dir);
  EXPECT_NE(lag.exit_status, 0);
  EXPECT_NE(lag.err.find("--window_lag must be >= -1"), std::string::npos)
      << lag.err;
}

}  // namespace
}  // namespace lieslam
