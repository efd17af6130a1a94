// The rows of a Monte Carlo run (studies/monte_carlo_rows.h): the
// trials.csv of data/montecarlo reads back and is written again byte for
// byte, an interrupted last line is dropped, every file of the hostile
// corpus tests/corpus/montecarlo fails with the message of its .expected,
// the iteration rows join the solves they continue, and integers too large
// for an int are refused instead of wrapping around.
#include "studies/monte_carlo_rows.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "lieslam/io/input_error.h"
#include "testing/command_line.h"

namespace lieslam::imu {
namespace {

using ::lieslam::testing::ReadText;

std::map<TrialKey, TrialResult> TrialsOf(const std::string& text) {
  std::istringstream in(text);
  return ReadTrialsCsv(in, "trials.csv");
}

std::string Written(const std::map<TrialKey, TrialResult>& trials) {
  std::string text = kTrialsHeader;
  for (const auto& [key, trial] : trials) text += TrialRows(trial);
  return text;
}

size_t SolveCount(const std::map<TrialKey, TrialResult>& trials) {
  size_t count = 0;
  for (const auto& [key, trial] : trials) count += trial.solves.size();
  return count;
}

TEST(TrialsCsv, AWrittenFileReadsBackAndIsWrittenAgainByteForByte) {
  for (const char* path :
       {"data/montecarlo/trials.csv", "data/montecarlo/trials-nees.csv"}) {
    const std::string text = ReadText(path);
    const std::map<TrialKey, TrialResult> trials = TrialsOf(text);
    EXPECT_EQ(Written(trials), text) << path;
  }
  const std::map<TrialKey, TrialResult> trials =
      TrialsOf(ReadText("data/montecarlo/trials.csv"));
  ASSERT_EQ(trials.size(), 2u);
  const TrialResult& first = trials.begin()->second;
  ASSERT_EQ(first.solves.size(), 4u);
  EXPECT_EQ(first.solves[3].approach, 3);
  EXPECT_EQ(first.solves[3].mode, JacobianMode::kThesis);
  EXPECT_EQ(first.solves[3].iterations, 15);
  EXPECT_TRUE(first.solves[3].converged);
  EXPECT_TRUE(std::isnan(first.solves[3].nees));
}

// The fuzz target found times of 1e24 s and more (over 31 characters with
// their 6 decimals) written cut: another number, which --resume and
// montecarlo-merge would have written back.
TEST(TrialsCsv, ALargeTimeIsWrittenWithEveryDigit) {
  const std::string text = ReadText("data/montecarlo/trials.csv");
  const std::string header_and_row =
      text.substr(0, text.find('\n', text.find('\n') + 1));
  const std::map<TrialKey, TrialResult> trials = TrialsOf(
      header_and_row.substr(0, header_and_row.rfind(',') + 1) + "1e40\n");
  ASSERT_EQ(SolveCount(trials), 1u);
  EXPECT_EQ(trials.begin()->second.solves[0].time, 1e40);
  const std::string written = Written(trials);
  EXPECT_NE(written.find(",10000000000000000303786028427003666890752.000000\n"),
            std::string::npos)
      << written;
  EXPECT_EQ(Written(TrialsOf(written)), written);
  EXPECT_EQ(Seconds(0.0123456789), "0.012346");
}

TEST(TrialsCsv, AnInterruptedLastLineIsDroppedAndNoCompleteLineIsNoRows) {
  const std::string text = ReadText("data/montecarlo/trials.csv");
  const size_t last_line = text.rfind('\n', text.size() - 2) + 1;
  EXPECT_EQ(SolveCount(TrialsOf(text.substr(0, last_line + 20))), 7u);
  const std::string header = kTrialsHeader;
  for (const std::string& prefix :
       {std::string(), header.substr(0, 30), header}) {
    EXPECT_TRUE(TrialsOf(prefix).empty()) << prefix;
  }
}

TEST(TrialsCsv, EveryFileOfTheHostileCorpusFailsWithItsMessage) {
  std::vector<std::string> files;
  for (const auto& entry :
       std::filesystem::directory_iterator("tests/corpus/montecarlo")) {
    if (entry.path().extension() == ".csv") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    std::ifstream in(file);
    try {
      ReadTrialsCsv(in, file);
      ADD_FAILURE() << "no error";
    } catch (const InputError& error) {
      EXPECT_EQ(std::string(error.what()) + "\n", ReadText(file + ".expected"));
    }
  }
}

TEST(IterationsCsv, RowsJoinTheSolvesTheyContinueAndBadRowsNameTheirLine) {
  std::map<TrialKey, TrialResult> trials =
      TrialsOf(ReadText("data/montecarlo/trials.csv"));
  std::ifstream iterations("data/montecarlo/iterations.csv");
  ReadIterationsCsv(iterations, "iterations.csv", &trials);
  for (const auto& [key, trial] : trials) {
    for (const SolveResult& solve : trial.solves) {
      EXPECT_EQ(solve.history.size(),
                static_cast<size_t>(solve.iterations) + 1);
    }
  }
  EXPECT_EQ(IterationRows(trials.begin()->second) +
                IterationRows(std::next(trials.begin())->second),
            ReadText("data/montecarlo/iterations.csv")
                .substr(std::string(kIterationsHeader).size()));

  // Rows of a trial that trials.csv lacks, or that skip an iteration, are
  // what an interruption leaves: left out.
  std::map<TrialKey, TrialResult> fresh =
      TrialsOf(ReadText("data/montecarlo/trials.csv"));
  std::istringstream others(std::string(kIterationsHeader) +
                            "gyro,5,0.3,0,1,exact,0,1,1,1,1,1,1,1\n"
                            "gyro,0,0.05,0,1,exact,1,1,1,1,1,1,1,1\n");
  ReadIterationsCsv(others, "others", &fresh);
  for (const auto& [key, trial] : fresh) {
    for (const SolveResult& solve : trial.solves) {
      EXPECT_TRUE(solve.history.empty());
    }
  }
  std::istringstream bad(std::string(kIterationsHeader) +
                         "gyro,0,0.05,0,1,exact,0,1,1,1,1,1,1,1\n"
                         "gyro,0,0.05,0,1,exact,1,x,1,1,1,1,1,1\n");
  try {
    ReadIterationsCsv(bad, "bad", &fresh);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(), "bad:3: cost must be a number, got 'x'");
  }
}

TEST(MonteCarloRows, IntegersThatAnIntCannotHoldAreRefused) {
  int value = 0;
  EXPECT_TRUE(ParseInt("-2147483648", &value));
  EXPECT_EQ(value, INT_MIN);
  EXPECT_FALSE(ParseInt("2147483648", &value));
  EXPECT_FALSE(ParseInt("4294967297", &value));
  EXPECT_FALSE(ParseInt("99999999999999999999", &value));
  EXPECT_FALSE(ParseInt("3x", &value));
  EXPECT_THROW(ParseTrialKey("gyro:4294967296:0"), std::invalid_argument);
}

}  // namespace
}  // namespace lieslam::imu
