// `lieslam filter --data=LOG` on a gyro_velocity log: one forward pass of a
// Section 4.2 filter (lieslam/filter/stereo_filter.h) over --window from the
// gauge `slam` uses, printed and written as `slam` does (the accuracy lines,
// TUM estimate, pose-axes sigmas), so that scripts/plot_trajectory.py draws
// filter and batch estimates together.
#include <gflags/gflags.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/gyro_velocity_slam.h"
#include "lieslam/filter/stereo_filter.h"
#include "lieslam/io/sigma_csv.h"
#include "lieslam/io/tum.h"
#include "lieslam/solver/timing.h"

DECLARE_string(filter);
DEFINE_string(pseudo_noise, "estimated",
              "filter, mekf-rl and riekf-rl: estimated (one R for all "
              "pseudo-measurements, from the log's ground truth, as the thesis) "
              "| first_order (each measurement's linearized triangulation "
              "covariance; needs no truth)");
DECLARE_string(truth_output);

namespace lieslam::app {

GyroVelocityFilterFlags GyroVelocityFilterFlagsFromFlags() {
  RejectGivenFlags({"bias", "nees_output"}, "is for se3_landmarks logs");
  RejectGivenFlags({"landmarks", "init", "measurement"},
                   "is for slam: the stereo filters use the surveyed landmarks");
  GyroVelocityFilterFlags flags;
  flags.filter = filter::ParseStereoFilter(FLAGS_filter.empty() ? "riekf-c" : FLAGS_filter);
  flags.pseudo_noise = filter::ParsePseudoNoise(FLAGS_pseudo_noise);
  if (!filter::UsesPseudoMeasurements(flags.filter) && FlagGiven("pseudo_noise")) {
    throw std::invalid_argument("--pseudo_noise is for mekf-rl and riekf-rl");
  }
  flags.window = WindowFromFlag();
  return flags;
}

int RunGyroVelocityFilter(const gyro_velocity::Dataset& data,
                          const GyroVelocityFilterFlags& flags) {
  const filter::StereoFilter which = flags.filter;
  const filter::PseudoNoise pseudo_noise = flags.pseudo_noise;
  // The filters need the surveyed landmarks whatever the batch's --landmarks:
  // resolve the window without asking for them (RunStereoFilter says why
  // when they are missing).
  gyro_velocity::ProblemOptions problem;
  problem.landmarks = gyro_velocity::LandmarkMode::kEstimated;
  problem.window = flags.window;
  const gyro_velocity::Window window = gyro_velocity::ResolveWindow(data, problem);
  problem.window = window;
  if (!FLAGS_truth_output.empty() && !data.has_truth()) {
    throw std::invalid_argument("--truth_output, but the log has no true_pose");
  }
  const filter::StereoFilterOptions options =
      filter::GaugeStart(data, window, which, pseudo_noise);
  const auto start = std::chrono::steady_clock::now();
  const filter::StereoFilterRun run = filter::RunStereoFilter(data, options);
  const double seconds = SecondsSince(start);
  std::printf("filter %s: poses %d:%d (%zu), %d measurements used at %d poses, "
              "%d skipped (%d behind the camera, %d with non-positive "
              "disparity), %.3f ms\n",
              filter::StereoFilterName(which), window.first, window.last,
              run.estimates.size(), run.measurements, run.corrections,
              run.rejected.total(), run.rejected.behind_camera,
              run.rejected.non_positive_disparity, 1e3 * seconds);
  if (filter::UsesPseudoMeasurements(which) &&
      pseudo_noise == filter::PseudoNoise::kEstimated) {
    const filter::PseudoMeasurementNoise noise =
        filter::EstimatePseudoMeasurementNoise(data);
    const Eigen::Matrix3d& r = noise.covariance;
    std::printf("pseudo-measurement noise from the truth (%d measurements): "
                "E[nu] = [%.4f %.4f %.4f] m, R = [%.3g %.3g %.3g; %.3g %.3g "
                "%.3g; %.3g %.3g %.3g] m^2\n",
                noise.count, noise.mean(0), noise.mean(1), noise.mean(2), r(0, 0),
                r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1),
                r(2, 2));
  }
  if (data.has_truth()) {
    PrintAccuracy("dead reckoning:",
                  gyro_velocity::EvaluateAgainstTruth(
                      data, problem, gyro_velocity::DeadReckon(data, problem).states, {}));
    PrintAccuracy("estimate:", gyro_velocity::EvaluateAgainstTruth(
                                   data, problem, run.estimates, run.sigmas));
  }
  const std::vector<double> all_stamps = data.PoseTimes();
  const std::vector<double> stamps(all_stamps.begin() + window.first,
                                   all_stamps.begin() + window.last + 1);
  if (!FLAGS_output.empty()) WriteTum(FLAGS_output, stamps, run.estimates);
  if (!FLAGS_truth_output.empty()) {
    WriteTum(FLAGS_truth_output, stamps,
             std::vector<SE3d>(data.true_poses.begin() + window.first,
                               data.true_poses.begin() + window.last + 1));
  }
  if (!FLAGS_sigma_output.empty()) {
    WritePoseSigmas(FLAGS_sigma_output, stamps, run.sigmas);
  }
  return kExitSuccess;
}

}  // namespace lieslam::app
