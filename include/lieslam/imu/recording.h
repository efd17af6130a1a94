// A recording (lieslam/imu/asl_folder.h) and its fixes
// (lieslam/imu/fix_file.h) as an IMU batch problem, its start computed from
// the data, and the evaluation of an estimate against the recording's ground
// truth by time stamp.
//
// States. State 0 is at the earliest fix, the last at the latest (the whole
// IMU span without fixes); in between, one state at every IMU sample and at
// every fix. A fix between two samples splits that sample: its input is held
// over the sample (the zero-order hold the preintegration assumes), so both
// pieces are exact under the model and the fix gets its own state at its own
// time, in integer nanoseconds. A fix outside the IMU's span is an InputError
// at its line.
//
// Start (StartFromData). The rest period runs from the recording's first
// sample (before the first fix too) while the gyro stays still (its
// standard deviation over kStillWindow under kStillGyroDeviation) and the
// fixes' velocity over about a second (FixedVelocity in
// lieslam/imu/keyframes.h) stays within 4 of its sigmas (at least
// kMinRestSeconds to count; that window looks half a second ahead, so rest
// ends before the motion starts).
// Roll and pitch align the mean specific force of the rest period (or of the
// first kMinRestSeconds without one) with gravity; the gyro bias is the mean
// rate over the rest period (zero without one), the accelerometer bias zero.
// The heading comes from the motion: with the attitude propagated by the
// gyro from the aligned start, the velocity changes the position fixes give
// over one-second steps of the first kHeadingSeconds are matched, in the
// horizontal plane, with the integrated specific force rotated to the world
// (a one-angle Wahba problem, solved in closed form); a pose fix gives the
// attitude directly. Velocity: the fixes' difference over their first second
// (zero at rest); position: the first fix (less the lever arm).
#ifndef LIESLAM_IMU_RECORDING_H_
#define LIESLAM_IMU_RECORDING_H_

#include <cstdint>
#include <string>
#include <vector>

#include "lieslam/imu/asl_folder.h"
#include "lieslam/imu/batch_slam.h"
#include "lieslam/imu/dataset.h"
#include "lieslam/imu/fix_file.h"
#include "lieslam/imu/keyframes.h"

namespace lieslam::imu {

// Factors on sensor.yaml's four densities: a datasheet's are measured on a
// bench, and a vehicle's vibration adds to them, mostly to the white noise
// (docs/RESULTS.md, "Recorded IMU data").
struct ImuNoiseScale {
  double gyro = 1.0;        // gyroscope white noise density
  double accel = 1.0;       // accelerometer white noise density
  double gyro_walk = 1.0;   // gyroscope bias random walk
  double accel_walk = 1.0;  // accelerometer bias random walk
};

// "S" (one factor on all four) or "G,A,GW,AW" (gyro, accel, gyro walk, accel
// walk), each finite and positive; throws std::invalid_argument naming
// --imu_noise_scale otherwise.
ImuNoiseScale ParseImuNoiseScale(const std::string& text);

struct RecordingOptions {
  double gravity = 9.81;  // m/s^2, along the world -z axis
  ImuNoiseScale noise_scale;
};

// Throws InputError (a fix outside the IMU's span) or std::invalid_argument.
Dataset DatasetFromRecording(const Recording& recording,
                             const std::vector<FixFile>& fixes,
                             const RecordingOptions& options = {});

constexpr double kMinRestSeconds = 0.2;
// The stillness test of the rest period: the gyro's standard deviation over
// each window (a hovering or vibrating vehicle at rest stays well under it:
// 0.003-0.05 rad/s on EuRoC's, 0.15-0.45 rad/s once it moves).
constexpr double kStillWindow = 0.25;        // s
constexpr double kStillGyroDeviation = 0.1;  // rad/s
constexpr double kHeadingSeconds = 30.0;

struct RecordedStart {
  ExtendedPoseBiasd state;
  double rest_seconds = 0.0;  // 0: the data does not start at rest
  // How the heading was found: "pose fix", "motion" (with the agreement of
  // the matched velocity changes, 1 = all along one angle), or "none" (yaw 0:
  // no horizontal motion in the first kHeadingSeconds).
  std::string heading_source;
  double heading_agreement = 0.0;
  double heading_deg = 0.0;
};

// The start above, from data.inputs and its fixes and the recording's
// samples `before` state 0 (a rest before the first fix); std::invalid_
// argument without a position or pose fix.
RecordedStart StartFromData(const Dataset& data,
                            const std::vector<RecordedSample>& before = {});

// The prior on state 0 from the start: mean the start, sigmas wide enough
// not to bias the solve (attitude 0.2 rad, velocity 0.5 m/s, position 3 x the
// first fix's sigma, gyro bias 0.02 rad/s, accelerometer bias 0.5 m/s^2).
Prior<ExtendedPoseBiasd> PriorFromStart(const Dataset& data,
                                        const RecordedStart& start);

// Errors of estimated states against the ground truth, interpolated to each
// state's stamp (linearly, the attitude by slerp) between the two rows
// around it; states outside the truth's span, or in a gap of the truth of
// more than 3 of its median periods, are not evaluated. Errors and sigmas in
// the pose axes of lieslam/lie/pose_axes.h. Fields the truth does not have
// (a pose or position truth) are NaN.
struct RecordedEvaluation {
  int evaluated = 0;
  double attitude_rmse_deg = 0.0, attitude_max_deg = 0.0;
  double velocity_rmse = 0.0, velocity_max = 0.0;
  double position_rmse = 0.0, position_max = 0.0;
  double gyro_bias_rmse = 0.0, accel_bias_rmse = 0.0;
  // At the last evaluated state: the bias errors and, with covariances, how
  // many of their own sigmas the largest axis is off.
  Eigen::Vector3d final_gyro_bias_error = Eigen::Vector3d::Zero();
  Eigen::Vector3d final_accel_bias_error = Eigen::Vector3d::Zero();
  double final_gyro_bias_sigmas = 0.0, final_accel_bias_sigmas = 0.0;
  // With covariances: per block (attitude, velocity, position, gyro bias,
  // accelerometer bias), the share of the per-axis errors inside 3 sigma,
  // and the mean NEES of the 9-D pose (attitude, velocity, position: 9
  // expected) and of the whole 15-D state (15 expected).
  double within_3_sigma[5] = {0, 0, 0, 0, 0};
  double nees_pose = 0.0;
  double nees_state = 0.0;
  // Per evaluated state: its stamp, errors and (with covariances) sigmas.
  std::vector<std::int64_t> stamps;
  std::vector<Vector15> errors;
  std::vector<Vector15> sigmas;
};

// `covariances` empty, or one 15 x 15 per state in the pose axes.
RecordedEvaluation EvaluateAgainstTruth(const GroundTruth& truth,
                                        const std::vector<std::int64_t>& stamps,
                                        const std::vector<ExtendedPoseBiasd>& states,
                                        const std::vector<Matrix15>& covariances);

struct RecordedSolveOptions {
  // The smoother: keyframes at the fixes by default; its start is the dead
  // reckoning reset at the fixes (KeyframeProblem::DeadReckoning) from the
  // prior of StartFromData unless keyframes.start says otherwise (one of
  // kTruthFreeStrategies: from that prior by incremental windows or the
  // forward filter); marginals on.
  KeyframeOptions keyframes = [] {
    KeyframeOptions o;
    o.schedule.kind = KeyframeSchedule::Kind::kMeasurements;
    o.marginals = true;
    return o;
  }();
  SolveOptions solve;
  // Also the forward filter and dead reckoning (RecordedSolution).
  bool baselines = true;
};

struct RecordedSolution {
  RecordedStart start;
  KeyframeSolution smoother;
  std::vector<std::int64_t> keyframe_stamps;
  // At the keyframes, against the ground truth (evaluated == 0 without
  // one): the smoother; the IMU alone integrated from the same start; and the
  // forward filter of lieslam/filter/imu_slam_filter.h from the same prior,
  // every fix used at its state (its covariance for the 3-sigma shares and
  // the NEES), on the per-sample noise model at the median period.
  RecordedEvaluation smoother_evaluation;
  RecordedEvaluation dead_reckoning_evaluation;
  RecordedEvaluation filter_evaluation;
  double start_time = 0.0;   // s, StartFromData
  double filter_time = 0.0;  // s
};

// Sets data.prior from the data (StartFromData, PriorFromStart), solves on
// keyframes and evaluates. Throws std::invalid_argument like SolveKeyframes.
RecordedSolution SolveRecording(Dataset& data, const Recording& recording,
                                const RecordedSolveOptions& options);

}  // namespace lieslam::imu

#endif  // LIESLAM_IMU_RECORDING_H_
