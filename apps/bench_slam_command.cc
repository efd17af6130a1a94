// lieslam bench-slam: solve time of one approach on the scenario, median of
// --repeats runs, with Ceres's breakdown (evaluation vs linear solve). Each
// run builds the problem from the same initial estimate; iteration recording
// is off, so only Ceres's own work is timed.
#include <gflags/gflags.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <vector>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/gyro_velocity_slam.h"
#include "apps/imu_scenario.h"
#include "lieslam/gyro_velocity/gyro_velocity_log.h"
#include "lieslam/imu/batch_slam.h"
#include "lieslam/statistics.h"

DECLARE_int32(approach);
DECLARE_string(jacobians);
DEFINE_int32(repeats, 5, "bench-slam: number of timed solves (median reported)");

namespace lieslam::app {
namespace {

int RunBenchSlamCommand(int /*argc*/, char** /*argv*/) {
  KeepSolverBuffersMapped();
  try {
    if (IsGyroVelocityLog()) {
      return RunGyroVelocityBench(
          gyro_velocity::ReadGyroVelocityLog(FLAGS_data));
    }
    RejectUnusedCommonFlags();
    if (FLAGS_repeats < 1) throw std::invalid_argument("--repeats must be >= 1");
    const imu::ImuDataset data = LoadOrSimulate();
    const imu::JacobianMode mode = imu::ParseJacobianMode(FLAGS_jacobians);
    const imu::SolveOptions options = SolveOptionsFromFlags(false);
    const imu::Estimate initial = imu::Initialize(data);
    std::vector<double> wall, evaluation, linear;
    imu::SolveReport last;
    for (int i = 0; i < FLAGS_repeats; ++i) {
      const auto problem =
          imu::BuildProblem(FLAGS_approach, mode, data, initial);
      last = imu::Solve(*problem, options, data);
      wall.push_back(last.wall_time);
      evaluation.push_back(last.evaluation_time);
      linear.push_back(last.linear_solver_time);
    }
    std::printf("bench-slam: approach %d, jacobians %s, solver %s, %d states, "
                "%d landmarks, %zu measurements, %d iterations, cost %.12g\n",
                FLAGS_approach, imu::JacobianModeName(mode), FLAGS_solver.c_str(),
                data.num_states(), data.num_landmarks, data.measurements.size(),
                last.iterations, last.final_cost);
    std::printf("median of %d: solve %.4f s (evaluation %.4f s, linear solver "
                "%.4f s, other %.4f s); min %.4f s, max %.4f s\n",
                FLAGS_repeats, Median(wall), Median(evaluation), Median(linear),
                Median(wall) - Median(evaluation) - Median(linear),
                *std::min_element(wall.begin(), wall.end()),
                *std::max_element(wall.begin(), wall.end()));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench-slam: %s\n", e.what());
    return 1;
  }
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kBenchSlam, "bench-slam",
                         "time one approach on the scenario (median of "
                         "--repeats), with Ceres's time breakdown",
                         lieslam::app::RunBenchSlamCommand);
