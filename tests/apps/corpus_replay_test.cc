// Replays the hostile-input corpus tests/corpus/{g2o,log,known_inliers}
// through the command-line tool (the logs of model se3_landmarks,
// se3_landmarks_*.log, through `filter`, the others through `slam`; the
// edge lists through `pgo --known_inliers`): every FILE must fail with
// exit status 1, print exactly the one line in FILE.expected ("FILE:LINE:
// what is wrong", FILE as given on the command line), write no output file
// and print no NaN. Also checks that the corpus holds every failure class of
// bad input for both readers (docs/RELIABILITY.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "testing/command_line.h"

namespace lieslam {
namespace {

using testing::FileExists;
using testing::MakeTestDirectory;
using testing::ReadText;
using testing::RunLieslam;

constexpr const char* kCorpus = "tests/corpus";

// Inputs of one reader, sorted (the tests run from the project root).
std::vector<std::string> CorpusFiles(const std::string& reader,
                                     const std::string& extension) {
  std::vector<std::string> files;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(kCorpus) + "/" + reader)) {
    if (entry.path().extension() == extension) {
      files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string Stem(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

// The logs of model se3_landmarks, which `filter` reads and `slam` refuses.
bool IsSe3LandmarksLog(const std::string& path) {
  return Stem(path).rfind("se3_landmarks_", 0) == 0;
}

// The log corpus of `filter` (se3_landmarks) or of `slam` (the others).
std::vector<std::string> LogFiles(bool se3_landmarks) {
  std::vector<std::string> files = CorpusFiles("log", ".log");
  files.erase(std::remove_if(files.begin(), files.end(),
                             [&](const std::string& file) {
                               return IsSe3LandmarksLog(file) != se3_landmarks;
                             }),
              files.end());
  return files;
}

// Whether `text`, without the echoed input path (nan.g2o), prints a NaN.
bool HasNan(std::string text, const std::string& input) {
  for (size_t at; (at = text.find(input)) != std::string::npos;) {
    text.erase(at, input.size());
  }
  std::transform(text.begin(), text.end(), text.begin(), ::tolower);
  return text.find("nan") != std::string::npos;
}

// `command` is the tool's command line up to the input and the output flag;
// `prefix` what the command puts before the reader's message.
void ReplayCorpus(const std::vector<std::string>& files,
                  const std::string& command, const std::string& prefix) {
  ASSERT_FALSE(files.empty());
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    const std::string dir = MakeTestDirectory();
    const std::string output = dir + "/output";
    const testing::CommandResult result =
        RunLieslam(command + file + " --output=" + output, dir);
    ASSERT_TRUE(FileExists(file + ".expected"));
    EXPECT_EQ(result.err, prefix + ReadText(file + ".expected"));
    EXPECT_EQ(result.exit_status, 1);
    EXPECT_FALSE(FileExists(output));
    EXPECT_FALSE(HasNan(result.out, file)) << result.out;
  }
}

TEST(HostileCorpus, EveryG2oFileFailsWithItsMessage) {
  ReplayCorpus(CorpusFiles("g2o", ".g2o"), "pgo ", "");
}

TEST(HostileCorpus, EveryLogFileFailsWithItsMessage) {
  ReplayCorpus(LogFiles(false), "slam --data=", "slam: ");
}

TEST(HostileCorpus, EverySe3LandmarksLogFailsWithItsMessage) {
  ReplayCorpus(LogFiles(true), "filter --data=", "filter: ");
}

// The lists name edges of data/g2o/intel-cut.g2o (7 edges).
TEST(HostileCorpus, EveryKnownInliersListFailsWithItsMessage) {
  ReplayCorpus(CorpusFiles("known_inliers", ".csv"),
               "pgo data/g2o/intel-cut.g2o --robust=gnc_tls --known_inliers=",
               "");
}

TEST(HostileCorpus, CoversEveryFailureClassForBothReaders) {
  const std::vector<std::string> common = {
      "truncated_line", "extra_fields",   "nan",
      "inf",            "huge_id",        "negative_id",
      "duplicate_id",   "unknown_tag",    "binary_garbage",
      "empty",          "huge_header",    "zero_quaternion",
      "unknown_landmark", "unconstrained_landmark"};
  const auto stems = [](const std::string& reader, const std::string& ext) {
    std::vector<std::string> names;
    for (const std::string& f : CorpusFiles(reader, ext)) {
      names.push_back(Stem(f));
    }
    return names;
  };
  const std::vector<std::string> g2o = stems("g2o", ".g2o");
  const std::vector<std::string> log = stems("log", ".log");
  const auto has = [](const std::vector<std::string>& names,
                      const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  for (const std::string& name : common) {
    EXPECT_TRUE(has(g2o, name)) << "g2o: " << name;
    EXPECT_TRUE(has(log, name)) << "log: " << name;
  }
  // The classes each format words its own way: missing vertices / states,
  // an information matrix that is not SPD / noise sigmas that are not
  // positive; time stamps exist in logs only.
  EXPECT_TRUE(has(g2o, "missing_vertex"));
  EXPECT_TRUE(has(g2o, "information_not_spd"));
  EXPECT_TRUE(has(log, "missing_state"));
  EXPECT_TRUE(has(log, "noise_not_positive"));
  EXPECT_TRUE(has(log, "non_monotonic_time"));
  // The log's gyro_velocity model (format version 2) has its own header and
  // data records: the classes those add, in files named gyro_velocity_*.
  for (const char* name :
       {"nan", "huge_header", "zero_quaternion", "noise_not_positive",
        "non_monotonic_time", "unknown_landmark"}) {
    EXPECT_TRUE(has(log, std::string("gyro_velocity_") + name)) << name;
  }
  // Model se3_landmarks (format version 3): those classes again, and its
  // own records' (the bias walk, the bias prior, the position measurements,
  // the map and the truth, each none or complete).
  for (const char* name :
       {"nan", "huge_header", "zero_quaternion", "noise_not_positive",
        "non_monotonic_time", "unknown_landmark", "needs_version_3",
        "bias_walk_negative", "gyro_bias_prior_not_positive",
        "position_not_reached", "position_out_of_order", "landmark_count",
        "true_pose_count"}) {
    EXPECT_TRUE(has(log, std::string("se3_landmarks_") + name)) << name;
  }
}

}  // namespace
}  // namespace lieslam
