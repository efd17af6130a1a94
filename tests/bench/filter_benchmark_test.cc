// The filter benchmark (bench/filter_benchmark.h): every pass runs and is
// timed, on the Section 4.1.5.1 scenario and on a simulated gyro_velocity
// log for the stereo filters.
#include "bench/filter_benchmark.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "lieslam/gyro_velocity/gyro_velocity_log.h"
#include "lieslam/gyro_velocity/simulator.h"
#include "testing/command_line.h"

namespace lieslam::filter {
namespace {

TEST(FilterBenchmark, TimesEveryPass) {
  const std::vector<FilterTiming> scenario = TimeFilterPasses(1);
  EXPECT_EQ(scenario.size(), 6u);
  gyro_velocity::SimulationOptions options;
  options.duration = 5.0;
  const std::string log = testing::MakeTestDirectory() + "/sim.log";
  gyro_velocity::WriteGyroVelocityLog(gyro_velocity::Simulate(options), log);
  const std::vector<FilterTiming> stereo = TimeStereoFilterPasses(log, 2);
  ASSERT_EQ(stereo.size(), 4u);
  EXPECT_EQ(stereo[1].filter.rfind("RIEKF-C, ", 0), 0u) << stereo[1].filter;
  for (const FilterTiming& t : stereo) {
    EXPECT_GT(t.median_seconds, 0.0);
    EXPECT_GT(t.corrections, 0);
  }
  EXPECT_THROW(TimeStereoFilterPasses(log, 0), std::invalid_argument);
}

}  // namespace
}  // namespace lieslam::filter
