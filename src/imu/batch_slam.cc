#include "lieslam/imu/batch_slam.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <ceres/iteration_callback.h>
#include <ceres/solver.h>

#include <Eigen/Cholesky>

#include "lieslam/io/input_error.h"
#include "lieslam/factors/imu_process_factor.h"
#include "lieslam/factors/imu_right_invariant_factor.h"
#include "lieslam/factors/invariant_landmark_factor.h"
#include "lieslam/factors/landmark_factor.h"
#include "lieslam/factors/prior_factor.h"
#include "lieslam/lie/pose_axes.h"
#include "lieslam/solver/marginals.h"

namespace lieslam::imu {
namespace {

constexpr int kStateSize = ExtendedPoseBiasd::kNumParameters;

void CheckApproach(int approach) {
  if (approach < 1 || approach > kNumApproaches) {
    throw std::invalid_argument("approach must be 1..6, got " +
                                std::to_string(approach));
  }
}

bool UsesInvariantMeasurement(int approach) { return approach >= 4; }

// Prior square-root information. Exact mode (and the left-perturbation
// approaches' own frame in the thesis, Approaches 1, 2, 4, 5): P0 on the
// left-invariant error Log(X_0^{-1} Xcheck). Thesis mode, Approaches 3, 6:
// the thesis puts P0 on the right-invariant error Log(Xcheck X_0^{-1}) =
// Ad(Xcheck) Log(X_0^{-1} Xcheck) (erratum E11), i.e. information
// Ad(Xcheck)^T P0^{-1} Ad(Xcheck) on the left-invariant error.
Matrix15 PriorSqrtInformation(int approach, JacobianMode mode,
                              const Prior<ExtendedPoseBiasd>& prior) {
  const Matrix15 s0 = prior.sigma.cwiseInverse().asDiagonal();
  if (mode == JacobianMode::kExact ||
      ApproachPerturbation(approach) == Perturbation::kRight) {
    return s0;
  }
  const Matrix15 rotated = s0 * prior.mean.Adjoint();
  return Matrix15(rotated.transpose() * rotated).llt().matrixU();
}

template <Perturbation kSide>
void AddFactors(int approach, JacobianMode mode, const Dataset& data,
                SlamProblem& slam) {
  ceres::Problem& problem = slam.problem();
  problem.AddResidualBlock(
      new PriorFactor<ExtendedPoseBiasd, kSide>(
          data.prior.mean, PriorSqrtInformation(approach, mode, data.prior)),
      nullptr, slam.state(0));

  for (int k = 1; k < slam.num_states(); ++k) {
    const ImuInput& input = data.inputs[k - 1];
    const Matrix15 q = ProcessCovariance(data.noise, input.dt);
    ceres::CostFunction* cost = nullptr;
    if (mode == JacobianMode::kExact) {
      // Approaches 3, 6: S(x) Log(M X_k^{-1}) = Q^{-1/2} Log(X_k^{-1} M)
      // exactly (docs/THEORY.md 6.3), so every approach uses the left-invariant
      // residual with constant S, on its own manifold.
      cost = new ImuProcessFactor<kSide>(input, data.gravity,
                                         UpperSqrtInformation(q));
    } else if constexpr (kSide == Perturbation::kLeft) {
      cost = new ImuRightInvariantFactor<kSide>(
          input, data.gravity, RightInvariantWeight::kCurrentEstimate, q,
          JacobianMode::kThesis);
    } else {
      const bool type1 = approach == 1 || approach == 4;
      cost = new ImuProcessFactor<kSide>(
          input, data.gravity, UpperSqrtInformation(q),
          JacobianMode::kThesis,
          type1 ? ThesisProcessJacobian::kType1 : ThesisProcessJacobian::kType2);
    }
    problem.AddResidualBlock(cost, nullptr, slam.state(k - 1), slam.state(k));
  }

  const double sigma = data.noise.landmark;
  const Eigen::Matrix3d sqrt_information =
      Eigen::Matrix3d::Identity() / sigma;
  const Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity() * sigma * sigma;
  for (const LandmarkMeasurement& m : data.measurements) {
    ceres::CostFunction* cost = nullptr;
    if (mode == JacobianMode::kThesis && UsesInvariantMeasurement(approach)) {
      cost = new InvariantLandmarkFactor<kSide>(m.position, covariance);
    } else {
      // Exact mode, Approaches 4 to 6: S Cbar e = R^{-1/2} e exactly
      // (docs/THEORY.md 6.3), the plain factor.
      cost = new LandmarkFactor<kSide>(m.position, sqrt_information);
    }
    problem.AddResidualBlock(cost, nullptr, slam.state(m.state),
                             slam.landmark(m.landmark));
  }
}

Accuracy AccuracyOf(const std::vector<StateError>& errors,
                    const std::vector<double>& landmark_errors) {
  Eigen::Matrix<double, 5, 1> sum = Eigen::Matrix<double, 5, 1>::Zero();
  for (const StateError& e : errors) sum += e.cwiseProduct(e);
  sum /= std::max<size_t>(1, errors.size());
  double landmark_sum = 0.0;
  for (double e : landmark_errors) landmark_sum += e * e;
  landmark_sum /= std::max<size_t>(1, landmark_errors.size());
  Accuracy accuracy;
  accuracy.attitude_rmse_deg = std::sqrt(sum(0));
  accuracy.velocity_rmse = std::sqrt(sum(1));
  accuracy.position_rmse = std::sqrt(sum(2));
  accuracy.gyro_bias_rmse = std::sqrt(sum(3));
  accuracy.accel_bias_rmse = std::sqrt(sum(4));
  accuracy.landmark_rmse = std::sqrt(landmark_sum);
  for (const StateError& e : errors) {
    accuracy.attitude_max_deg = std::max(accuracy.attitude_max_deg, e(0));
    accuracy.position_max = std::max(accuracy.position_max, e(2));
  }
  return accuracy;
}

std::vector<double> LandmarkErrors(const Estimate& estimate,
                                   const Dataset& data) {
  std::vector<double> errors(data.true_landmarks.size());
  for (size_t j = 0; j < errors.size(); ++j) {
    errors[j] = (estimate.landmarks[j] - data.true_landmarks[j]).norm();
  }
  return errors;
}

class RecordingCallback final : public ceres::IterationCallback {
 public:
  RecordingCallback(const SlamProblem& problem, const Dataset& data,
                    std::vector<IterationRecord>* history)
      : problem_(problem), data_(data), history_(history) {}

  ceres::CallbackReturnType operator()(
      const ceres::IterationSummary& summary) override {
    IterationRecord record;
    record.iteration = summary.iteration;
    record.cost = summary.cost;
    if (data_.has_truth()) {
      const Estimate estimate = problem_.estimate();
      record.state_errors = StateErrors(estimate, data_);
      record.landmark_errors = LandmarkErrors(estimate, data_);
      record.accuracy = AccuracyOf(record.state_errors, record.landmark_errors);
    }
    history_->push_back(std::move(record));
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const SlamProblem& problem_;
  const Dataset& data_;
  std::vector<IterationRecord>* history_;
};

}  // namespace

Perturbation ApproachPerturbation(int approach) {
  CheckApproach(approach);
  return approach == 3 || approach == 6 ? Perturbation::kLeft
                                        : Perturbation::kRight;
}

Eigen::Vector3d LandmarkFromMeasurement(const ExtendedPoseBiasd& x,
                                        const LandmarkMeasurement& m) {
  return x.vector(epb::kPosition) + x.rotation() * m.position;
}

Estimate DeadReckon(const Dataset& data, const ExtendedPoseBiasd& x0) {
  Estimate estimate;
  estimate.states.reserve(data.num_states());
  estimate.states.push_back(x0);
  for (const ImuInput& input : data.inputs) {
    estimate.states.push_back(
        Propagate(estimate.states.back(), input, data.gravity));
  }
  estimate.landmarks.assign(data.num_landmarks, Eigen::Vector3d::Zero());
  std::vector<bool> seen(data.num_landmarks, false);
  for (const LandmarkMeasurement& m : data.measurements) {
    if (seen[m.landmark]) continue;
    seen[m.landmark] = true;
    estimate.landmarks[m.landmark] =
        LandmarkFromMeasurement(estimate.states[m.state], m);
  }
  return estimate;
}

Estimate Initialize(const Dataset& data) {
  return DeadReckon(data, data.prior.mean);
}

SlamProblem::SlamProblem(int approach, JacobianMode mode,
                         const Dataset& data, const Estimate& initial)
    : approach_(approach),
      mode_(mode),
      num_states_(data.num_states()),
      num_landmarks_(data.num_landmarks) {
  CheckApproach(approach);
  if (static_cast<int>(initial.states.size()) != num_states_ ||
      static_cast<int>(initial.landmarks.size()) != num_landmarks_) {
    throw std::invalid_argument("initial estimate does not match the data");
  }
  for (const LandmarkMeasurement& m : data.measurements) {
    if (m.landmark < 0 || m.landmark >= num_landmarks_ || m.state < 0 ||
        m.state >= num_states_) {
      throw std::invalid_argument("measurement of an unknown state/landmark");
    }
  }
  parameters_.resize(kStateSize * num_states_ + 3 * num_landmarks_);
  for (int k = 0; k < num_states_; ++k) initial.states[k].ToArray(state(k));
  for (int j = 0; j < num_landmarks_; ++j) {
    Eigen::Map<Eigen::Vector3d>(landmark(j)) = initial.landmarks[j];
  }
  ceres::Problem::Options options;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_ = std::make_unique<ceres::Problem>(options);
  const Perturbation side = ApproachPerturbation(approach);
  if (side == Perturbation::kRight) {
    manifold_ = std::make_unique<RightPerturbation<ExtendedPoseBiasd>>();
    AddFactors<Perturbation::kRight>(approach, mode, data, *this);
  } else {
    manifold_ = std::make_unique<LeftPerturbation<ExtendedPoseBiasd>>();
    AddFactors<Perturbation::kLeft>(approach, mode, data, *this);
  }
  for (int k = 0; k < num_states_; ++k) {
    problem_->SetManifold(state(k), manifold_.get());
  }
}

double* SlamProblem::state(int k) { return parameters_.data() + kStateSize * k; }

double* SlamProblem::landmark(int j) {
  return parameters_.data() + kStateSize * num_states_ + 3 * j;
}

std::vector<Vector15> StateSigmas(SlamProblem& problem) {
  std::vector<const double*> blocks;
  for (int k = 0; k < problem.num_states(); ++k) {
    blocks.push_back(problem.state(k));
  }
  const std::vector<Eigen::MatrixXd> covariances =
      CovarianceBlocks(problem.problem(), blocks);
  const Estimate estimate = problem.estimate();
  const Perturbation side = ApproachPerturbation(problem.approach());
  std::vector<Vector15> sigmas;
  for (int k = 0; k < problem.num_states(); ++k) {
    const Matrix15 a = TangentToPoseAxes(estimate.states[k], side);
    sigmas.push_back(
        (a * covariances[k] * a.transpose()).diagonal().cwiseSqrt());
  }
  return sigmas;
}

Estimate SlamProblem::estimate() const {
  return EstimateFromParameters(parameters_.data(), num_states_, num_landmarks_);
}

Estimate EstimateFromParameters(const double* parameters, int num_states,
                                int num_landmarks) {
  Estimate estimate;
  estimate.states.reserve(num_states);
  for (int k = 0; k < num_states; ++k) {
    ExtendedPoseBiasd x{
        ExtendedPoseBiasd::ViewType<ConstMap>(parameters + kStateSize * k)};
    x.Normalize();
    estimate.states.push_back(x);
  }
  for (int j = 0; j < num_landmarks; ++j) {
    estimate.landmarks.emplace_back(Eigen::Map<const Eigen::Vector3d>(
        parameters + kStateSize * num_states + 3 * j));
  }
  return estimate;
}

std::unique_ptr<SlamProblem> BuildProblem(int approach, JacobianMode mode,
                                          const Dataset& data,
                                          const Estimate& initial) {
  return std::make_unique<SlamProblem>(approach, mode, data, initial);
}

std::vector<StateError> StateErrors(const Estimate& estimate,
                                    const Dataset& data) {
  std::vector<StateError> errors(estimate.states.size());
  for (size_t k = 0; k < errors.size(); ++k) {
    const ExtendedPoseBiasd& x = estimate.states[k];
    const ExtendedPoseBiasd& truth = data.true_states[k];
    const Eigen::Quaterniond dq =
        x.quaternion().conjugate() * truth.quaternion();
    errors[k] << rotation::LogQuaternion<double>(dq).norm() * 180.0 / M_PI,
        (x.vector(epb::kVelocity) - truth.vector(epb::kVelocity)).norm(),
        (x.vector(epb::kPosition) - truth.vector(epb::kPosition)).norm(),
        (x.bias(epb::kGyro) - truth.bias(epb::kGyro)).norm(),
        (x.bias(epb::kAccel) - truth.bias(epb::kAccel)).norm();
  }
  return errors;
}

Accuracy EvaluateEstimate(const Estimate& estimate, const Dataset& data) {
  return AccuracyOf(StateErrors(estimate, data), LandmarkErrors(estimate, data));
}

Solution Solve(SlamProblem& problem, const SolveOptions& options,
               const Dataset& data) {
  ceres::Solver::Options ceres_options =
      BatchSlamSolverOptions(options, problem.problem().NumParameters());
  Solution solution;
  std::unique_ptr<RecordingCallback> callback;
  if (options.record_iterations) {
    callback =
        std::make_unique<RecordingCallback>(problem, data, &solution.history);
    ceres_options.callbacks.push_back(callback.get());
    ceres_options.update_state_every_iteration = true;
  }
  StopCallback stop(options.should_stop);
  if (options.should_stop) ceres_options.callbacks.push_back(&stop);
  ceres::Solver::Summary summary;
  ceres::Solve(ceres_options, &problem.problem(), &summary);
  solution.report = ReportFromSummary(summary);
  solution.estimate = problem.estimate();
  if (data.has_truth()) {
    solution.accuracy = EvaluateEstimate(solution.estimate, data);
  }
  return solution;
}

void RejectUnmeasuredLandmarks(const Dataset& data, const std::string& source) {
  std::vector<bool> measured(data.num_landmarks, false);
  for (const LandmarkMeasurement& m : data.measurements) {
    if (m.landmark >= 0 && m.landmark < data.num_landmarks) {
      measured[m.landmark] = true;
    }
  }
  std::vector<int> free;
  for (int j = 0; j < data.num_landmarks; ++j) {
    if (!measured[j]) free.push_back(j);
  }
  if (free.empty()) return;
  std::string list;
  for (size_t k = 0; k < free.size() && k < 5; ++k) {
    list += (k ? ", " : "") + std::to_string(free[k]);
  }
  if (free.size() > 5) list += ", ...";
  throw InputError(source, 0,
                   std::to_string(free.size()) + " of " +
                       std::to_string(data.num_landmarks) +
                       " landmarks have no measurement (" + list +
                       "): their positions are unconstrained and the problem "
                       "is singular");
}

Solution RunApproach(int approach, JacobianMode mode, const Dataset& data,
                     const SolveOptions& options) {
  const std::unique_ptr<SlamProblem> problem =
      BuildProblem(approach, mode, data, Initialize(data));
  return Solve(*problem, options, data);
}

std::vector<int> UnconstrainedLandmarks(SlamProblem& slam) {
  ceres::Problem& problem = slam.problem();
  std::vector<int> unconstrained;
  std::vector<ceres::ResidualBlockId> residuals;
  for (int j = 0; j < slam.num_landmarks(); ++j) {
    double* block = slam.landmark(j);
    residuals.clear();
    if (problem.HasParameterBlock(block)) {
      if (problem.IsParameterBlockConstant(block)) continue;
      problem.GetResidualBlocksForParameterBlock(block, &residuals);
    }
    if (residuals.empty()) unconstrained.push_back(j);
  }
  return unconstrained;
}

double EstimateDistance(const Estimate& a, const Estimate& b) {
  double distance = 0.0;
  for (size_t k = 0; k < a.states.size(); ++k) {
    distance = std::max(
        distance,
        (a.states[k].Inverse() * b.states[k]).Log().cwiseAbs().maxCoeff());
  }
  for (size_t j = 0; j < a.landmarks.size(); ++j) {
    distance = std::max(distance,
                        (a.landmarks[j] - b.landmarks[j]).cwiseAbs().maxCoeff());
  }
  return distance;
}

}  // namespace lieslam::imu
