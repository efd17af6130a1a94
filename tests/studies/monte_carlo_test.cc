// lieslam montecarlo on a tiny sweep (2 levels x 2 trials x 6 approaches x 2
// Jacobian modes, a 1 s scenario): reproducible files whatever the thread
// count, shards merged equal to one run, --resume after an interruption, and
// --only rerunning one trial; and a run killed by SIGINT or SIGKILL.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "studies/monte_carlo.h"
#include "testing/command_line.h"

namespace lieslam::imu {
namespace {

using ::lieslam::testing::FileExists;
using ::lieslam::testing::MakeTestDirectory;
using ::lieslam::testing::ReadText;
using ::lieslam::testing::RunLieslam;
using ::lieslam::testing::WriteText;

const char kTinySweep[] =
    "montecarlo --sweep=gyro --levels=0.05:0.05:0.1 --trials=2 --duration=1 "
    "--num_landmarks=4 --seed=7 ";

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) lines.push_back(line);
  return lines;
}

// The file with its wall-time column removed: the only column that differs
// between runs (docs/MONTE_CARLO.md).
std::string WithoutTime(const std::string& path, const std::string& column) {
  const std::vector<std::string> lines = Lines(ReadText(path));
  EXPECT_FALSE(lines.empty()) << path;
  if (lines.empty()) return "";
  std::vector<std::string> header;
  std::istringstream names(lines[0]);
  for (std::string name; std::getline(names, name, ',');) header.push_back(name);
  size_t drop = header.size();
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == column) drop = i;
  }
  EXPECT_LT(drop, header.size()) << column << " not in " << path;
  std::string out;
  for (const std::string& line : lines) {
    std::istringstream fields(line);
    size_t i = 0;
    for (std::string field; std::getline(fields, field, ','); ++i) {
      if (i != drop) out += field + ",";
    }
    out += "\n";
  }
  return out;
}

void ExpectSameResults(const std::string& a, const std::string& b) {
  EXPECT_EQ(ReadText(a + "/iterations.csv"), ReadText(b + "/iterations.csv"));
  EXPECT_EQ(WithoutTime(a + "/trials.csv", "time_s"),
            WithoutTime(b + "/trials.csv", "time_s"));
  EXPECT_EQ(WithoutTime(a + "/summary.csv", "mean_time_s"),
            WithoutTime(b + "/summary.csv", "mean_time_s"));
  EXPECT_EQ(ReadText(a + "/run.json"), ReadText(b + "/run.json"));
}

void RunOrFail(const std::string& args, const std::string& dir) {
  const auto result = RunLieslam(args, dir);
  ASSERT_EQ(result.exit_status, 0) << args << "\n" << result.err;
}

TEST(MonteCarloTest, LevelsAndSeedsAreAsDocumented) {
  EXPECT_EQ(LevelValues(DefaultLevelRange(NoiseSweep::kGyro)).size(), 20u);
  EXPECT_EQ(LevelValues(DefaultLevelRange(NoiseSweep::kAccelBias)).size(), 20u);
  EXPECT_DOUBLE_EQ(LevelValues(DefaultLevelRange(NoiseSweep::kLandmark)).back(),
                   1.0);
  EXPECT_THROW(ParseLevelRange("0:0.005:0.1"), std::invalid_argument);
  EXPECT_THROW(ParseLevelRange("0.1:0.1"), std::invalid_argument);
  const TrialKey key{NoiseSweep::kAccel, 3, 4};
  EXPECT_EQ(TrialSeed(1, key), TrialSeed(1, key));
  EXPECT_NE(TrialSeed(1, key), TrialSeed(2, key));
  EXPECT_NE(TrialSeed(1, key), TrialSeed(1, {NoiseSweep::kAccel, 4, 3}));
  EXPECT_EQ(ParseApproachList("2-4,6"), (std::vector<int>{2, 3, 4, 6}));
}

TEST(MonteCarloTest, RunsAreIdenticalWhateverTheThreadCount) {
  const std::string dir = MakeTestDirectory();
  RunOrFail(std::string(kTinySweep) + "--threads=1 --out=" + dir + "/a", dir);
  RunOrFail(std::string(kTinySweep) + "--threads=1 --out=" + dir + "/b", dir);
  RunOrFail(std::string(kTinySweep) + "--threads=2 --out=" + dir + "/c", dir);
  // 2 levels x 2 trials x 6 approaches x 2 modes, plus the header.
  EXPECT_EQ(Lines(ReadText(dir + "/a/trials.csv")).size(), 1u + 48u);
  EXPECT_EQ(Lines(ReadText(dir + "/a/summary.csv")).size(), 1u + 24u);
  ExpectSameResults(dir + "/a", dir + "/b");
  ExpectSameResults(dir + "/a", dir + "/c");
}

TEST(MonteCarloTest, MergedShardsEqualTheUnshardedRun) {
  const std::string dir = MakeTestDirectory();
  RunOrFail(std::string(kTinySweep) + "--out=" + dir + "/all", dir);
  RunOrFail(std::string(kTinySweep) + "--shard=0/2 --out=" + dir + "/s0", dir);
  RunOrFail(std::string(kTinySweep) + "--shard=1/2 --out=" + dir + "/s1", dir);
  EXPECT_EQ(Lines(ReadText(dir + "/s0/trials.csv")).size(), 1u + 24u);
  RunOrFail("montecarlo-merge --out=" + dir + "/merged " + dir + "/s0 " + dir +
                "/s1",
            dir);
  ExpectSameResults(dir + "/all", dir + "/merged");
  // A missing shard is an error, not a smaller result.
  const auto partial =
      RunLieslam("montecarlo-merge --out=" + dir + "/bad " + dir + "/s0", dir);
  EXPECT_NE(partial.exit_status, 0);
  EXPECT_EQ(partial.err, "montecarlo-merge: 2 of 4 trials present\n");
}

TEST(MonteCarloTest, ResumeAfterAnInterruptionGivesTheSameFiles) {
  const std::string dir = MakeTestDirectory();
  RunOrFail(std::string(kTinySweep) + "--out=" + dir + "/full", dir);
  RunOrFail(std::string(kTinySweep) + "--out=" + dir + "/cut", dir);
  // Interrupted while writing the second trial's rows: its 12 solve rows are
  // incomplete and the last one is cut mid-line.
  const std::vector<std::string> rows =
      Lines(ReadText(dir + "/cut/trials.csv"));
  std::string prefix;
  for (size_t i = 0; i < 1 + 12 + 5; ++i) prefix += rows[i] + "\n";
  prefix += rows[18].substr(0, rows[18].size() / 2);
  WriteText(dir + "/cut/trials.csv", prefix);
  std::remove((dir + "/cut/summary.csv").c_str());
  const auto resumed =
      RunLieslam(std::string(kTinySweep) + "--resume --out=" + dir + "/cut", dir);
  ASSERT_EQ(resumed.exit_status, 0) << resumed.err;
  EXPECT_EQ(Lines(resumed.err).at(0), "montecarlo: resumed at trial 2 of 4 in " +
                                           dir + "/cut (1 complete)");
  ExpectSameResults(dir + "/full", dir + "/cut");
  // The first trial was kept, not redone: its wall times are unchanged.
  EXPECT_EQ(Lines(ReadText(dir + "/cut/trials.csv"))[1], rows[1]);
  // Resuming a finished run says so (a log is never empty) and keeps it.
  const auto again =
      RunLieslam(std::string(kTinySweep) + "--resume --out=" + dir + "/cut", dir);
  ASSERT_EQ(again.exit_status, 0) << again.err;
  EXPECT_EQ(again.err, "montecarlo: nothing left to do: all 4 trials complete "
                       "in " + dir + "/cut\n");
  ExpectSameResults(dir + "/full", dir + "/cut");
  const auto fresh = RunLieslam(std::string(kTinySweep) + "--out=" + dir + "/cut", dir);
  ASSERT_EQ(fresh.exit_status, 0) << fresh.err;
  EXPECT_EQ(Lines(fresh.err).at(0), "montecarlo: starting 4 trials in " + dir + "/cut");
}

// Starts "$LIESLAM_BINARY ARGS" (split at spaces, output to `log`) and
// returns its process id.
pid_t Spawn(const std::string& args, const std::string& log) {
  const char* binary = std::getenv("LIESLAM_BINARY");
  EXPECT_NE(binary, nullptr);
  std::vector<std::string> words = {binary};
  std::istringstream split(args);
  for (std::string word; split >> word;) words.push_back(word);
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// Every line ends with '\n' and has as many fields as the header.
void ExpectCompleteRows(const std::string& path) {
  const std::string text = ReadText(path);
  ASSERT_FALSE(text.empty()) << path;
  EXPECT_EQ(text.back(), '\n') << path << " ends mid-line";
  const std::vector<std::string> lines = Lines(text);
  const auto fields = [](const std::string& line) {
    return std::count(line.begin(), line.end(), ',');
  };
  for (const std::string& line : lines) {
    EXPECT_EQ(fields(line), fields(lines[0])) << path << ": " << line;
  }
}

// A run killed (SIGINT, or SIGKILL) once a few trials are on disk: what it
// wrote is complete rows, and --resume finishes it with the uninterrupted
// run's files (apart from the wall-time columns).
class MonteCarloInterruptTest : public ::testing::TestWithParam<int> {};

TEST_P(MonteCarloInterruptTest, LeavesCompleteRowsAndResumeFinishes) {
  const int signal_number = GetParam();
  // 4 levels x 2 trials x 2 solves (Approaches 1 and 3, exact Jacobians):
  // about 0.5 s in Release, so that there is a middle to interrupt.
  const std::string sweep =
      "montecarlo --sweep=gyro --levels=0.05:0.05:0.2 --trials=2 "
      "--approaches=1,3 --jacobians=exact --duration=1 --num_landmarks=4 "
      "--seed=7 --threads=1 ";
  const std::string dir = MakeTestDirectory();
  RunOrFail(sweep + "--out=" + dir + "/full", dir);
  const std::string cut = dir + "/cut";
  const pid_t pid = Spawn(sweep + "--out=" + cut, dir + "/cut.log");
  ASSERT_GT(pid, 0);
  // Wait for the first trial's 2 rows (after the header), then signal.
  int status = 0;
  bool exited = false;
  for (int polls = 0; polls < 20000; ++polls) {
    if (Lines(ReadText(cut + "/trials.csv")).size() >= 3) break;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    ::usleep(500);
  }
  ASSERT_FALSE(exited) << "the run ended before it could be interrupted";
  ASSERT_EQ(::kill(pid, signal_number), 0);
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  if (signal_number == SIGINT) {
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    EXPECT_NE(ReadText(dir + "/cut.log")
                  .find("; rerun with --resume to finish"),
              std::string::npos)
        << ReadText(dir + "/cut.log");
  } else {
    ASSERT_TRUE(WIFSIGNALED(status));
  }
  EXPECT_FALSE(FileExists(cut + "/summary.csv"));
  ExpectCompleteRows(cut + "/trials.csv");
  ExpectCompleteRows(cut + "/iterations.csv");
  const size_t kept = Lines(ReadText(cut + "/trials.csv")).size();
  EXPECT_LT(kept, Lines(ReadText(dir + "/full/trials.csv")).size());
  RunOrFail(sweep + "--resume --out=" + cut, dir);
  ExpectSameResults(dir + "/full", cut);
}

INSTANTIATE_TEST_SUITE_P(Signals, MonteCarloInterruptTest,
                         ::testing::Values(SIGINT, SIGKILL),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(info.param == SIGINT ? "SIGINT"
                                                                   : "SIGKILL");
                         });

// Resuming with other parameters would mix two experiments in one file: it
// is refused in one line, and the existing files are left as they were.
TEST(MonteCarloTest, ResumeWithOtherParametersIsRefused) {
  const std::string dir = MakeTestDirectory();
  RunOrFail(std::string(kTinySweep) + "--out=" + dir + "/run", dir);
  const std::string trials = ReadText(dir + "/run/trials.csv");
  const auto resumed = RunLieslam(
      std::string(kTinySweep) + "--trials=3 --resume --out=" + dir + "/run",
      dir);
  EXPECT_NE(resumed.exit_status, 0);
  EXPECT_NE(resumed.err.find(dir + "/run/run.json: --resume with different "
                                   "parameters"),
            std::string::npos)
      << resumed.err;
  EXPECT_EQ(Lines(resumed.err).size(), 1u) << resumed.err;
  EXPECT_EQ(ReadText(dir + "/run/trials.csv"), trials);
}

// A complete row that does not parse is damage, not an interruption: --resume
// and montecarlo-merge stop at it with its line instead of rerunning or
// missing its trial.
TEST(MonteCarloTest, ADamagedRowStopsResumeAndMergeWithItsLine) {
  const std::string dir = MakeTestDirectory();
  RunOrFail(std::string(kTinySweep) + "--out=" + dir + "/run", dir);
  std::vector<std::string> rows = Lines(ReadText(dir + "/run/trials.csv"));
  rows[2].replace(0, rows[2].find(','), "wind");
  std::string damaged;
  for (const std::string& row : rows) damaged += row + "\n";
  WriteText(dir + "/run/trials.csv", damaged);
  const std::string message =
      dir + "/run/trials.csv:3: sweep must be gyro, accel, gyro_bias, "
            "accel_bias or landmark, got 'wind'\n";
  const auto merged =
      RunLieslam("montecarlo-merge --out=" + dir + "/merged " + dir + "/run", dir);
  EXPECT_EQ(merged.exit_status, 1);
  EXPECT_EQ(merged.err, "montecarlo-merge: " + message);
  const auto resumed =
      RunLieslam(std::string(kTinySweep) + "--resume --out=" + dir + "/run", dir);
  EXPECT_EQ(resumed.exit_status, 1);
  EXPECT_EQ(resumed.err, "montecarlo: " + message);
  EXPECT_EQ(ReadText(dir + "/run/trials.csv"), damaged);
}

TEST(MonteCarloTest, OnlyRerunsOneTrialAlone) {
  const std::string dir = MakeTestDirectory();
  RunOrFail(std::string(kTinySweep) + "--out=" + dir + "/full", dir);
  RunOrFail(std::string(kTinySweep) + "--only=gyro:1:0 --out=" + dir + "/one",
            dir);
  const std::string full = WithoutTime(dir + "/full/trials.csv", "time_s");
  const std::vector<std::string> one =
      Lines(WithoutTime(dir + "/one/trials.csv", "time_s"));
  ASSERT_EQ(one.size(), 1u + 12u);
  for (size_t i = 1; i < one.size(); ++i) {
    EXPECT_NE(full.find(one[i] + "\n"), std::string::npos) << one[i];
    EXPECT_EQ(one[i].rfind("gyro,1,0.10000000000000001,0,", 0), 0u) << one[i];
  }
}

// The data of the equivalence tests below: 2 s, 4 landmarks, seed 11.
Dataset EquivalenceScenario(double gyro_noise) {
  SimulationOptions scenario;
  scenario.duration = 2.0;
  scenario.num_landmarks = 4;
  scenario.noise.gyro = gyro_noise;
  scenario.seed = 11;
  return Simulate(scenario);
}

// RunTrial solves each exact-mode manifold once and copies the rows to the
// other approaches on it; that is only right if separate solves of those
// approaches agree bit for bit, at every iteration, also at a noise level
// where the solves do not converge.
TEST(MonteCarloTest, ExactApproachesOnOneManifoldGiveIdenticalSolves) {
  for (double gyro_noise : {0.05, 1.0}) {
    const Dataset data = EquivalenceScenario(gyro_noise);
    SolveOptions options;
    options.solver = SolverKind::kGaussNewton;
    options.max_iterations = 30;
    options.record_iterations = true;
    std::vector<Solution> reports;
    for (int approach = 1; approach <= kNumApproaches; ++approach) {
      reports.push_back(RunApproach(approach, JacobianMode::kExact, data, options));
    }
    for (int approach = 1; approach <= kNumApproaches; ++approach) {
      const int first = ApproachPerturbation(approach) == Perturbation::kRight ? 1 : 3;
      const Solution& a = reports[first - 1];
      const Solution& b = reports[approach - 1];
      EXPECT_EQ(a.report.final_cost, b.report.final_cost)
          << approach << " " << gyro_noise;
      EXPECT_EQ(a.report.iterations, b.report.iterations)
          << approach << " " << gyro_noise;
      EXPECT_EQ(EstimateDistance(a.estimate, b.estimate), 0.0) << approach;
      ASSERT_EQ(a.history.size(), b.history.size()) << approach;
      for (size_t i = 0; i < a.history.size(); ++i) {
        EXPECT_EQ(a.history[i].cost, b.history[i].cost) << approach << " " << i;
        EXPECT_EQ(a.history[i].accuracy.position_rmse, b.history[i].accuracy.position_rmse)
            << approach << " " << i;
        EXPECT_EQ(a.history[i].accuracy.attitude_rmse_deg,
                  b.history[i].accuracy.attitude_rmse_deg)
            << approach << " " << i;
      }
    }
  }
}

// Thesis mode: Approaches 4 to 6 rotate the measurement residual and its
// whitening by the same C_op, so their normal equations equal those of 1 to 3
// (docs/THEORY.md, section 4) and the sweep copies their rows. Solved separately,
// they must follow the same iterates up to rounding: 1e-9 relative on the
// cost and RMSE leaves five orders of magnitude over the 1e-13 to 1e-12
// measured, and far less than any difference the figures could show.
TEST(MonteCarloTest, ThesisApproachesFourToSixEqualOneToThree) {
  for (double gyro_noise : {0.05, 1.0}) {
    const Dataset data = EquivalenceScenario(gyro_noise);
    SolveOptions options;
    options.solver = SolverKind::kGaussNewton;
    options.max_iterations = 30;
    for (int approach = 1; approach <= 3; ++approach) {
      const Solution a =
          RunApproach(approach, JacobianMode::kThesis, data, options);
      const Solution b =
          RunApproach(approach + 3, JacobianMode::kThesis, data, options);
      const auto near = [](double x, double y) {
        return std::abs(x - y) <= 1e-9 * std::max(std::abs(x), std::abs(y));
      };
      EXPECT_EQ(a.report.iterations, b.report.iterations)
          << approach << " " << gyro_noise;
      EXPECT_TRUE(near(a.report.final_cost, b.report.final_cost))
          << approach << " " << gyro_noise << ": " << a.report.final_cost
          << " vs " << b.report.final_cost;
      EXPECT_TRUE(near(a.accuracy.attitude_rmse_deg, b.accuracy.attitude_rmse_deg)) << approach;
      EXPECT_TRUE(near(a.accuracy.position_rmse, b.accuracy.position_rmse)) << approach;
      EXPECT_TRUE(near(a.accuracy.gyro_bias_rmse, b.accuracy.gyro_bias_rmse)) << approach;
    }
  }
}

// A sweep that solves every approach writes, up to rounding, what the default
// sweep copies: the same iteration counts and convergence flags.
TEST(MonteCarloTest, SolvingEveryApproachChangesNothingButRounding) {
  const std::string shared = MakeTestDirectory();
  const std::string every = MakeTestDirectory();
  RunOrFail(std::string(kTinySweep) + "--out=" + shared, shared);
  RunOrFail(std::string(kTinySweep) + "--solve_every_approach --out=" + every,
            every);
  const auto columns = [](const std::string& path) {
    std::vector<std::string> keys;
    for (const std::string& line : Lines(ReadText(path))) {
      std::vector<std::string> fields;
      std::istringstream stream(line);
      for (std::string f; std::getline(stream, f, ',');) fields.push_back(f);
      // sweep, level_index, level, trial, approach, jacobians, (cost),
      // iterations, converged.
      if (fields.size() > 8) {
        keys.push_back(fields[0] + fields[1] + fields[3] + fields[4] +
                       fields[5] + "," + fields[7] + "," + fields[8]);
      }
    }
    return keys;
  };
  EXPECT_EQ(columns(shared + "/trials.csv"), columns(every + "/trials.csv"));
}

// Wilson-Hilferty against chi2_inv(0.025 | 0.975, 30) = 16.7908, 46.9792.
TEST(MonteCarloTest, AverageNeesBoundsAreChiSquareQuantiles) {
  const auto [lower, upper] = AverageNeesBounds(15, 2);
  EXPECT_NEAR(lower, 16.7908 / 2, 1e-3 * 16.7908 / 2);
  EXPECT_NEAR(upper, 46.9792 / 2, 1e-3 * 46.9792 / 2);
}

TEST(MonteCarloTest, NeesIsComputedOnlyWhenAsked) {
  const std::string dir = MakeTestDirectory();
  RunOrFail(std::string(kTinySweep) + "--out=" + dir + "/plain", dir);
  RunOrFail(std::string(kTinySweep) + "--nees --out=" + dir + "/nees", dir);
  const std::vector<std::string> plain =
      Lines(ReadText(dir + "/plain/trials.csv"));
  const std::vector<std::string> nees =
      Lines(ReadText(dir + "/nees/trials.csv"));
  ASSERT_EQ(plain.size(), nees.size());
  for (size_t i = 1; i < nees.size(); ++i) {
    // The nees column is the one before time_s.
    const std::string value = [](const std::string& row) {
      const size_t end = row.rfind(',');
      return row.substr(row.rfind(',', end - 1) + 1,
                        end - row.rfind(',', end - 1) - 1);
    }(nees[i]);
    EXPECT_GT(std::stod(value), 0.0) << nees[i];
    // Absent, not "nan": the field before time_s is empty.
    EXPECT_EQ(plain[i].find("nan"), std::string::npos) << plain[i];
    EXPECT_NE(plain[i].find(",,"), std::string::npos) << plain[i];
  }
}

TEST(MonteCarloTest, BadFlagsGiveOneLineErrors) {
  const std::string dir = MakeTestDirectory();
  for (const std::string args :
       {"--sweep=wind", "--levels=0:1:2", "--approaches=0-3", "--shard=2/2",
        "--only=gyro:5:0", "--jacobians=fast"}) {
    const auto result = RunLieslam(std::string(kTinySweep) + args + " --out=" +
                                       dir + "/x",
                                   dir);
    EXPECT_EQ(result.exit_status, 1) << args;
    EXPECT_EQ(Lines(result.err).size(), 1u) << args << ": " << result.err;
    EXPECT_EQ(result.err.rfind("montecarlo: ", 0), 0u) << result.err;
  }
  EXPECT_FALSE(FileExists(dir + "/x/summary.csv"));
}

}  // namespace
}  // namespace lieslam::imu
