// lieslam slam: one approach of the thesis on a simulated scenario or an IMU
// log, printing the cost and RMSE of every iteration and the final
// evaluation; or, for a gyro-velocity log, the SE(3) stereo problem
// (apps/gyro_velocity_slam.h).
#include <gflags/gflags.h>

#include <cstdio>
#include <exception>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/gyro_velocity_slam.h"
#include "apps/imu_scenario.h"
#include "lieslam/gyro_velocity/gyro_velocity_log.h"
#include "lieslam/imu/batch_slam.h"

DEFINE_int32(approach, 1, "approach of thesis Chapter 5, 1..6");
DEFINE_string(jacobians, "exact",
              "exact (THEORY 3.2/6.2) | thesis (Tables 5.1/5.2 as printed, "
              "corrected D^R and Approach 6)");

namespace lieslam::app {
namespace {

int RunSlamCommand(int /*argc*/, char** /*argv*/) {
  KeepSolverBuffersMapped();
  try {
    if (IsGyroVelocityLog()) {
      return RunGyroVelocitySlam(
          gyro_velocity::ReadGyroVelocityLog(FLAGS_data));
    }
    RejectUnusedCommonFlags();
    const imu::ImuDataset data = LoadOrSimulate();
    const imu::SolveOptions options = SolveOptionsFromFlags(true);
    const imu::JacobianMode mode = imu::ParseJacobianMode(FLAGS_jacobians);
    const imu::SolveReport report =
        imu::RunApproach(FLAGS_approach, mode, data, options);
    std::printf("approach %d, jacobians %s, solver %s: %d states, %d landmarks\n",
                FLAGS_approach, imu::JacobianModeName(mode), FLAGS_solver.c_str(),
                data.num_states(), data.num_landmarks);
    std::printf("%4s %16s %10s %10s %10s %10s %10s %10s\n", "iter", "cost",
                "att[deg]", "vel[m/s]", "pos[m]", "bg[rad/s]", "ba[m/s2]",
                "lmk[m]");
    for (const imu::IterationRecord& r : report.history) {
      std::printf("%4d %16.10g %10.3e %10.3e %10.3e %10.3e %10.3e %10.3e\n",
                  r.iteration, r.cost, r.rmse.attitude_deg, r.rmse.velocity,
                  r.rmse.position, r.rmse.gyro_bias, r.rmse.accel_bias,
                  r.rmse.landmark);
    }
    std::printf("final cost %.12g after %d iterations (%s), %.3f s "
                "(evaluation %.3f s, linear solver %.3f s)\n",
                report.final_cost, report.iterations, report.termination.c_str(),
                report.wall_time, report.evaluation_time,
                report.linear_solver_time);
    if (data.has_truth()) {
      const imu::Rmse& e = report.rmse;
      std::printf("RMSE: attitude %.4g deg, velocity %.4g m/s, position %.4g m, "
                  "gyro bias %.4g rad/s, accel bias %.4g m/s^2, landmarks %.4g m\n",
                  e.attitude_deg, e.velocity, e.position, e.gyro_bias,
                  e.accel_bias, e.landmark);
    }
    return report.converged ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slam: %s\n", e.what());
    return 1;
  }
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kSlam, "slam",
                         "batch IMU + landmark SLAM, one approach (--approach, "
                         "--jacobians, --data or the simulate flags); SE(3) "
                         "stereo SLAM on a gyro_velocity --data log",
                         lieslam::app::RunSlamCommand);
