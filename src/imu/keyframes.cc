#include "lieslam/imu/keyframes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <thread>
#include <type_traits>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <ceres/iteration_callback.h>
#include <ceres/solver.h>

#include "lieslam/factors/invariant_landmark_factor.h"
#include "lieslam/factors/landmark_factor.h"
#include "lieslam/factors/pose_fix_factor.h"
#include "lieslam/factors/position_fix_factor.h"
#include "lieslam/factors/prior_factor.h"
#include "lieslam/filter/imu_slam_filter.h"
#include "lieslam/lie/pose_axes.h"
#include "lieslam/solver/marginals.h"
#include "lieslam/solver/timing.h"
#include "src/solver/held_block.h"

namespace lieslam::imu {
namespace {

constexpr int kStateSize = ExtendedPoseBiasd::kNumParameters;

void CheckData(const Dataset& data) {
  for (size_t k = 0; k < data.inputs.size(); ++k) {
    try {
      ValidateSample(data.inputs[k]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("sample " + std::to_string(k) + ": " +
                                  e.what());
    }
  }
  for (const LandmarkMeasurement& m : data.measurements) {
    if (m.landmark < 0 || m.landmark >= data.num_landmarks || m.state < 0 ||
        m.state >= data.num_states()) {
      throw std::invalid_argument("measurement of an unknown state/landmark");
    }
  }
  const auto known = [&](int state) {
    return state >= 0 && state < data.num_states();
  };
  for (const PositionFix& f : data.position_fixes) {
    if (!known(f.state)) throw std::invalid_argument("position fix of an unknown state");
  }
  for (const PoseFix& f : data.pose_fixes) {
    if (!known(f.state)) throw std::invalid_argument("pose fix of an unknown state");
  }
  for (const RelativePoseFix& f : data.relative_pose_fixes) {
    if (!known(f.first_state) || !known(f.second_state) ||
        f.first_state >= f.second_state) {
      throw std::invalid_argument(
          "relative pose fix needs two known states in time order");
    }
  }
}

// S with S^T S = covariance^-1 (S upper).
template <int N>
Eigen::Matrix<double, N, N> SqrtInformationOf(
    const Eigen::Matrix<double, N, N>& covariance) {
  const Eigen::Matrix<double, N, N> information =
      covariance.inverse().template selfadjointView<Eigen::Upper>();
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(information);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("a fix's covariance is not positive definite");
  }
  return llt.matrixU();
}

// Every state an aiding measurement is taken at, ascending (with repeats).
std::vector<int> MeasuredStates(const Dataset& data) {
  std::vector<int> states;
  for (const LandmarkMeasurement& m : data.measurements) states.push_back(m.state);
  for (const PositionFix& f : data.position_fixes) states.push_back(f.state);
  for (const PoseFix& f : data.pose_fixes) states.push_back(f.state);
  for (const RelativePoseFix& f : data.relative_pose_fixes) {
    states.push_back(f.first_state);
    states.push_back(f.second_state);
  }
  std::sort(states.begin(), states.end());
  return states;
}

// With SolveOptions::record_iterations: the cost and, with ground truth,
// the accuracy at the keyframes after every iteration; iteration 0 only in
// the first of the solves (re-integration rounds continue the count).
class KeyframeRecorder final : public ceres::IterationCallback {
 public:
  KeyframeRecorder(const KeyframeProblem& problem, const Dataset* truth,
                   std::vector<IterationRecord>* history)
      : problem_(problem), truth_(truth), history_(history) {}
  ceres::CallbackReturnType operator()(
      const ceres::IterationSummary& summary) override {
    if (summary.iteration == 0 && !history_->empty()) {
      return ceres::SOLVER_CONTINUE;
    }
    IterationRecord record;
    record.iteration = static_cast<int>(history_->size());
    record.cost = summary.cost;
    if (truth_ != nullptr) {
      record.accuracy = EvaluateEstimate(problem_.estimate(), *truth_);
    }
    history_->push_back(std::move(record));
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const KeyframeProblem& problem_;
  const Dataset* truth_;
  std::vector<IterationRecord>* history_;
};

}  // namespace

KeyframeSchedule ParseKeyframeSchedule(const std::string& text) {
  const auto fail = [&](const std::string& why) {
    return std::invalid_argument("--keyframes: " + why + ", got '" + text +
                                 "' (every:N | dt:SECONDS | measurements)");
  };
  KeyframeSchedule schedule;
  if (text == "measurements") {
    schedule.kind = KeyframeSchedule::Kind::kMeasurements;
    return schedule;
  }
  const size_t colon = text.find(':');
  if (colon == std::string::npos) throw fail("unknown schedule");
  const std::string kind = text.substr(0, colon);
  const std::string value = text.substr(colon + 1);
  char* end = nullptr;
  if (kind == "every") {
    const long n = std::strtol(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || n < 2 || n > 1000000000) {
      throw fail(
          "every:N needs an integer N >= 2 (a keyframe interval needs two "
          "samples; one state per sample is the run without --keyframes)");
    }
    schedule.kind = KeyframeSchedule::Kind::kEvery;
    schedule.every = static_cast<int>(n);
    return schedule;
  }
  if (kind == "dt") {
    const double seconds = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !(seconds > 0.0) ||
        !std::isfinite(seconds)) {
      throw fail("dt:SECONDS needs a positive, finite number of seconds");
    }
    schedule.kind = KeyframeSchedule::Kind::kInterval;
    schedule.interval = seconds;
    return schedule;
  }
  throw fail("unknown schedule");
}

std::string KeyframeScheduleName(const KeyframeSchedule& schedule) {
  switch (schedule.kind) {
    case KeyframeSchedule::Kind::kEvery:
      return "every:" + std::to_string(schedule.every);
    case KeyframeSchedule::Kind::kInterval: {
      char buffer[64];
      std::snprintf(buffer, sizeof(buffer), "dt:%g", schedule.interval);
      return buffer;
    }
    case KeyframeSchedule::Kind::kMeasurements:
      return "measurements";
  }
  return "";
}

std::vector<int> SelectKeyframes(const Dataset& data,
                                 const KeyframeSchedule& schedule) {
  const int last = data.num_states() - 1;
  if (last < 2) {
    throw std::invalid_argument("keyframes need at least two IMU samples");
  }
  std::vector<bool> chosen(data.num_states(), false);
  if (schedule.kind == KeyframeSchedule::Kind::kEvery) {
    for (int k = 0; k <= last; k += schedule.every) chosen[k] = true;
  } else if (schedule.kind == KeyframeSchedule::Kind::kInterval) {
    const double period = MedianSamplePeriod(data);
    if (schedule.interval < period * (1.0 - 1e-9)) {
      throw std::invalid_argument(
          "--keyframes=" + KeyframeScheduleName(schedule) +
          " is finer than the IMU's sample period (" + std::to_string(period) +
          " s)");
    }
    // Time of state k relative to the start, summed in order; the next
    // keyframe is the first state at or after the next multiple.
    double t = 0.0;
    double next = schedule.interval;
    for (int k = 1; k <= last; ++k) {
      t += data.inputs[k - 1].dt;
      // 1e-9 s: the log's own time tolerance, so that a multiple that falls
      // on a sample up to rounding takes that sample.
      if (t >= next - 1e-9) {
        chosen[k] = true;
        // The first multiple after t, in one step across a long gap.
        next = (std::floor((t + 1e-9) / schedule.interval) + 1.0) *
               schedule.interval;
      }
    }
  }
  // A keyframe interval needs two samples: one sample's nine motion errors
  // come from its six input noises, so its covariance has rank 12 of 15.
  // Scheduled keyframes closer than that to the previous one (or to the last
  // state) are skipped; measurement states are kept, and two of them one
  // sample apart are refused.
  std::vector<bool> forced(data.num_states(), false);
  forced[0] = true;
  forced[last] = true;
  for (int state : MeasuredStates(data)) {
    if (state >= 0 && state <= last) forced[state] = true;
  }
  std::vector<int> keyframes = {0};
  for (int k = 1; k <= last; ++k) {
    if (!chosen[k] && !forced[k]) continue;
    if (!forced[k] && k - keyframes.back() < 2) continue;
    if (forced[k] && k - keyframes.back() < 2 && !forced[keyframes.back()]) {
      keyframes.pop_back();
    }
    keyframes.push_back(k);
  }
  for (size_t i = 1; i < keyframes.size(); ++i) {
    if (keyframes[i] - keyframes[i - 1] < 2) {
      throw std::invalid_argument(
          "states " + std::to_string(keyframes[i - 1]) + " and " +
          std::to_string(keyframes[i]) +
          " both carry measurements one sample apart: a keyframe interval "
          "needs at least two samples (one sample's preintegrated covariance "
          "has rank 12 of 15)");
    }
  }
  return keyframes;
}

std::vector<FixedPosition> FixedPositions(const Dataset& data) {
  std::vector<double> times(data.num_states(), data.start_time);
  for (int k = 1; k < data.num_states(); ++k) {
    times[k] = times[k - 1] + data.inputs[k - 1].dt;
  }
  std::vector<FixedPosition> fixed;
  for (const PositionFix& f : data.position_fixes) {
    fixed.push_back({f.state, times[f.state], f.position, f.lever_arm,
                     std::sqrt(f.covariance.diagonal().maxCoeff())});
  }
  if (fixed.empty()) {
    for (const PoseFix& f : data.pose_fixes) {
      fixed.push_back({f.state, times[f.state], f.pose.vector(0),
                       Eigen::Vector3d::Zero(),
                       std::sqrt(f.covariance.diagonal().tail<3>().maxCoeff())});
    }
  }
  return fixed;
}

Eigen::Vector3d FixedVelocity(const std::vector<FixedPosition>& fixed, size_t i,
                              double* window) {
  size_t a = i;
  size_t b = i;
  while (a > 0 && fixed[i].time - fixed[a].time < 0.5) --a;
  while (b + 1 < fixed.size() && fixed[b].time - fixed[i].time < 0.5) ++b;
  if (window != nullptr) *window = fixed[b].time - fixed[a].time;
  if (a == b) return Eigen::Vector3d::Zero();
  return (fixed[b].position - fixed[a].position) / (fixed[b].time - fixed[a].time);
}

PreintegratedError ApproachPreintegratedError(int approach) {
  return ApproachPerturbation(approach) == Perturbation::kRight
             ? PreintegratedError::kLeftInvariant
             : PreintegratedError::kRightInvariant;
}

KeyframeProblem::KeyframeProblem(const Dataset& data,
                                 const KeyframeOptions& options)
    : data_(data),
      keyframes_((CheckData(data), SelectKeyframes(data, options.schedule))),
      error_(options.error.value_or(ApproachPreintegratedError(options.approach))),
      perturbation_(ApproachPerturbation(options.approach)),
      num_landmarks_(data.num_landmarks),
      noise_(NoiseDensityOf(data)) {
  ValidateNoiseDensity(noise_);
  const int intervals = num_keyframes() - 1;
  if (intervals < 1) {
    throw std::invalid_argument("keyframes need at least two states");
  }
  times_.resize(data.num_states());
  times_[0] = data.start_time;
  for (int k = 1; k < data.num_states(); ++k) {
    times_[k] = times_[k - 1] + data.inputs[k - 1].dt;
  }
  const auto start = std::chrono::steady_clock::now();
  const Eigen::Vector3d bg = data.prior.mean.bias(epb::kGyro);
  const Eigen::Vector3d ba = data.prior.mean.bias(epb::kAccel);
  motions_.resize(intervals);
  const bool forster = error_ == PreintegratedError::kForster;
  if (forster) {
    forster_.assign(intervals, ForsterPreintegration(bg, ba, noise_));
  } else {
    invariant_.assign(intervals, ImuPreintegration(bg, ba, noise_));
  }
  // Intervals [first, end) of one thread; the threads write disjoint
  // elements of the sized vectors.
  const auto integrate = [&](int first, int end) {
    for (int i = first; i < end; ++i) {
      for (int k = keyframes_[i]; k < keyframes_[i + 1]; ++k) {
        if (forster) {
          forster_[i].Integrate(data.inputs[k]);
        } else {
          invariant_[i].Integrate(data.inputs[k]);
        }
      }
      motions_[i] = forster ? forster_[i].Motion() : invariant_[i].Motion(error_);
    }
  };
  const int threads = std::max(1, std::min(options.threads, intervals));
  // A failure in a worker (a covariance that is not positive definite) is
  // rethrown here, the first thread's first.
  std::vector<std::exception_ptr> failures(threads);
  const auto run = [&](int t) {
    try {
      integrate(intervals * t / threads, intervals * (t + 1) / threads);
    } catch (...) {
      failures[t] = std::current_exception();
    }
  };
  std::vector<std::thread> workers;
  try {
    for (int t = 1; t < threads; ++t) workers.emplace_back(run, t);
  } catch (...) {
    // A thread that could not start: the started ones finish first.
    for (std::thread& worker : workers) worker.join();
    throw;
  }
  run(0);
  for (std::thread& worker : workers) worker.join();
  for (const std::exception_ptr& failure : failures) {
    if (failure) std::rethrow_exception(failure);
  }
  preintegration_time_ = SecondsSince(start);

  parameters_.resize(kStateSize * num_keyframes() + 3 * num_landmarks_);
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_ = std::make_unique<ceres::Problem>(problem_options);
  residuals_ending_at_.resize(num_keyframes());
  const auto add = [&](auto side) {
    constexpr Perturbation kSide = decltype(side)::value;
    manifold_ = std::make_unique<PerturbationManifold<ExtendedPoseBiasd, kSide>>();
    const Matrix15 prior_sqrt_information =
        data.prior.sigma.cwiseInverse().asDiagonal();
    const auto add_residual = [&](ceres::CostFunction* cost,
                                  std::vector<double*> blocks, int first,
                                  int last) {
      problem_->AddResidualBlock(cost, nullptr, blocks);
      residuals_ending_at_[last].push_back(static_cast<int>(residuals_.size()));
      residuals_.push_back({cost, std::move(blocks), first, last});
    };
    add_residual(new PriorFactor<ExtendedPoseBiasd, kSide>(
                     data.prior.mean, prior_sqrt_information),
                 {state(0)}, 0, 0);
    for (int i = 0; i < intervals; ++i) {
      add_residual(
          new PreintegratedImuFactor<kSide>(&motions_[i], error_, data.gravity),
          {state(i), state(i + 1)}, i, i + 1);
    }
    const double sigma = data.noise.landmark;
    const Eigen::Matrix3d sqrt_information = Eigen::Matrix3d::Identity() / sigma;
    const Eigen::Matrix3d covariance =
        Eigen::Matrix3d::Identity() * sigma * sigma;
    for (const PositionFix& f : data.position_fixes) {
      const int k = KeyframeOf(f.state);
      add_residual(new PositionFixFactor<kSide>(f.position, f.lever_arm,
                                                SqrtInformationOf<3>(f.covariance)),
                   {state(k)}, k, k);
    }
    for (const PoseFix& f : data.pose_fixes) {
      const int k = KeyframeOf(f.state);
      add_residual(
          new PoseFixFactor<kSide>(f.pose, SqrtInformationOf<6>(f.covariance)),
          {state(k)}, k, k);
    }
    for (const RelativePoseFix& f : data.relative_pose_fixes) {
      const int i = KeyframeOf(f.first_state);
      const int j = KeyframeOf(f.second_state);
      add_residual(new RelativePoseFixFactor<kSide>(
                       f.relative, SqrtInformationOf<6>(f.covariance)),
                   {state(i), state(j)}, i, j);
    }
    for (const LandmarkMeasurement& m : data.measurements) {
      const int k = KeyframeOf(m.state);
      ceres::CostFunction* cost = nullptr;
      if (options.mode == JacobianMode::kThesis && options.approach >= 4) {
        cost = new InvariantLandmarkFactor<kSide>(m.position, covariance);
      } else {
        cost = new LandmarkFactor<kSide>(m.position, sqrt_information);
      }
      add_residual(cost, {state(k), landmark(m.landmark)}, k, k);
    }
  };
  if (perturbation_ == Perturbation::kRight) {
    add(std::integral_constant<Perturbation, Perturbation::kRight>{});
  } else {
    add(std::integral_constant<Perturbation, Perturbation::kLeft>{});
  }
  for (int k = 0; k < num_keyframes(); ++k) {
    problem_->SetManifold(state(k), manifold_.get());
  }
  SetEstimate(DeadReckoning());
}

double* KeyframeProblem::state(int k) {
  return parameters_.data() + kStateSize * k;
}

double* KeyframeProblem::landmark(int j) {
  return parameters_.data() + kStateSize * num_keyframes() + 3 * j;
}

Estimate KeyframeProblem::DeadReckoning() const {
  const std::vector<FixedPosition> fixed = FixedPositions(data_);
  std::vector<int> fixed_at(num_keyframes(), -1);
  for (size_t i = 0; i < fixed.size(); ++i) {
    fixed_at[KeyframeOf(fixed[i].state)] = static_cast<int>(i);
  }
  std::vector<const PoseFix*> pose_at(num_keyframes(), nullptr);
  for (const PoseFix& f : data_.pose_fixes) pose_at[KeyframeOf(f.state)] = &f;
  Estimate estimate;
  estimate.states.reserve(num_keyframes());
  estimate.states.push_back(data_.prior.mean);
  for (int i = 0; i + 1 < num_keyframes(); ++i) {
    ExtendedPoseBiasd x = PredictInterval(i, estimate.states.back());
    if (const PoseFix* pose = pose_at[i + 1]) {
      x.quaternion() = pose->pose.quaternion();
      x.vector(epb::kPosition) = pose->pose.vector(0);
    }
    if (fixed_at[i + 1] >= 0) {
      const FixedPosition& f = fixed[fixed_at[i + 1]];
      x.vector(epb::kPosition) = f.position - x.rotation() * f.lever_arm;
      x.vector(epb::kVelocity) = FixedVelocity(fixed, fixed_at[i + 1]);
    }
    estimate.states.push_back(x);
  }
  estimate.landmarks.assign(num_landmarks_, Eigen::Vector3d::Zero());
  std::vector<bool> seen(num_landmarks_, false);
  for (const LandmarkMeasurement& m : data_.measurements) {
    if (seen[m.landmark]) continue;
    seen[m.landmark] = true;
    estimate.landmarks[m.landmark] =
        LandmarkFromMeasurement(estimate.states[KeyframeOf(m.state)], m);
  }
  return estimate;
}

ExtendedPoseBiasd KeyframeProblem::PredictInterval(
    int interval, const ExtendedPoseBiasd& x) const {
  return error_ == PreintegratedError::kForster
             ? forster_[interval].Predict(x, data_.gravity)
             : invariant_[interval].Predict(x, data_.gravity);
}

int KeyframeProblem::KeyframeOf(int state) const {
  return static_cast<int>(
      std::lower_bound(keyframes_.begin(), keyframes_.end(), state) -
      keyframes_.begin());
}

int KeyframeProblem::InitializeIncrementally(
    const IncrementalOptions& incremental, const SolveOptions& solve) {
  // The keyframe problem as an IncrementalProblem: a window problem holds
  // the residual blocks whose keyframes all lie in the window (with the held
  // keyframe before it), sharing the cost functions and the parameter memory
  // of the whole problem, so that a window solve writes the estimate in
  // place.
  class Windows final : public IncrementalProblem {
   public:
    Windows(KeyframeProblem& p, const SolveOptions& solve,
            int max_iterations)
        : p_(p), first_seen_(p.num_landmarks_, p.num_keyframes()) {
      solve_ = solve;
      solve_.record_iterations = false;
      solve_.max_iterations = std::min(solve.max_iterations, max_iterations);
    }
    int num_states() const override { return p_.num_keyframes(); }
    double state_time(int k) const override { return p_.keyframe_time(k); }
    void DeadReckon(int begin, int end) override {
      for (int k = begin; k < end; ++k) {
        const ExtendedPoseBiasd x =
            k == 0 ? p_.data_.prior.mean
                   : p_.PredictInterval(
                         k - 1, ExtendedPoseBiasd(ExtendedPoseBiasd::ViewType<
                                                  ConstMap>(p_.state(k - 1))));
        x.ToArray(p_.state(k));
      }
    }
    void InitializeLandmarks(int begin, int end) override {
      // Measurements are sorted by state: those of keyframes begin..end-1.
      const auto& all = p_.data_.measurements;
      const auto before = [&](int state) {
        return std::partition_point(
            all.begin(), all.end(),
            [state](const LandmarkMeasurement& m) { return m.state < state; });
      };
      const int last_state = p_.keyframes_[end - 1];
      for (auto it = before(p_.keyframes_[begin]); it != before(last_state + 1);
           ++it) {
        const LandmarkMeasurement& m = *it;
        const int k = p_.KeyframeOf(m.state);
        if (first_seen_[m.landmark] < p_.num_keyframes()) continue;
        first_seen_[m.landmark] = k;
        const ExtendedPoseBiasd x{
            ExtendedPoseBiasd::ViewType<ConstMap>(p_.state(k))};
        Eigen::Map<Eigen::Vector3d>(p_.landmark(m.landmark)) =
            LandmarkFromMeasurement(x, m);
      }
    }
    void SelectStates(int first, int end) override {
      first_ = first;
      end_ = end;
    }
    void SolveCurrent() override {
      const int cut_begin = first_ > 0 ? first_ - 1 : 0;
      ceres::Problem::Options options;
      options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
      options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
      ceres::Problem window(options);
      for (int k = cut_begin; k < end_; ++k) {
        for (int index : p_.residuals_ending_at_[k]) {
          const ResidualEntry& r = p_.residuals_[index];
          if (r.first_keyframe < cut_begin) continue;
          window.AddResidualBlock(r.cost, nullptr, r.blocks);
        }
      }
      for (int k = cut_begin; k < end_; ++k) {
        window.SetManifold(p_.state(k), p_.manifold_.get());
      }
      if (first_ > 0) HoldAtCurrentValue(window, p_.state(cut_begin));
      // Landmarks first seen before the first free keyframe keep their
      // values: they couple every keyframe of the window, and freeing them
      // costs most of a window solve's factorization; the whole-problem
      // solve refines them.
      for (int j = 0; j < p_.num_landmarks_; ++j) {
        if (first_seen_[j] < first_ && window.HasParameterBlock(p_.landmark(j))) {
          window.SetParameterBlockConstant(p_.landmark(j));
        }
      }
      ceres::Solver::Summary summary;
      ceres::Solve(BatchSlamSolverOptions(solve_, window.NumParameters()),
                   &window, &summary);
    }

   private:
    KeyframeProblem& p_;
    SolveOptions solve_;
    // Keyframe of each landmark's first observation (num_keyframes() until
    // seen).
    std::vector<int> first_seen_;
    int first_ = 0;
    int end_ = 0;
  };
  Windows windows(*this, solve, incremental.window_max_iterations);
  return lieslam::InitializeIncrementally(windows, incremental.window,
                                          incremental.window_lag);
}

void KeyframeProblem::SetEstimate(const Estimate& estimate) {
  for (int k = 0; k < num_keyframes(); ++k) estimate.states[k].ToArray(state(k));
  for (int j = 0; j < num_landmarks_; ++j) {
    Eigen::Map<Eigen::Vector3d>(landmark(j)) = estimate.landmarks[j];
  }
}

Estimate KeyframeProblem::estimate() const {
  return EstimateFromParameters(parameters_.data(), num_keyframes(),
                                num_landmarks_);
}

int KeyframeProblem::ReintegrateWhereNeeded(double fraction) {
  const Estimate current = estimate();
  int count = 0;
  for (int i = 0; i + 1 < num_keyframes(); ++i) {
    const Eigen::Vector3d bg = current.states[i].bias(epb::kGyro);
    const Eigen::Vector3d ba = current.states[i].bias(epb::kAccel);
    const bool needed = error_ == PreintegratedError::kForster
                            ? forster_[i].NeedsReintegration(bg, ba, fraction)
                            : invariant_[i].NeedsReintegration(bg, ba, fraction);
    if (!needed) continue;
    Preintegrate(i, bg, ba);
    ++count;
  }
  return count;
}

void KeyframeProblem::Preintegrate(int interval, const Eigen::Vector3d& gyro_bias,
                                   const Eigen::Vector3d& accel_bias) {
  if (error_ == PreintegratedError::kForster) {
    forster_[interval].Reintegrate(gyro_bias, accel_bias);
    motions_[interval] = forster_[interval].Motion();
  } else {
    invariant_[interval].Reintegrate(gyro_bias, accel_bias);
    motions_[interval] = invariant_[interval].Motion(error_);
  }
}

KeyframeSolution SolveKeyframes(const Dataset& data,
                                const KeyframeOptions& options,
                                const SolveOptions& solve) {
  const auto start = std::chrono::steady_clock::now();
  KeyframeOptions with_threads = options;
  with_threads.threads = std::max(options.threads, solve.threads);
  KeyframeProblem problem(data, with_threads);
  KeyframeSolution result;
  result.build_time = SecondsSince(start);
  result.preintegration_time = problem.preintegration_time();
  result.keyframes = problem.keyframes();
  for (int k = 0; k < problem.num_keyframes(); ++k) {
    result.times.push_back(problem.keyframe_time(k));
  }
  result.error = problem.error();
  const auto init_start = std::chrono::steady_clock::now();
  if (options.start == InitStrategy::kIncremental) {
    result.windows = problem.InitializeIncrementally(options.incremental, solve);
  } else if (options.start == InitStrategy::kFilter) {
    problem.SetEstimate(
        EstimateAt(filter::RunImuSlamFilter(data), result.keyframes));
  } else if (options.start == InitStrategy::kTruth) {
    if (!data.has_truth() ||
        static_cast<int>(data.true_states.size()) != data.num_states() ||
        static_cast<int>(data.true_landmarks.size()) != data.num_landmarks) {
      throw std::invalid_argument(
          "--init=truth: the data has no ground truth of every state and "
          "landmark");
    }
    Estimate truth;
    for (int k : result.keyframes) truth.states.push_back(data.true_states[k]);
    truth.landmarks = data.true_landmarks;
    problem.SetEstimate(truth);
  } else if (options.start != InitStrategy::kDeadReckoning) {
    throw std::invalid_argument(
        std::string("keyframes start from dead_reckoning, incremental, "
                    "filter or truth, not ") +
        InitStrategyName(options.start));
  }
  result.init_time = SecondsSince(init_start);
  ceres::Solver::Options with_stop =
      BatchSlamSolverOptions(solve, problem.problem().NumParameters());
  StopCallback stop(solve.should_stop);
  if (solve.should_stop) with_stop.callbacks.push_back(&stop);
  const Dataset truth =
      data.has_truth() ? TruthAt(data, result.keyframes) : Dataset();
  KeyframeRecorder recorder(problem, data.has_truth() ? &truth : nullptr,
                            &result.solution.history);
  if (solve.record_iterations) {
    with_stop.callbacks.push_back(&recorder);
    with_stop.update_state_every_iteration = true;
  }
  SolveReport total;
  double initial_cost = 0.0;
  for (int round = 0;; ++round) {
    ceres::Solver::Summary summary;
    ceres::Solve(with_stop, &problem.problem(), &summary);
    ++result.solves;
    const SolveReport report = ReportFromSummary(summary);
    if (round == 0) initial_cost = report.initial_cost;
    const int iterations = total.iterations + report.iterations;
    const double wall = total.wall_time + report.wall_time;
    const double evaluation = total.evaluation_time + report.evaluation_time;
    const double linear = total.linear_solver_time + report.linear_solver_time;
    total = report;
    total.iterations = iterations;
    total.wall_time = wall;
    total.evaluation_time = evaluation;
    total.linear_solver_time = linear;
    if (!report.converged || round >= options.max_reintegration_rounds) break;
    const int reintegrated =
        problem.ReintegrateWhereNeeded(options.reintegration_fraction);
    if (reintegrated == 0) break;
    result.reintegrated_intervals += reintegrated;
  }
  total.initial_cost = initial_cost;
  result.solution.report = total;
  result.solution.estimate = problem.estimate();
  if (data.has_truth()) {
    result.solution.accuracy = EvaluateEstimate(result.solution.estimate, truth);
  }
  if (options.marginals) {
    const auto marginals_start = std::chrono::steady_clock::now();
    std::vector<const double*> blocks;
    for (int k = 0; k < problem.num_keyframes(); ++k) {
      blocks.push_back(problem.state(k));
    }
    try {
      const std::vector<Eigen::MatrixXd> covariances =
          CovarianceBlocks(problem.problem(), blocks);
      for (int k = 0; k < problem.num_keyframes(); ++k) {
        const Matrix15 a = TangentToPoseAxes(result.solution.estimate.states[k],
                                             problem.perturbation());
        result.covariances.push_back(a * covariances[k] * a.transpose());
        result.sigmas.push_back(result.covariances.back().diagonal().cwiseSqrt());
      }
    } catch (const SingularInformationError& error) {
      result.marginals_error = error.what();
    }
    result.marginals_time = SecondsSince(marginals_start);
    if (data.has_truth() && !result.sigmas.empty()) {
      long inside = 0;
      for (size_t k = 0; k < result.sigmas.size(); ++k) {
        const Vector15 error = PoseAxesError(result.solution.estimate.states[k],
                                             truth.true_states[k]);
        inside += (error.cwiseAbs().array() <= 3.0 * result.sigmas[k].array())
                      .count();
      }
      result.solution.accuracy.within_3_sigma =
          static_cast<double>(inside) / (15.0 * result.sigmas.size());
    }
  }
  return result;
}

Dataset TruthAt(const Dataset& data, const std::vector<int>& states) {
  Dataset truth;
  truth.true_landmarks = data.true_landmarks;
  truth.num_landmarks = data.num_landmarks;
  for (int k : states) truth.true_states.push_back(data.true_states.at(k));
  return truth;
}

Estimate EstimateAt(const Estimate& estimate, const std::vector<int>& states) {
  Estimate out;
  out.landmarks = estimate.landmarks;
  for (int k : states) out.states.push_back(estimate.states.at(k));
  return out;
}

}  // namespace lieslam::imu
