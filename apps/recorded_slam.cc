#include "apps/recorded_slam.h"

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gflags/gflags.h>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/keyframe_slam.h"
#include "lieslam/factors/pose_fix_factor.h"
#include "lieslam/imu/asl_folder.h"
#include "lieslam/imu/fix_file.h"
#include "lieslam/imu/initialization.h"
#include "lieslam/imu/recording.h"
#include "lieslam/io/atomic_file.h"
#include "lieslam/io/csv.h"
#include "lieslam/io/sigma_csv.h"
#include "lieslam/io/tum.h"

DEFINE_string(fixes, "",
              "slam on a recorded folder: comma-separated fix files "
              "(docs/LOG_FORMAT.md, \"Fix files\")");
DEFINE_double(gravity, 9.81,
              "slam on a recorded folder: gravity magnitude [m/s^2], along "
              "the world -z axis");
DEFINE_string(imu_noise_scale, "1",
              "slam on a recorded folder: factors on sensor.yaml's noise "
              "densities (the datasheet's are often optimistic on a vibrating "
              "vehicle): S on all four, or G,A,GW,AW on the gyro and "
              "accelerometer white noise and their random walks");
DEFINE_bool(baselines, true,
            "slam on a recorded folder: also evaluate the forward filter and "
            "dead reckoning against the ground truth");
DEFINE_string(evaluation_output, "",
              "slam on a recorded folder: CSV of each keyframe's errors "
              "against the ground truth and marginal sigmas (pose axes), for "
              "the smoother, the forward filter and dead reckoning");

namespace lieslam::app {
namespace {

// "%.*f" of a value, "n/a" for NaN (fields the ground truth does not give).
std::string Cell(double value, int decimals) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

void PrintEvaluationHeader() {
  std::printf("%-16s %13s %15s %15s %9s %9s %24s %11s %15s\n", "", "att[deg]",
              "vel[m/s]", "pos[m]", "bg[rad/s]", "ba[m/s2]",
              "3-sigma att/vel/pos/bg/ba", "NEES 9/15", "final bg/ba [sd]");
  std::printf("%-16s %13s %15s %15s %9s %9s %24s %11s %15s\n", "", "rmse/max",
              "rmse/max", "rmse/max", "rmse", "rmse", "", "", "");
}

void PrintEvaluationRow(const char* name, const imu::RecordedEvaluation& e) {
  const std::string shares = Cell(e.within_3_sigma[0], 2) + "/" +
                             Cell(e.within_3_sigma[1], 2) + "/" +
                             Cell(e.within_3_sigma[2], 2) + "/" +
                             Cell(e.within_3_sigma[3], 2) + "/" +
                             Cell(e.within_3_sigma[4], 2);
  std::printf("%-16s %13s %15s %15s %9s %9s %24s %11s %15s\n", name,
              (Cell(e.attitude_rmse_deg, 3) + "/" + Cell(e.attitude_max_deg, 2)).c_str(),
              (Cell(e.velocity_rmse, 4) + "/" + Cell(e.velocity_max, 3)).c_str(),
              (Cell(e.position_rmse, 4) + "/" + Cell(e.position_max, 3)).c_str(),
              Cell(e.gyro_bias_rmse, 5).c_str(), Cell(e.accel_bias_rmse, 4).c_str(),
              shares.c_str(),
              (Cell(e.nees_pose, 1) + "/" + Cell(e.nees_state, 1)).c_str(),
              (Cell(e.final_gyro_bias_sigmas, 2) + "/" +
               Cell(e.final_accel_bias_sigmas, 2))
                  .c_str());
}

// One row per estimator and evaluated keyframe.
void WriteEvaluation(
    const std::string& path,
    const std::vector<std::pair<const char*, const imu::RecordedEvaluation*>>& runs) {
  AtomicFile out(path);
  std::ostream& s = out.stream();
  const char* axes[] = {"att_x", "att_y", "att_z", "vel_x", "vel_y", "vel_z",
                        "pos_x", "pos_y", "pos_z", "bg_x",  "bg_y",  "bg_z",
                        "ba_x",  "ba_y",  "ba_z"};
  s << "estimator,t_ns";
  for (const char* a : axes) s << ",err_" << a;
  for (const char* a : axes) s << ",sigma_" << a;
  s << "\n";
  for (const auto& [name, e] : runs) {
    for (size_t k = 0; k < e->stamps.size(); ++k) {
      s << name << "," << e->stamps[k];
      for (int i = 0; i < 15; ++i) s << "," << CsvDouble(e->errors[k](i));
      for (int i = 0; i < 15; ++i) {
        s << "," << (e->sigmas.empty() ? "nan" : CsvDouble(e->sigmas[k](i)));
      }
      s << "\n";
    }
  }
  out.Commit();
}

// The folder, its fix files and the problem they make, from --data, --fixes,
// --gravity and --imu_noise_scale; prints what was read.
struct RecordedInput {
  imu::Recording recording;
  imu::Dataset data;
};

RecordedInput LoadRecordingFromFlags() {
  imu::RecordingOptions recording_options;
  recording_options.gravity = FLAGS_gravity;
  recording_options.noise_scale = AsUsageErrors(
      [] { return imu::ParseImuNoiseScale(FLAGS_imu_noise_scale); });
  RecordedInput input;
  input.recording = imu::ReadAslFolder(FLAGS_data);
  const imu::Recording& recording = input.recording;
  std::vector<imu::FixFile> fixes;
  for (const std::string& path : CommaSeparated(FLAGS_fixes)) {
    fixes.push_back(imu::ReadFixFile(path));
  }
  if (fixes.empty()) {
    throw std::invalid_argument(
        "--fixes: a recorded folder needs at least one fix file (lieslam fixes "
        "draws them from the ground truth)");
  }
  input.data = imu::DatasetFromRecording(recording, fixes, recording_options);
  std::printf("recording %s: %zu IMU samples, median period %.6f s; ground "
              "truth: %s%s%s\n",
              recording.folder.c_str(), recording.samples.size(),
              recording.median_period,
              imu::GroundTruthKindName(recording.truth.kind),
              recording.truth.file.empty() ? "" : " ",
              recording.truth.file.c_str());
  for (const imu::FixFile& file : fixes) {
    std::printf("fixes %s: %zu %s fixes\n", file.name.c_str(), file.fixes.size(),
                imu::FixKindName(file.kind));
  }
  return input;
}

// The keyframe options of --keyframes, --preintegration and --init (usage
// errors).
void KeyframeFlagsInto(imu::KeyframeOptions* keyframes) {
  AsUsageErrors([&] {
    keyframes->start =
        InitStrategyFromFlag(InitStrategy::kDeadReckoning,
                             imu::kTruthFreeStrategies);
    if (!FLAGS_keyframes.empty()) {
      keyframes->schedule = imu::ParseKeyframeSchedule(FLAGS_keyframes);
    }
    if (!FLAGS_preintegration.empty()) {
      keyframes->error = ParsePreintegratedError(FLAGS_preintegration);
    }
  });
}

}  // namespace

bool IsRecordingFolder() {
  struct stat info;
  return !FLAGS_data.empty() && ::stat(FLAGS_data.c_str(), &info) == 0 &&
         S_ISDIR(info.st_mode);
}

int RunRecordedSlam(const imu::InitializationOptions& options,
                    const std::string& sigma_output) {
  RejectGivenFlags({"simulator", "duration", "num_landmarks"},
                   "is for simulated data, not a recorded folder");
  imu::RecordedSolveOptions solve;
  solve.solve = options.solve;
  solve.solve.record_iterations = false;
  solve.keyframes.approach = options.approach;
  solve.keyframes.mode = options.mode;
  solve.keyframes.incremental = options.incremental;
  solve.baselines = FLAGS_baselines;
  KeyframeFlagsInto(&solve.keyframes);
  const RecordedInput input = LoadRecordingFromFlags();
  const imu::Recording& recording = input.recording;
  imu::Dataset data = input.data;
  std::printf("noise: gyro %.4g rad/s/sqrt(Hz), accel %.4g m/s^2/sqrt(Hz), "
              "gyro walk %.4g rad/s^2/sqrt(Hz), accel walk %.4g m/s^3/sqrt(Hz); "
              "gravity %.4g m/s^2; %d states\n",
              data.noise_density->gyro_density, data.noise_density->accel_density,
              data.noise_density->gyro_random_walk,
              data.noise_density->accel_random_walk, FLAGS_gravity,
              data.num_states());
  const imu::RecordedSolution result =
      imu::SolveRecording(data, recording, solve);
  const imu::RecordedStart& start = result.start;
  const ExtendedPoseBiasd& x0 = start.state;
  std::printf("start: rest %.2f s, heading %.2f deg from %s (agreement %.3f), "
              "velocity [%.3f %.3f %.3f] m/s, gyro bias [%.5f %.5f %.5f] rad/s, "
              "accel bias 0 (%.4f s)\n",
              start.rest_seconds, start.heading_deg, start.heading_source.c_str(),
              start.heading_agreement, x0.vector(epb::kVelocity).x(),
              x0.vector(epb::kVelocity).y(), x0.vector(epb::kVelocity).z(),
              x0.bias(epb::kGyro).x(), x0.bias(epb::kGyro).y(),
              x0.bias(epb::kGyro).z(), result.start_time);
  PrintKeyframeSolve(data, solve.keyframes, result.smoother);
  const SolveReport& report = result.smoother.solution.report;
  if (!result.smoother.marginals_error.empty()) {
    std::printf("marginal covariance: not computable (%s)\n",
                result.smoother.marginals_error.c_str());
  }
  const double total = result.start_time + result.smoother.build_time +
                       result.smoother.init_time + report.wall_time +
                       result.smoother.marginals_time;
  std::printf("time: start %.3f s, build %.3f s, init %.3f s, solve %.3f s, "
              "marginals %.3f s, total %.3f s\n",
              result.start_time, result.smoother.build_time,
              result.smoother.init_time, report.wall_time,
              result.smoother.marginals_time, total);
  if (result.smoother_evaluation.evaluated > 0) {
    std::printf("against the ground truth at %d of %zu keyframes:\n",
                result.smoother_evaluation.evaluated,
                result.smoother.keyframes.size());
    PrintEvaluationHeader();
    PrintEvaluationRow("smoother", result.smoother_evaluation);
    if (solve.baselines) {
      PrintEvaluationRow("forward filter", result.filter_evaluation);
      PrintEvaluationRow("dead reckoning", result.dead_reckoning_evaluation);
    }
  }
  std::printf("converged: %s\n", report.converged ? "yes" : "no");
  std::vector<double> seconds;
  for (std::int64_t stamp : result.keyframe_stamps) seconds.push_back(1e-9 * stamp);
  if (!FLAGS_output.empty()) {
    std::vector<SE3d> poses;
    for (const ExtendedPoseBiasd& x : result.smoother.solution.estimate.states) {
      poses.push_back(PosePartOf(x));
    }
    WriteTum(FLAGS_output, seconds, poses,
             report.converged ? "" : "converged: no (" + report.termination + ")");
  }
  if (!sigma_output.empty() && !result.smoother.sigmas.empty()) {
    WriteStateSigmas(sigma_output, seconds, result.smoother.sigmas);
  }
  if (!FLAGS_evaluation_output.empty()) {
    WriteEvaluation(FLAGS_evaluation_output,
                    {{"smoother", &result.smoother_evaluation},
                     {"filter", &result.filter_evaluation},
                     {"dead_reckoning", &result.dead_reckoning_evaluation}});
  }
  return SolveExitStatus("slam", report.converged, report.termination,
                         report.iterations,
                         FLAGS_output.empty() ? "" : "converged: no");
}

int RunRecordedCompare(const SolveOptions& options) {
  RejectGivenFlags({"simulator", "duration", "num_landmarks"},
                   "is for simulated data, not a recorded folder");
  if (FlagGiven("preintegration")) {
    throw UsageError(
        "compare runs each approach's own preintegrated error and Forster's; "
        "--preintegration is for slam");
  }
  imu::RecordedSolveOptions solve;
  solve.solve = options;
  solve.solve.record_iterations = false;
  solve.baselines = false;
  solve.keyframes.marginals = false;
  KeyframeFlagsInto(&solve.keyframes);
  const RecordedInput input = LoadRecordingFromFlags();
  std::printf("compare on keyframes %s, solver %s, init %s\n",
              imu::KeyframeScheduleName(solve.keyframes.schedule).c_str(),
              FLAGS_solver.c_str(), InitStrategyName(solve.keyframes.start));
  std::printf("%2s %-6s %-7s %18s %9s %5s %9s %9s %9s %9s %9s\n", "A", "jac",
              "error", "final cost", "d cost", "iters", "att[deg]", "vel",
              "pos", "bg", "ba");
  double reference = 0.0;
  const auto row = [&](int approach, JacobianMode mode,
                       std::optional<PreintegratedError> error) {
    imu::RecordedSolveOptions o = solve;
    o.keyframes.approach = approach;
    o.keyframes.mode = mode;
    o.keyframes.error = error;
    imu::Dataset data = input.data;
    const imu::RecordedSolution r = imu::SolveRecording(data, input.recording, o);
    const SolveReport& report = r.smoother.solution.report;
    if (reference == 0.0) reference = report.final_cost;
    const imu::RecordedEvaluation& e = r.smoother_evaluation;
    std::printf("%2d %-6s %-7s %18.12g %9.2e %5d %9s %9s %9s %9s %9s\n", approach,
                JacobianModeName(mode), PreintegratedErrorName(r.smoother.error),
                report.final_cost, (report.final_cost - reference) / reference,
                report.iterations, Cell(e.attitude_rmse_deg, 4).c_str(),
                Cell(e.velocity_rmse, 5).c_str(), Cell(e.position_rmse, 5).c_str(),
                Cell(e.gyro_bias_rmse, 6).c_str(), Cell(e.accel_bias_rmse, 5).c_str());
  };
  for (JacobianMode mode : {JacobianMode::kExact, JacobianMode::kThesis}) {
    for (int approach = 1; approach <= imu::kNumApproaches; ++approach) {
      row(approach, mode, std::nullopt);
    }
  }
  row(1, JacobianMode::kExact, PreintegratedError::kForster);
  row(3, JacobianMode::kExact, PreintegratedError::kForster);
  std::printf("(cost = 0.5 sum r^2, d cost relative to exact Approach 1; RMSE "
              "at the keyframes against the ground truth, units deg, m/s, m, "
              "rad/s, m/s^2)\n");
  return kExitSuccess;
}

}  // namespace lieslam::app

LIESLAM_REGISTER_SHARED_FLAGS(kRecordedFlags, "slam", "compare");
