// The filter studies (studies/filter_study.h): a trial's figures do not depend
// on the thread count, and bad options are refused.
#include "studies/filter_study.h"

#include <gtest/gtest.h>

#include <stdexcept>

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

}  // namespace
}  // namespace lieslam::filter
