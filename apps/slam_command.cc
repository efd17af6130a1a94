// lieslam slam: one approach of the thesis on a simulated scenario or a log;
// prints the cost and RMSE of every iteration and the final evaluation, and
// with --output writes the estimate as CSV.
#include <gflags/gflags.h>

#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/imu_scenario.h"
#include "lieslam/imu/batch_slam.h"
#include "lieslam/io/atomic_file.h"
#include "lieslam/io/input_error.h"

DEFINE_int32(approach, 1, "approach of thesis Chapter 5, 1..6");
DEFINE_string(jacobians, "exact",
              "exact (THEORY 3.2/6.2) | thesis (Tables 5.1/5.2 as printed, "
              "corrected D^R and Approach 6)");

namespace lieslam::app {
namespace {

// --output: one row per state and per landmark, every double with %.17g;
// `converged` is 1 or 0 on every row (0: the last estimate of a solve that
// hit its iteration limit). Landmark rows fill the position columns only.
void WriteEstimateCsv(const imu::Estimate& estimate, bool converged,
                      const std::string& path) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "type,index,converged,qx,qy,qz,qw,vx,vy,vz,px,py,pz,bgx,bgy,bgz,bax,"
         "bay,baz\n";
  char buffer[32];
  const auto number = [&buffer](double x) {
    std::snprintf(buffer, sizeof(buffer), "%.17g", x);
    return std::string(buffer);
  };
  for (size_t k = 0; k < estimate.states.size(); ++k) {
    const ExtendedPoseBiasd& x = estimate.states[k];
    out << "state," << k << ',' << converged;
    const Eigen::Vector4d q = x.quaternion().coeffs();
    for (int i = 0; i < 4; ++i) out << ',' << number(q(i));
    for (int i = 0; i < 12; ++i) out << ',' << number(x.vectors()(i));
    out << '\n';
  }
  for (size_t j = 0; j < estimate.landmarks.size(); ++j) {
    const Eigen::Vector3d& p = estimate.landmarks[j];
    out << "landmark," << j << ',' << converged << ",,,,,,,,"
        << number(p.x()) << ',' << number(p.y()) << ',' << number(p.z())
        << ",,,,,,\n";
  }
  file.Commit();
}

// Throws InputError ("DATA: landmark ...") for landmarks that nothing
// measures: a singular problem, refused before solving.
void RejectUnconstrainedLandmarks(imu::SlamProblem& problem,
                                  const imu::ImuDataset& data) {
  const std::vector<int> free = imu::UnconstrainedLandmarks(problem);
  if (free.empty()) return;
  std::string list;
  for (size_t k = 0; k < free.size() && k < 5; ++k) {
    list += (k ? ", " : "") + std::to_string(free[k]);
  }
  if (free.size() > 5) list += ", ...";
  throw InputError(FLAGS_data.empty() ? "simulated data" : FLAGS_data, 0,
                   std::to_string(free.size()) + " of " +
                       std::to_string(data.num_landmarks) +
                       " landmarks have no measurement (" + list +
                       "): their positions are unconstrained and the problem "
                       "is singular");
}

int RunSlamCommand(int /*argc*/, char** /*argv*/) {
  KeepSolverBuffersMapped();
  try {
    RejectUnusedCommonFlags(/*writes_output=*/true);
    const imu::ImuDataset data = LoadOrSimulate();
    const imu::SolveOptions options = SolveOptionsFromFlags(true);
    const imu::JacobianMode mode = imu::ParseJacobianMode(FLAGS_jacobians);
    const std::unique_ptr<imu::SlamProblem> problem = imu::BuildProblem(
        FLAGS_approach, mode, data, imu::Initialize(data));
    RejectUnconstrainedLandmarks(*problem, data);
    const imu::SolveReport report = imu::Solve(*problem, options, data);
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
    std::printf("converged: %s\n", report.converged ? "yes" : "no");
    if (!FLAGS_output.empty()) {
      WriteEstimateCsv(report.estimate, report.converged, FLAGS_output);
    }
    if (!report.converged) {
      std::fprintf(stderr, "slam: not converged (%s after %d iterations)%s\n",
                   report.termination.c_str(), report.iterations,
                   FLAGS_output.empty()
                       ? ""
                       : "; --output holds the last estimate, converged = 0");
      return kExitNotConverged;
    }
    return kExitSuccess;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slam: %s\n", e.what());
    return kExitFailure;
  }
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kSlam, "slam",
                         "batch IMU + landmark SLAM, one approach (--approach, "
                         "--jacobians, --data or the simulate flags; --output "
                         "writes the estimate as CSV)",
                         lieslam::app::RunSlamCommand);
