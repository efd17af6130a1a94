// The filter studies (studies/filter_study.h): a trial's figures do not depend
// on the thread count (the stereo sweeps too), and bad options are refused.
#include "studies/filter_study.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "lieslam/gyro_velocity/gyro_velocity_log.h"
#include "testing/command_line.h"

namespace lieslam::filter {
namespace {

TEST(FilterStudy, ResultsAreIdenticalWhateverTheThreadCount) {
  StudyOptions options;
  options.trials = 4;
  options.sweep = "gyro";
  options.levels = {0.05, 0.5};
  const std::string one = StudyCsv(RunFilterStudy(options));
  options.threads = 3;
  EXPECT_EQ(StudyCsv(RunFilterStudy(options)), one);
}

TEST(FilterStudy, RefusesBadOptions) {
  StudyOptions options;
  options.sweep = "wind";
  EXPECT_THROW(RunFilterStudy(options), std::invalid_argument);
  options.sweep = "measurement";
  options.levels = {0.0};
  EXPECT_THROW(RunFilterStudy(options), std::invalid_argument);
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

StudyOptions SmallSweep() {
  StudyOptions options;
  options.trials = 3;
  options.sweep = "velocity";
  options.levels = {0.05, 0.3};
  options.threads = 2;
  return options;
}

// Runs `options` into DIR/whole and as two shards merged into DIR/merged:
// the whole run holds what the in-memory study gives, the merge the same
// trials.csv. Returns the shard folders.
std::vector<std::string> ExpectShardsMergeIntoTheWholeRun(const StudyOptions& options,
                                                          const std::string& dir) {
  StudyRunOptions whole;
  whole.out_dir = dir + "/whole";
  EXPECT_TRUE(RunFilterStudyInFolder(options, whole).finished);
  EXPECT_EQ(Read(dir + "/whole/trials.csv"), StudyCsv(RunFilterStudy(options)));
  std::vector<std::string> shards;
  for (int i = 0; i < 2; ++i) {
    StudyRunOptions shard;
    shard.out_dir = dir + "/shard" + std::to_string(i);
    shard.shard_index = i;
    shard.shard_count = 2;
    const StudyRunStatus status = RunFilterStudyInFolder(options, shard);
    EXPECT_TRUE(status.finished);
    // Jobs j with j % 2 == i.
    const size_t jobs = options.levels.size() * options.trials;
    EXPECT_EQ(status.jobs_planned, (jobs + 1 - i) / 2);
    shards.push_back(shard.out_dir);
  }
  MergeFilterStudy(shards, dir + "/merged");
  EXPECT_EQ(Read(dir + "/merged/trials.csv"), Read(dir + "/whole/trials.csv"));
  return shards;
}

TEST(FilterStudy, ShardsMergeIntoTheUnshardedRunAndAResumeFinishesIt) {
  const std::string dir = testing::MakeTestDirectory();
  const StudyOptions options = SmallSweep();
  StudyRunOptions whole;
  whole.out_dir = dir + "/whole";
  const std::vector<std::string> shards = ExpectShardsMergeIntoTheWholeRun(options, dir);
  EXPECT_EQ(Read(dir + "/merged/summary.md"), Read(dir + "/whole/summary.md"));
  // A run stopped after two whole jobs and part of a third line, resumed.
  const std::string full = Read(dir + "/whole/trials.csv");
  size_t cut = 0;
  for (int line = 0; line < 1 + 2 * 6; ++line) cut = full.find('\n', cut) + 1;
  std::filesystem::create_directories(dir + "/resumed");
  std::filesystem::copy_file(dir + "/whole/run.txt", dir + "/resumed/run.txt");
  std::ofstream(dir + "/resumed/trials.csv") << full.substr(0, cut + 10);
  StudyRunOptions resume;
  resume.out_dir = dir + "/resumed";
  resume.resume = true;
  const StudyRunStatus status = RunFilterStudyInFolder(options, resume);
  EXPECT_TRUE(status.finished);
  EXPECT_EQ(Read(dir + "/resumed/trials.csv"), full);
  // Another run's folder is refused, as is starting over without --resume.
  StudyOptions other = options;
  other.seed = 2;
  EXPECT_THROW(RunFilterStudyInFolder(other, resume), std::runtime_error);
  EXPECT_THROW(RunFilterStudyInFolder(options, whole), std::runtime_error);
  EXPECT_THROW(MergeFilterStudy({shards[0]}, dir + "/partial"), std::runtime_error);
}

TEST(FilterStudy, StereoSweepsAreDeterministicAndPairTheFilters) {
  StudyOptions options;
  options.trials = 3;
  options.sweep = "stereo-attitude";
  options.levels = {0.2, 0.6};
  const std::vector<TrialResult> one = RunFilterStudy(options);
  options.threads = 2;
  const std::vector<TrialResult> two = RunFilterStudy(options);
  ASSERT_EQ(one.size(), 2u * 3u * 4u);
  for (size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].filter, two[i].filter);
    EXPECT_EQ(one[i].attitude_rmse, two[i].attitude_rmse);
    EXPECT_EQ(one[i].position_rmse, two[i].position_rmse);
    EXPECT_TRUE(std::isfinite(one[i].attitude_rmse));
  }
  EXPECT_EQ(one[0].filter, "MEKF-C");
  EXPECT_EQ(one[3].filter, "RIEKF-RL");
  const std::string table = StudySummaryTable(options, one);
  EXPECT_NE(table.find("| RIEKF-C |"), std::string::npos) << table;
  // The folder run and a two-shard merge hold the same rows.
  options.threads = 1;
  ExpectShardsMergeIntoTheWholeRun(options, testing::MakeTestDirectory());
  options.sweep = "stereo-real";
  EXPECT_THROW(RunFilterStudy(options), std::invalid_argument);  // no --data
  options.sweep = "stereo";
  options.bias = true;
  EXPECT_THROW(RunFilterStudy(options), std::invalid_argument);
}

// A stereo-real log without ground truth is refused before any job runs and
// before the folder is made, on any thread count.
TEST(FilterStudy, StereoRealRefusesALogWithoutTruthBeforeItStarts) {
  const std::string dir = testing::MakeTestDirectory();
  gyro_velocity::SimulationOptions simulation;
  simulation.duration = 2.0;
  gyro_velocity::Dataset data = gyro_velocity::Simulate(simulation);
  data.true_poses.clear();
  gyro_velocity::WriteGyroVelocityLog(data, dir + "/no_truth.log");
  StudyOptions options;
  options.sweep = "stereo-real";
  options.levels = {0.0};
  options.trials = 4;
  options.threads = 2;
  options.data = dir + "/no_truth.log";
  EXPECT_THROW(RunFilterStudy(options), std::invalid_argument);
  StudyRunOptions run;
  run.out_dir = dir + "/out";
  EXPECT_THROW(RunFilterStudyInFolder(options, run), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(run.out_dir));
}

}  // namespace
}  // namespace lieslam::filter
