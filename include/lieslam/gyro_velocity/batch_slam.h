// Batch SLAM on SE(3) poses with gyro + body-velocity inputs and a stereo
// camera (thesis Sections 4.1, 4.2): one ceres::Problem over the poses of a
// window of the log (and, with estimated landmarks, the landmarks seen in
// it), dead-reckoning initialization, solve, marginal covariances of the
// poses and the evaluation against the ground truth.
//
// Factors: a prior on the first pose of the window (the gauge; see
// GaugePrior), one SE3GyroVelocityFactor per step (InvariantError left or
// right), and per stereo measurement either a StereoCameraFactor or, with
// MeasurementModel::kRelative, an SE3PointFactor on the relative-landmark
// pseudo-measurement of thesis Section 4.2.3 (RelativeLandmarkFromStereo).
// Known landmarks are constant parameter blocks.
#ifndef LIESLAM_GYRO_VELOCITY_BATCH_SLAM_H_
#define LIESLAM_GYRO_VELOCITY_BATCH_SLAM_H_

#include <memory>
#include <string>
#include <vector>

#include <ceres/manifold.h>
#include <ceres/problem.h>

#include "lieslam/factors/se3_gyro_velocity_factor.h"
#include "lieslam/gyro_velocity/dataset.h"
#include "lieslam/lie/manifold.h"
#include "lieslam/solver/estimate.h"
#include "lieslam/solver/marginals.h"
#include "lieslam/solver/robust_loss.h"
#include "lieslam/solver/solve.h"

namespace lieslam::gyro_velocity {

enum class LandmarkMode { kKnown, kEstimated };
enum class MeasurementModel { kStereo, kRelative };

// Poses first..last of the log, inclusive; last = -1 means the last pose.
struct Window {
  int first = 0;
  int last = -1;
};

// The problem built from a log; the defaults are the command line's.
struct ProblemOptions {
  LandmarkMode landmarks = LandmarkMode::kKnown;
  MeasurementModel measurement = MeasurementModel::kStereo;
  Perturbation perturbation = Perturbation::kRight;
  // Of the process factors (both give the same solve: docs/THEORY.md, key
  // finding 7).
  InvariantError error = InvariantError::kRight;
  Window window;
  // On the measurement factors only.
  RobustLoss robust = RobustLoss::kNone;
  double robust_width = 1.0;
};

// The window's poses (states) and all landmarks (landmarks the window never
// sees keep their initial value and are not in the problem).
using Estimate = lieslam::Estimate<SE3d>;

// Throws std::invalid_argument if the window is empty or outside the log, or
// known landmarks are asked for and the log has none.
Window ResolveWindow(const Dataset& data, const ProblemOptions& options);

// The measurements of poses window.first..window.last of a resolved window:
// a contiguous run of data.measurements (sorted by pose), found by binary
// search, for range-for.
struct MeasurementRange {
  std::vector<StereoMeasurement>::const_iterator first, last;
  std::vector<StereoMeasurement>::const_iterator begin() const { return first; }
  std::vector<StereoMeasurement>::const_iterator end() const { return last; }
};
MeasurementRange MeasurementsOf(const Dataset& data, const Window& window);

// The gauge: a prior on the window's first pose with the log's prior sigmas
// and, as mean, the ground-truth pose when the log has ground truth, else the
// log's prior mean dead-reckoned to the first pose of the window.
Prior<SE3d> GaugePrior(const Dataset& data, const Window& window);

// Dead reckoning from the gauge prior's mean over the window; landmarks at
// their known positions (known landmarks) or triangulated from their first
// stereo sighting in the window with positive disparity, through the
// dead-reckoned pose (estimated; landmarks never seen stay at the origin).
Estimate DeadReckon(const Dataset& data, const ProblemOptions& options);
// A start at the window's `poses` (one per pose) with the landmarks of
// DeadReckon placed through them.
Estimate StartFromPoses(const Dataset& data, const ProblemOptions& options,
                        std::vector<SE3d> poses);
// The ground truth of the window (requires data.has_truth()); landmarks at
// their known positions, or triangulated as in DeadReckon when the log has
// none.
Estimate TruthStart(const Dataset& data, const ProblemOptions& options);

// Stereo measurements of the window whose landmark lies behind its camera
// (depth below kMinStereoDepth) at `start`: a stereo solve cannot start
// there (include/lieslam/factors/stereo_camera_factor.h).
int CountBehindCamera(const Dataset& data, const ProblemOptions& options,
                      const Estimate& start);

// Owns the parameter blocks, the manifold, the loss and the ceres::Problem.
class SlamProblem {
 public:
  SlamProblem(const Dataset& data, const ProblemOptions& options,
              const Estimate& initial);
  SlamProblem(const SlamProblem&) = delete;
  SlamProblem& operator=(const SlamProblem&) = delete;

  ceres::Problem& problem() { return *problem_; }
  const Window& window() const { return window_; }
  int num_poses() const { return window_.last - window_.first + 1; }
  // Pose i of the window (log pose window().first + i).
  double* pose(int i) { return poses_.data() + 7 * i; }
  double* landmark(int j) { return landmarks_.data() + 3 * j; }
  // Stereo measurements of the window (relative ones that could not be
  // triangulated are left out and counted here).
  int num_measurements() const { return num_measurements_; }
  int num_dropped_measurements() const { return num_dropped_; }
  Estimate estimate() const;

 private:
  template <Perturbation kSide>
  void AddFactors(const Dataset& data, const ProblemOptions& options);

  const Window window_;
  std::vector<double> poses_;
  std::vector<double> landmarks_;
  int num_measurements_ = 0;
  int num_dropped_ = 0;
  std::unique_ptr<ceres::Manifold> manifold_;
  std::unique_ptr<ceres::LossFunction> loss_;
  std::unique_ptr<ceres::Problem> problem_;
};

// A solve's report, its estimate and the solved problem (at the estimate,
// for its marginals).
struct Solution {
  SolveReport report;
  Estimate estimate;
  std::unique_ptr<SlamProblem> problem;
};

// Solves `problem` in place and reports.
SolveReport Solve(SlamProblem& problem, const SolveOptions& options);
// Builds the problem from `start`, solves it and keeps it.
Solution SolveFromStart(const Dataset& data, const ProblemOptions& problem,
                        const SolveOptions& solve, const Estimate& start);

// Marginal standard deviations of every pose of the window in the pose axes
// of PoseAxesError (lieslam/lie/pose_axes.h), sqrt(diag(A P A^T)) with P the
// pose's 6x6 tangent covariance (lieslam/solver/marginals.h). Throws
// SingularInformationError for a rank-deficient problem.
std::vector<Vector6d> PoseSigmas(SlamProblem& problem, Perturbation side,
                                 MarginalsTiming* timing = nullptr);

// Errors of the poses of the window against the ground truth: attitude and
// position RMSE and max, and of the 6 per-axis errors of every pose
// (PoseAxesError, lieslam/lie/pose_axes.h) the fraction inside 3 of their sigmas (PoseSigmas; NaN
// without sigmas). Requires data.has_truth(); sigmas empty or one per pose
// of the window.
Accuracy EvaluateAgainstTruth(const Dataset& data, const ProblemOptions& options,
                              const std::vector<SE3d>& poses,
                              const std::vector<Vector6d>& sigmas);

}  // namespace lieslam::gyro_velocity

#endif  // LIESLAM_GYRO_VELOCITY_BATCH_SLAM_H_
