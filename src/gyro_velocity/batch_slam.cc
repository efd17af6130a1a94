#include "lieslam/gyro_velocity/batch_slam.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <ceres/solver.h>

#include "lieslam/factors/prior_factor.h"
#include "lieslam/factors/se3_point_factor.h"
#include "lieslam/factors/stereo_camera_factor.h"
#include "lieslam/lie/pose_axes.h"
#include "lieslam/models/gyro_velocity_process_model.h"

namespace lieslam::gyro_velocity {
namespace {

constexpr int kPoseSize = SE3d::kNumParameters;

SE3d Propagate(const SE3d& pose, const Input& input) {
  return PropagateGyroVelocity(pose, input.gyro, input.velocity, input.dt);
}

// Landmarks for a start whose poses (the window's) are given: known
// positions, or each landmark triangulated from its first sighting in the
// window with positive disparity.
std::vector<Eigen::Vector3d> StartLandmarks(const Dataset& data,
                                            const ProblemOptions& options,
                                            const Window& window,
                                            const std::vector<SE3d>& poses) {
  if (options.landmarks == LandmarkMode::kKnown) return data.known_landmarks;
  std::vector<Eigen::Vector3d> landmarks(data.num_landmarks,
                                         Eigen::Vector3d::Zero());
  std::vector<bool> placed(data.num_landmarks, false);
  for (const StereoMeasurement& m : MeasurementsOf(data, window)) {
    if (placed[m.landmark]) continue;
    Eigen::Vector3d point_in_camera;
    if (!data.camera.Triangulate(m.pixels, &point_in_camera)) continue;
    landmarks[m.landmark] = (poses[m.pose - window.first] *
                             data.camera.camera_in_vehicle)
                                .Act(point_in_camera);
    placed[m.landmark] = true;
  }
  return landmarks;
}

}  // namespace

Window ResolveWindow(const Dataset& data, const ProblemOptions& options) {
  Window window = options.window;
  if (window.last < 0) window.last = data.num_poses() - 1;
  if (window.first < 0 || window.first > window.last ||
      window.last >= data.num_poses()) {
    throw std::invalid_argument(
        "--window " + std::to_string(options.window.first) + ":" +
        std::to_string(options.window.last) + " is not inside the log's poses 0:" +
        std::to_string(data.num_poses() - 1));
  }
  if (options.landmarks == LandmarkMode::kKnown && data.known_landmarks.empty()) {
    throw std::invalid_argument(
        "--landmarks=known, but the log has no landmark records");
  }
  return window;
}

MeasurementRange MeasurementsOf(const Dataset& data, const Window& window) {
  const auto before = [](const StereoMeasurement& m, int pose) {
    return m.pose < pose;
  };
  MeasurementRange range;
  range.first = std::lower_bound(data.measurements.begin(),
                                 data.measurements.end(), window.first, before);
  range.last = std::lower_bound(range.first, data.measurements.end(),
                                window.last + 1, before);
  return range;
}

Prior<SE3d> GaugePrior(const Dataset& data, const Window& window) {
  Prior<SE3d> prior = data.prior;
  if (data.has_truth()) {
    prior.mean = data.true_poses[window.first];
    return prior;
  }
  for (int k = 0; k < window.first; ++k) {
    prior.mean = Propagate(prior.mean, data.inputs[k]);
  }
  return prior;
}

Estimate DeadReckon(const Dataset& data, const ProblemOptions& options) {
  const Window window = ResolveWindow(data, options);
  Estimate start;
  start.states.push_back(GaugePrior(data, window).mean);
  for (int k = window.first; k < window.last; ++k) {
    start.states.push_back(Propagate(start.states.back(), data.inputs[k]));
  }
  start.landmarks = StartLandmarks(data, options, window, start.states);
  return start;
}

Estimate StartFromPoses(const Dataset& data, const ProblemOptions& options,
                        std::vector<SE3d> poses) {
  const Window window = ResolveWindow(data, options);
  if (poses.size() != static_cast<size_t>(window.last - window.first + 1)) {
    throw std::invalid_argument("StartFromPoses: one pose per pose of the window");
  }
  Estimate start;
  start.states = std::move(poses);
  start.landmarks = StartLandmarks(data, options, window, start.states);
  return start;
}

Estimate TruthStart(const Dataset& data, const ProblemOptions& options) {
  const Window window = ResolveWindow(data, options);
  if (!data.has_truth()) {
    throw std::invalid_argument("the log has no ground truth (true_pose)");
  }
  Estimate start;
  start.states.assign(data.true_poses.begin() + window.first,
                     data.true_poses.begin() + window.last + 1);
  start.landmarks = data.known_landmarks.empty()
                        ? StartLandmarks(data, options, window, start.states)
                        : data.known_landmarks;
  return start;
}

int CountBehindCamera(const Dataset& data, const ProblemOptions& options,
                      const Estimate& start) {
  const Window window = ResolveWindow(data, options);
  int behind = 0;
  for (const StereoMeasurement& m : MeasurementsOf(data, window)) {
    const SE3d camera_in_world =
        start.states[m.pose - window.first] * data.camera.camera_in_vehicle;
    const Eigen::Vector3d point =
        camera_in_world.Inverse().Act(start.landmarks[m.landmark]);
    if (!(point.z() >= kMinStereoDepth)) ++behind;
  }
  return behind;
}

SlamProblem::SlamProblem(const Dataset& data, const ProblemOptions& options,
                         const Estimate& initial)
    : window_(ResolveWindow(data, options)) {
  if (static_cast<int>(initial.states.size()) != num_poses() ||
      static_cast<int>(initial.landmarks.size()) != data.num_landmarks) {
    throw std::invalid_argument("initial estimate does not match the window");
  }
  poses_.resize(kPoseSize * num_poses());
  for (int i = 0; i < num_poses(); ++i) initial.states[i].ToArray(pose(i));
  landmarks_.resize(3 * data.num_landmarks);
  for (int j = 0; j < data.num_landmarks; ++j) {
    Eigen::Map<Eigen::Vector3d>(landmark(j)) = initial.landmarks[j];
  }
  loss_ = MakeRobustLoss(options.robust, options.robust_width);
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_ = std::make_unique<ceres::Problem>(problem_options);
  if (options.perturbation == Perturbation::kRight) {
    manifold_ = std::make_unique<RightPerturbation<SE3d>>();
    AddFactors<Perturbation::kRight>(data, options);
  } else {
    manifold_ = std::make_unique<LeftPerturbation<SE3d>>();
    AddFactors<Perturbation::kLeft>(data, options);
  }
  for (int i = 0; i < num_poses(); ++i) {
    problem_->SetManifold(pose(i), manifold_.get());
  }
  if (options.landmarks == LandmarkMode::kKnown) {
    for (int j = 0; j < data.num_landmarks; ++j) {
      if (problem_->HasParameterBlock(landmark(j))) {
        problem_->SetParameterBlockConstant(landmark(j));
      }
    }
  }
}

template <Perturbation kSide>
void SlamProblem::AddFactors(const Dataset& data, const ProblemOptions& options) {
  const Prior<SE3d> prior = GaugePrior(data, window_);
  problem_->AddResidualBlock(
      new PriorFactor<SE3d, kSide>(
          prior.mean, prior.sigma.cwiseInverse().asDiagonal().toDenseMatrix()),
      nullptr, pose(0));
  for (int i = 1; i < num_poses(); ++i) {
    const Input& u = data.inputs[window_.first + i - 1];
    ceres::CostFunction* cost = nullptr;
    if (options.error == InvariantError::kLeft) {
      cost = new SE3GyroVelocityFactor<InvariantError::kLeft, kSide>(
          u.gyro, u.velocity, u.dt, data.input_variances);
    } else {
      cost = new SE3GyroVelocityFactor<InvariantError::kRight, kSide>(
          u.gyro, u.velocity, u.dt, data.input_variances);
    }
    problem_->AddResidualBlock(cost, nullptr, pose(i - 1), pose(i));
  }
  for (const StereoMeasurement& m : MeasurementsOf(data, window_)) {
    ++num_measurements_;
    ceres::CostFunction* cost = nullptr;
    if (options.measurement == MeasurementModel::kStereo) {
      cost = new StereoCameraFactor<kSide>(data.camera, m.pixels,
                                           data.pixel_variances);
    } else {
      RelativeLandmarkMeasurement relative;
      if (!RelativeLandmarkFromStereo(data.camera, m.pixels,
                                      data.pixel_variances, &relative)) {
        ++num_dropped_;
        continue;
      }
      cost = new SE3PointFactor<kSide>(relative.point_in_vehicle, SE3d(),
                                       relative.sqrt_information);
    }
    problem_->AddResidualBlock(cost, loss_.get(), pose(m.pose - window_.first),
                               landmark(m.landmark));
  }
}

Estimate SlamProblem::estimate() const {
  Estimate estimate;
  for (int i = 0; i < num_poses(); ++i) {
    SE3d x{SE3d::ViewType<ConstMap>(poses_.data() + kPoseSize * i)};
    x.Normalize();
    estimate.states.push_back(x);
  }
  for (size_t j = 0; j < landmarks_.size() / 3; ++j) {
    estimate.landmarks.emplace_back(
        Eigen::Map<const Eigen::Vector3d>(landmarks_.data() + 3 * j));
  }
  return estimate;
}

SolveReport Solve(SlamProblem& problem, const SolveOptions& options) {
  ceres::Solver::Options ceres_options =
      BatchSlamSolverOptions(options, problem.problem().NumParameters());
  StopCallback stop(options.should_stop);
  if (options.should_stop) ceres_options.callbacks.push_back(&stop);
  ceres::Solver::Summary summary;
  ceres::Solve(ceres_options, &problem.problem(), &summary);
  return ReportFromSummary(summary);
}

Solution SolveFromStart(const Dataset& data, const ProblemOptions& problem,
                        const SolveOptions& solve, const Estimate& start) {
  Solution solution;
  solution.problem = std::make_unique<SlamProblem>(data, problem, start);
  solution.report = Solve(*solution.problem, solve);
  solution.estimate = solution.problem->estimate();
  return solution;
}

std::vector<Vector6d> PoseSigmas(SlamProblem& problem, Perturbation side,
                                 MarginalsTiming* timing) {
  std::vector<const double*> blocks;
  for (int i = 0; i < problem.num_poses(); ++i) blocks.push_back(problem.pose(i));
  const std::vector<Eigen::MatrixXd> covariances =
      CovarianceBlocks(problem.problem(), blocks, 1, timing);
  std::vector<Vector6d> sigmas;
  for (int i = 0; i < problem.num_poses(); ++i) {
    const SE3d estimate{SE3d::ViewType<ConstMap>(problem.pose(i))};
    const Matrix6d a = TangentToPoseAxes(estimate, side);
    sigmas.push_back(
        (a * covariances[i] * a.transpose()).diagonal().cwiseSqrt());
  }
  return sigmas;
}

Accuracy EvaluateAgainstTruth(const Dataset& data, const ProblemOptions& options,
                              const std::vector<SE3d>& poses,
                              const std::vector<Vector6d>& sigmas) {
  const Window window = ResolveWindow(data, options);
  Accuracy accuracy;
  double attitude_sum = 0.0, position_sum = 0.0;
  int inside = 0;
  for (size_t i = 0; i < poses.size(); ++i) {
    const Vector6d error =
        PoseAxesError(poses[i], data.true_poses[window.first + i]);
    const double attitude = error.head<3>().norm() * 180.0 / M_PI;
    const double position = error.tail<3>().norm();
    attitude_sum += attitude * attitude;
    position_sum += position * position;
    accuracy.attitude_max_deg = std::max(accuracy.attitude_max_deg, attitude);
    accuracy.position_max = std::max(accuracy.position_max, position);
    if (sigmas.empty()) continue;
    inside += (error.cwiseAbs().array() <= 3.0 * sigmas[i].array()).count();
  }
  const double n = std::max<size_t>(1, poses.size());
  accuracy.attitude_rmse_deg = std::sqrt(attitude_sum / n);
  accuracy.position_rmse = std::sqrt(position_sum / n);
  if (!sigmas.empty()) accuracy.within_3_sigma = inside / (6.0 * poses.size());
  return accuracy;
}

}  // namespace lieslam::gyro_velocity
