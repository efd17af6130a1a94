// Batch IMU + landmark SLAM on keyframes (docs/THEORY.md section 11.5): one
// 15-DOF state per keyframe, the samples between consecutive keyframes
// preintegrated into one PreintegratedImuFactor (left-invariant,
// right-invariant or Forster error, combined with the bias random walk), the
// prior on state 0 and the landmark measurements of the keyframes.
//
// Keyframe schedules (`slam --keyframes`):
//   every:N     every N-th sample (N >= 2)
//   dt:SECONDS  the first sample at or after each multiple of SECONDS since
//               the start (SECONDS at least the median sample period)
//   measurements  every sample with an aiding measurement
// The first and last states are always keyframes, and so is every state with
// a measurement; every interval holds at least two samples (one sample's
// preintegrated covariance is singular: six input noises drive nine motion
// errors), so a scheduled keyframe within one sample of the previous one is
// skipped, and two measurement states one sample apart are refused. A
// measurement state is a keyframe because a measurement between keyframes
// would need the pose at its time extrapolated from the earlier keyframe
// through the same samples the next factor uses, which correlates the two.
// lieslam's logs put every measurement on a sample time; data stamped
// between two samples is to be placed by splitting that sample at the
// measurement's time (its input held constant over the sample, both pieces
// are exact under the model), which no reader needs yet.
//
// The six approaches map as on samples (lieslam/imu/batch_slam.h): 1, 2, 4, 5
// take the left-invariant error on the right perturbation, 3 and 6 the
// right-invariant error on the left perturbation; `error` overrides the
// preintegrated error (e.g. Forster's). Thesis mode changes the measurement
// factors only (the thesis prints no preintegrated Jacobians), so on
// keyframes 1 and 2 (and 4 and 5) coincide.
#ifndef LIESLAM_IMU_KEYFRAMES_H_
#define LIESLAM_IMU_KEYFRAMES_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ceres/manifold.h>
#include <ceres/problem.h>

#include "lieslam/factors/jacobian_mode.h"
#include "lieslam/factors/preintegrated_imu_factor.h"
#include "lieslam/imu/batch_slam.h"
#include "lieslam/imu/dataset.h"
#include "lieslam/imu/preintegration.h"
#include "lieslam/solver/incremental_initialization.h"
#include "lieslam/solver/init_strategy.h"

namespace lieslam::imu {

struct KeyframeSchedule {
  enum class Kind { kEvery, kInterval, kMeasurements };
  Kind kind = Kind::kEvery;
  int every = 10;
  double interval = 0.1;  // s
};

// Parses every:N | dt:SECONDS | measurements; throws std::invalid_argument
// "--keyframes: ..." for anything else.
KeyframeSchedule ParseKeyframeSchedule(const std::string& text);
std::string KeyframeScheduleName(const KeyframeSchedule& schedule);

// The keyframes' state indices, ascending, from 0 to data.num_states() - 1.
// Throws std::invalid_argument for an interval finer than the median sample
// period.
std::vector<int> SelectKeyframes(const Dataset& data,
                                 const KeyframeSchedule& schedule);

// The positions the fixes give, in state order: each position fix's antenna
// position (with its lever arm) or, without position fixes, each pose fix's
// position (lever arm zero); sigma is the largest axis's.
struct FixedPosition {
  int state = 0;
  double time = 0.0;  // s
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d lever_arm = Eigen::Vector3d::Zero();
  double sigma = 0.0;
};
std::vector<FixedPosition> FixedPositions(const Dataset& data);
// The velocity at fixed[i] from the nearest fixes at least half a second
// either side (or the last ones there are); zero for a lone fix. With
// `window`, the time between the two fixes used (0 for a lone fix).
Eigen::Vector3d FixedVelocity(const std::vector<FixedPosition>& fixed, size_t i,
                              double* window = nullptr);

// The error of approach 1..6 on keyframes: left-invariant on the right
// perturbation, right-invariant on the left.
PreintegratedError ApproachPreintegratedError(int approach);

struct KeyframeOptions {
  int approach = 1;
  JacobianMode mode = JacobianMode::kExact;
  KeyframeSchedule schedule;
  // Empty: the approach's own error.
  std::optional<PreintegratedError> error;
  // After a solve, an interval whose first-order bias correction neglects
  // more than this fraction of a sigma (ImuPreintegration::NeedsReintegration)
  // is re-integrated at the estimated bias and the problem solved again, at
  // most max_reintegration_rounds times.
  double reintegration_fraction = 0.1;
  int max_reintegration_rounds = 3;
  // Threads that preintegrate the intervals (each interval is independent).
  int threads = 1;
  // The start: dead reckoning through the preintegrations, the incremental
  // batch over windows of keyframes (lieslam/solver/incremental_
  // initialization.h; each window warm-started by dead reckoning from the
  // previous solution), the forward filter's states at the keyframes
  // (filter::RunImuSlamFilter over every sample, on the per-sample noise
  // model; it uses the landmark measurements and position fixes, not pose
  // fixes), or the ground truth at the keyframes.
  InitStrategy start = InitStrategy::kDeadReckoning;
  IncrementalOptions incremental;
  // Also the marginal sigmas of every keyframe at the solution
  // (KeyframeSolution::sigmas).
  bool marginals = false;
};

// Owns the preintegrations, the parameter blocks and the ceres::Problem.
class KeyframeProblem {
 public:
  // Throws std::invalid_argument for inconsistent data or options.
  KeyframeProblem(const Dataset& data, const KeyframeOptions& options);
  KeyframeProblem(const KeyframeProblem&) = delete;
  KeyframeProblem& operator=(const KeyframeProblem&) = delete;

  ceres::Problem& problem() { return *problem_; }
  const std::vector<int>& keyframes() const { return keyframes_; }
  int num_keyframes() const { return static_cast<int>(keyframes_.size()); }
  PreintegratedError error() const { return error_; }
  Perturbation perturbation() const { return perturbation_; }
  double* state(int k);
  double* landmark(int j);
  // Dead reckoning through the preintegrations from the prior mean, the
  // landmarks at their first observation. With fixes, each keyframe's
  // prediction is reset to them before the next is predicted from it: the
  // attitude and position to a pose fix's, the position to a position fix's
  // (less the lever arm) and the velocity to the fixes' (FixedVelocity); the
  // attitude and biases of a position-fixed keyframe stay predicted.
  Estimate DeadReckoning() const;
  void SetEstimate(const Estimate& estimate);
  Estimate estimate() const;
  // The incremental start: sets the estimate window by window (the last
  // window is left for the whole-problem solve); returns the number of
  // windows. Each window solve uses `solve` capped at
  // incremental.window_max_iterations iterations.
  int InitializeIncrementally(const IncrementalOptions& incremental,
                              const SolveOptions& solve);
  // Time of keyframe k, s.
  double keyframe_time(int k) const { return times_[keyframes_[k]]; }
  // Re-integrates the intervals whose bias correction has grown too large
  // at the current estimate (see KeyframeOptions); returns how many.
  int ReintegrateWhereNeeded(double fraction);
  // Seconds spent preintegrating the samples when the problem was built.
  double preintegration_time() const { return preintegration_time_; }

 private:
  void Preintegrate(int interval, const Eigen::Vector3d& gyro_bias,
                    const Eigen::Vector3d& accel_bias);
  ExtendedPoseBiasd PredictInterval(int interval, const ExtendedPoseBiasd& x) const;
  // Keyframe index of a measured state (every measured state is one).
  int KeyframeOf(int state) const;

  // Every residual block with the keyframes it involves, for the window
  // problems of the incremental start (which share the cost functions and
  // the parameter memory).
  struct ResidualEntry {
    ceres::CostFunction* cost = nullptr;
    std::vector<double*> blocks;
    int first_keyframe = 0;
    int last_keyframe = 0;
  };

  const Dataset& data_;
  const std::vector<int> keyframes_;
  const PreintegratedError error_;
  const Perturbation perturbation_;
  const int num_landmarks_;
  ImuNoiseDensity noise_;
  // One per interval (keyframe k to k + 1); the invariant forms use
  // invariant_, Forster's forster_.
  std::vector<ImuPreintegration> invariant_;
  std::vector<ForsterPreintegration> forster_;
  // Read by the factors at every evaluation (stable addresses: sized once).
  std::vector<PreintegratedMotion> motions_;
  std::vector<double> parameters_;
  std::unique_ptr<ceres::Manifold> manifold_;
  std::unique_ptr<ceres::Problem> problem_;
  std::vector<ResidualEntry> residuals_;
  // Indices into residuals_ by their last keyframe.
  std::vector<std::vector<int>> residuals_ending_at_;
  std::vector<double> times_;  // of every state
  double preintegration_time_ = 0.0;
};

struct KeyframeSolution {
  Solution solution;  // estimate of the keyframes; accuracy at the keyframes
  std::vector<int> keyframes;
  std::vector<double> times;  // of the keyframes, s
  PreintegratedError error = PreintegratedError::kLeftInvariant;
  int reintegrated_intervals = 0;
  int solves = 0;
  double init_time = 0.0;  // s, the start after the build
  int windows = 0;         // of the incremental start
  // With KeyframeOptions::marginals: each keyframe's marginal standard
  // deviations in the pose axes of lieslam/lie/pose_axes.h (attitude about
  // the body axes, velocity and position along the world axes, biases),
  // from lieslam/solver/marginals.h, the landmarks marginalized; empty when
  // the information is singular (marginals_error says why). With ground
  // truth, solution.accuracy.within_3_sigma is the share of the per-axis
  // errors inside three of them.
  std::vector<Vector15> sigmas;
  // The same marginals as whole 15 x 15 covariances in those axes (for the
  // NEES of lieslam/imu/recording.h).
  std::vector<Matrix15> covariances;
  std::string marginals_error;
  double marginals_time = 0.0;  // s
  double preintegration_time = 0.0;  // s
  double build_time = 0.0;           // s, preintegration included
};

// Builds, starts by dead reckoning, solves, re-integrates where needed and
// solves again. Throws std::invalid_argument like KeyframeProblem.
KeyframeSolution SolveKeyframes(const Dataset& data,
                                const KeyframeOptions& options,
                                const SolveOptions& solve);

// The data's ground truth at the given states, as a Dataset whose
// true_states align with a keyframe estimate (EvaluateEstimate on it).
Dataset TruthAt(const Dataset& data, const std::vector<int>& states);
// The states of `estimate` at the given indices (a per-sample estimate
// restricted to the keyframes, for a comparison at the same states).
Estimate EstimateAt(const Estimate& estimate, const std::vector<int>& states);

}  // namespace lieslam::imu

#endif  // LIESLAM_IMU_KEYFRAMES_H_
