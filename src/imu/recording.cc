#include "lieslam/imu/recording.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "lieslam/filter/imu_slam_filter.h"
#include "lieslam/imu/keyframes.h"
#include "lieslam/io/csv.h"
#include "lieslam/io/input_error.h"
#include "lieslam/lie/pose_axes.h"
#include "lieslam/lie/rotation_math.h"
#include "lieslam/solver/timing.h"

namespace lieslam::imu {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The fix's stamps must lie in the IMU's span.
void CheckInSpan(const FixFile& file, const StampedFix& fix, std::int64_t first,
                 std::int64_t last) {
  for (std::int64_t stamp : {fix.stamp, fix.first_stamp}) {
    if (file.kind != FixKind::kRelativePose && stamp == fix.first_stamp) continue;
    if (stamp < first || stamp > last) {
      throw InputError(file.name, fix.line,
                       "fix at " + std::to_string(stamp) +
                           " ns is outside the IMU's span [" +
                           std::to_string(first) + ", " + std::to_string(last) +
                           "] ns");
    }
  }
}

int StateAt(const std::vector<std::int64_t>& stamps, std::int64_t stamp) {
  return static_cast<int>(std::lower_bound(stamps.begin(), stamps.end(), stamp) -
                          stamps.begin());
}

// Linear interpolation of the ground truth at `stamp`, false outside its
// span or in one of its gaps.
bool TruthAt(const GroundTruth& truth, double max_gap, std::int64_t stamp,
             GroundTruthSample* out) {
  const auto& s = truth.samples;
  const auto upper = std::lower_bound(
      s.begin(), s.end(), stamp,
      [](const GroundTruthSample& row, std::int64_t t) { return row.stamp < t; });
  if (upper == s.end()) return false;
  if (upper->stamp == stamp) {
    *out = *upper;
    return true;
  }
  if (upper == s.begin()) return false;
  const GroundTruthSample& a = *(upper - 1);
  const GroundTruthSample& b = *upper;
  if (static_cast<double>(b.stamp - a.stamp) > max_gap) return false;
  const double f = static_cast<double>(stamp - a.stamp) /
                   static_cast<double>(b.stamp - a.stamp);
  out->stamp = stamp;
  out->attitude = a.attitude.slerp(f, b.attitude);
  out->position = a.position + f * (b.position - a.position);
  out->velocity = a.velocity + f * (b.velocity - a.velocity);
  out->gyro_bias = a.gyro_bias + f * (b.gyro_bias - a.gyro_bias);
  out->accel_bias = a.accel_bias + f * (b.accel_bias - a.accel_bias);
  return true;
}

// In lieslam's bias convention (the true rate is the sample plus the bias,
// docs/THEORY.md 11), the negative of the dataset's.
ExtendedPoseBiasd StateOf(const GroundTruthSample& s) {
  ExtendedPoseBiasd x;
  x.quaternion() = s.attitude;
  x.vector(epb::kVelocity) = s.velocity;
  x.vector(epb::kPosition) = s.position;
  x.bias(epb::kGyro) = -s.gyro_bias;
  x.bias(epb::kAccel) = -s.accel_bias;
  return x;
}

}  // namespace

ImuNoiseScale ParseImuNoiseScale(const std::string& text) {
  const std::string message =
      "--imu_noise_scale must be S or G,A,GW,AW (positive factors on the gyro "
      "and accelerometer noise densities and their random walks), got '" +
      text + "'";
  std::vector<double> factors;
  for (const std::string& field : SplitFields(text)) {
    size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(field, &used);
    } catch (const std::exception&) {
      throw std::invalid_argument(message);
    }
    if (used != field.size() || !(value > 0.0) || !std::isfinite(value)) {
      throw std::invalid_argument(message);
    }
    factors.push_back(value);
  }
  if (factors.size() == 1) {
    return {factors[0], factors[0], factors[0], factors[0]};
  }
  if (factors.size() != 4) throw std::invalid_argument(message);
  return {factors[0], factors[1], factors[2], factors[3]};
}

Dataset DatasetFromRecording(const Recording& recording,
                             const std::vector<FixFile>& fixes,
                             const RecordingOptions& options) {
  const std::vector<RecordedSample>& samples = recording.samples;
  if (samples.size() < 2) {
    throw std::invalid_argument(recording.folder + ": fewer than two IMU samples");
  }
  if (!(options.gravity > 0.0) || !std::isfinite(options.gravity)) {
    throw std::invalid_argument("--gravity must be positive");
  }
  const std::int64_t first = samples.front().stamp;
  const std::int64_t last = samples.back().stamp;
  std::int64_t begin = std::numeric_limits<std::int64_t>::max();
  std::int64_t end = std::numeric_limits<std::int64_t>::min();
  std::vector<std::int64_t> stamps;
  for (const FixFile& file : fixes) {
    for (const StampedFix& fix : file.fixes) {
      CheckInSpan(file, fix, first, last);
      stamps.push_back(fix.stamp);
      begin = std::min(begin, fix.stamp);
      end = std::max(end, fix.stamp);
      if (file.kind == FixKind::kRelativePose) {
        stamps.push_back(fix.first_stamp);
        begin = std::min(begin, fix.first_stamp);
      }
    }
  }
  if (stamps.empty()) {
    begin = first;
    end = last;
  }
  if (end <= begin) {
    throw std::invalid_argument(
        "the fixes span no time: at least two fix times are needed");
  }
  stamps.push_back(begin);
  stamps.push_back(end);
  for (const RecordedSample& s : samples) {
    if (s.stamp > begin && s.stamp < end) stamps.push_back(s.stamp);
  }
  std::sort(stamps.begin(), stamps.end());
  stamps.erase(std::unique(stamps.begin(), stamps.end()), stamps.end());

  Dataset data;
  data.gravity = Eigen::Vector3d(0.0, 0.0, -options.gravity);
  const ImuNoiseScale& scale = options.noise_scale;
  for (const double factor :
       {scale.gyro, scale.accel, scale.gyro_walk, scale.accel_walk}) {
    if (!(factor > 0.0) || !std::isfinite(factor)) {
      throw std::invalid_argument("--imu_noise_scale must be positive");
    }
  }
  ImuNoiseDensity noise = recording.sensor.noise;
  noise.gyro_density *= scale.gyro;
  noise.accel_density *= scale.accel;
  noise.gyro_random_walk *= scale.gyro_walk;
  noise.accel_random_walk *= scale.accel_walk;
  data.noise_density = noise;
  // The per-sample model at the median period: s = density / sqrt(T) for
  // every term (lieslam/models/imu_noise_density.h).
  const double root = std::sqrt(recording.median_period);
  data.noise.gyro = noise.gyro_density / root;
  data.noise.accel = noise.accel_density / root;
  data.noise.gyro_bias = noise.gyro_random_walk / root;
  data.noise.accel_bias = noise.accel_random_walk / root;
  data.start_time = 0.0;
  data.stamps = stamps;
  data.inputs.reserve(stamps.size() - 1);
  size_t held = 0;  // the sample whose input holds at stamps[k]
  for (size_t k = 0; k + 1 < stamps.size(); ++k) {
    while (held + 1 < samples.size() && samples[held + 1].stamp <= stamps[k]) {
      ++held;
    }
    ImuInput u;
    u.dt = 1e-9 * static_cast<double>(stamps[k + 1] - stamps[k]);
    u.gyro = samples[held].gyro;
    u.accel = samples[held].accel;
    data.inputs.push_back(u);
  }
  for (const FixFile& file : fixes) {
    for (const StampedFix& fix : file.fixes) {
      switch (file.kind) {
        case FixKind::kPosition: {
          PositionFix f = fix.position;
          f.state = StateAt(stamps, fix.stamp);
          data.position_fixes.push_back(f);
          break;
        }
        case FixKind::kPose: {
          PoseFix f = fix.pose;
          f.state = StateAt(stamps, fix.stamp);
          data.pose_fixes.push_back(f);
          break;
        }
        case FixKind::kRelativePose: {
          RelativePoseFix f = fix.relative;
          f.first_state = StateAt(stamps, fix.first_stamp);
          f.second_state = StateAt(stamps, fix.stamp);
          data.relative_pose_fixes.push_back(f);
          break;
        }
      }
    }
  }
  std::stable_sort(data.position_fixes.begin(), data.position_fixes.end(),
                   [](const PositionFix& a, const PositionFix& b) {
                     return a.state < b.state;
                   });
  std::stable_sort(data.pose_fixes.begin(), data.pose_fixes.end(),
                   [](const PoseFix& a, const PoseFix& b) { return a.state < b.state; });
  std::stable_sort(data.relative_pose_fixes.begin(), data.relative_pose_fixes.end(),
                   [](const RelativePoseFix& a, const RelativePoseFix& b) {
                     return a.second_state < b.second_state;
                   });
  data.prior.mean = ExtendedPoseBiasd();
  return data;
}

RecordedStart StartFromData(const Dataset& data,
                            const std::vector<RecordedSample>& before) {
  std::vector<double> times(data.num_states(), data.start_time);
  for (int k = 1; k < data.num_states(); ++k) {
    times[k] = times[k - 1] + data.inputs[k - 1].dt;
  }
  const std::vector<FixedPosition> fixes = FixedPositions(data);
  if (fixes.empty()) {
    throw std::invalid_argument(
        "a start from the data needs position or pose fixes");
  }
  RecordedStart start;
  const FixedPosition& first = fixes.front();
  // The samples from the recording's first, those before state 0 included,
  // with their times relative to state 0.
  std::vector<ImuInput> samples;
  std::vector<double> sample_times;
  for (size_t k = 0; k < before.size(); ++k) {
    const std::int64_t next =
        k + 1 < before.size() ? before[k + 1].stamp : data.stamps.front();
    samples.push_back({1e-9 * static_cast<double>(next - before[k].stamp),
                       before[k].gyro, before[k].accel});
    sample_times.push_back(-1e-9 * static_cast<double>(data.stamps.front() -
                                                       before[k].stamp));
  }
  for (int k = 0; k + 1 < data.num_states(); ++k) {
    samples.push_back(data.inputs[k]);
    sample_times.push_back(times[k]);
  }
  // At rest while the fixes' velocity over about a second (FixedVelocity:
  // noise sqrt(2) sigma / window per axis) stays within 4 of its sigmas on
  // every axis (4, not 3: a few dozen fixes times three axes would leave
  // rest early by chance); its window looks half a second ahead, so it
  // leaves rest before the motion starts.
  size_t rest_fix = 0;
  for (; rest_fix + 1 < fixes.size(); ++rest_fix) {
    double window = 0.0;
    const Eigen::Vector3d v = FixedVelocity(fixes, rest_fix + 1, &window);
    if (v.cwiseAbs().maxCoeff() * window >
        4.0 * std::sqrt(2.0) * fixes[rest_fix + 1].sigma) {
      break;
    }
  }
  // And while the gyro is still: every kStillWindow seconds' standard
  // deviation under kStillGyroDeviation on every axis. That is what finds a
  // rest before the first fix, and it ends rest at the first jolt.
  double rest_end = fixes[rest_fix].time;
  for (size_t a = 0; a < samples.size();) {
    size_t b = a;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), squares = Eigen::Vector3d::Zero();
    while (b < samples.size() && sample_times[b] - sample_times[a] < kStillWindow) {
      sum += samples[b].gyro;
      squares += samples[b].gyro.cwiseAbs2();
      ++b;
    }
    const double n = static_cast<double>(b - a);
    const Eigen::Vector3d variance = squares / n - (sum / n).cwiseAbs2();
    if (b == samples.size() ||
        variance.maxCoeff() > kStillGyroDeviation * kStillGyroDeviation) {
      rest_end = std::min(rest_end, sample_times[a]);
      break;
    }
    a = b;
  }
  const double rest_begin = sample_times.front();
  start.rest_seconds = std::max(0.0, rest_end - rest_begin);
  if (start.rest_seconds < kMinRestSeconds) start.rest_seconds = 0.0;
  // Roll and pitch from the rest period, or from the first kMinRestSeconds
  // after state 0 without one.
  const double from = start.rest_seconds > 0.0 ? rest_begin : 0.0;
  const double to = start.rest_seconds > 0.0 ? rest_end : kMinRestSeconds;
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
  double weight = 0.0;
  for (size_t k = 0; k < samples.size() && sample_times[k] < to; ++k) {
    if (sample_times[k] < from) continue;
    gyro += samples[k].gyro * samples[k].dt;
    accel += samples[k].accel * samples[k].dt;
    weight += samples[k].dt;
  }
  gyro /= weight;
  accel /= weight;
  const Eigen::Vector3d gyro_bias =
      start.rest_seconds > 0.0 ? Eigen::Vector3d(-gyro) : Eigen::Vector3d::Zero();
  // Body to world, taking the mean specific force (which at rest is
  // C^T (-g)) onto the world's up axis.
  const Eigen::Vector3d up = -data.gravity.normalized();
  Eigen::Quaterniond attitude =
      Eigen::Quaterniond::FromTwoVectors(accel.normalized(), up);
  if (!data.pose_fixes.empty()) {
    attitude = data.pose_fixes.front().pose.quaternion();
    start.heading_source = "pose fix";
    start.heading_agreement = 1.0;
  } else {
    // C~_k by the gyro from the aligned attitude, and the running integral
    // S_k of C~ f dt; over a step a -> b, R_z(psi) (S_b - S_a) = v_b - v_a
    // - g (t_b - t_a) in the horizontal plane.
    std::vector<Eigen::Vector3d> integral(data.num_states(), Eigen::Vector3d::Zero());
    Eigen::Quaterniond c = attitude;
    for (int k = 0; k + 1 < data.num_states(); ++k) {
      const ImuInput& u = data.inputs[k];
      integral[k + 1] = integral[k] + c * u.accel * u.dt;
      const Eigen::Vector3d angle = (u.gyro + gyro_bias) * u.dt;
      c = (c * rotation::ExpQuaternion<double>(angle)).normalized();
    }
    double cross = 0.0, dot = 0.0, magnitude = 0.0;
    size_t a = rest_fix;
    for (size_t b = a + 1; b < fixes.size(); ++b) {
      if (fixes[b].time - fixes[rest_fix].time > kHeadingSeconds) break;
      if (fixes[b].time - fixes[a].time < 1.0) continue;
      const Eigen::Vector3d measured = FixedVelocity(fixes, b) - FixedVelocity(fixes, a) -
                                       data.gravity * (fixes[b].time - fixes[a].time);
      const Eigen::Vector3d predicted =
          integral[fixes[b].state] - integral[fixes[a].state];
      cross += predicted.x() * measured.y() - predicted.y() * measured.x();
      dot += predicted.x() * measured.x() + predicted.y() * measured.y();
      magnitude += predicted.head<2>().norm() * measured.head<2>().norm();
      a = b;
    }
    // 0.05 (m/s)^2: well above what 2 cm fixes and a rest period give.
    if (magnitude > 0.05) {
      const double yaw = std::atan2(cross, dot);
      attitude = Eigen::AngleAxisd(yaw, up) * attitude;
      start.heading_source = "motion";
      start.heading_agreement = std::hypot(cross, dot) / magnitude;
    } else {
      start.heading_source = "none";
    }
  }
  const Eigen::Matrix3d c = attitude.toRotationMatrix();
  start.heading_deg = std::atan2(c(1, 0), c(0, 0)) * 180.0 / M_PI;
  start.state.quaternion() = attitude.normalized();
  start.state.vector(epb::kVelocity) =
      start.rest_seconds > 0.0 ? Eigen::Vector3d::Zero() : FixedVelocity(fixes, 0);
  start.state.vector(epb::kPosition) = first.position - c * first.lever_arm;
  start.state.bias(epb::kGyro) = gyro_bias;
  start.state.bias(epb::kAccel).setZero();
  return start;
}

Prior<ExtendedPoseBiasd> PriorFromStart(const Dataset& /*data*/,
                                        const RecordedStart& start) {
  Prior<ExtendedPoseBiasd> prior;
  prior.mean = start.state;
  const double attitude = start.heading_source == "none" ? 3.0 : 0.2;
  prior.sigma << Eigen::Vector3d::Constant(attitude), Eigen::Vector3d::Constant(1.0),
      Eigen::Vector3d::Constant(1.0), Eigen::Vector3d::Constant(0.1),
      Eigen::Vector3d::Constant(0.5);
  return prior;
}

RecordedEvaluation EvaluateAgainstTruth(const GroundTruth& truth,
                                        const std::vector<std::int64_t>& stamps,
                                        const std::vector<ExtendedPoseBiasd>& states,
                                        const std::vector<Matrix15>& covariances) {
  if (stamps.size() != states.size() ||
      (!covariances.empty() && covariances.size() != states.size())) {
    throw std::invalid_argument("EvaluateAgainstTruth: sizes differ");
  }
  RecordedEvaluation e;
  if (truth.samples.size() < 2) return e;
  std::vector<std::int64_t> periods;
  for (size_t i = 1; i < truth.samples.size(); ++i) {
    periods.push_back(truth.samples[i].stamp - truth.samples[i - 1].stamp);
  }
  std::nth_element(periods.begin(), periods.begin() + periods.size() / 2,
                   periods.end());
  const double max_gap = 3.0 * static_cast<double>(periods[periods.size() / 2]);
  const bool has_attitude = truth.kind != GroundTruthKind::kPosition;
  const bool has_state = truth.kind == GroundTruthKind::kState;
  double sums[5] = {0, 0, 0, 0, 0};
  long inside[5] = {0, 0, 0, 0, 0};
  double nees_pose = 0.0, nees_state = 0.0;
  for (size_t k = 0; k < states.size(); ++k) {
    GroundTruthSample row;
    if (!TruthAt(truth, max_gap, stamps[k], &row)) continue;
    const Vector15 error = PoseAxesError(states[k], StateOf(row));
    ++e.evaluated;
    e.stamps.push_back(stamps[k]);
    e.errors.push_back(error);
    const double norms[5] = {error.segment<3>(epb::kRot).norm(),
                             error.segment<3>(epb::kVel).norm(),
                             error.segment<3>(epb::kPos).norm(),
                             error.segment<3>(epb::kGyroBias).norm(),
                             error.segment<3>(epb::kAccelBias).norm()};
    for (int b = 0; b < 5; ++b) sums[b] += norms[b] * norms[b];
    e.attitude_max_deg = std::max(e.attitude_max_deg, norms[0] * 180.0 / M_PI);
    e.velocity_max = std::max(e.velocity_max, norms[1]);
    e.position_max = std::max(e.position_max, norms[2]);
    e.final_gyro_bias_error = error.segment<3>(epb::kGyroBias);
    e.final_accel_bias_error = error.segment<3>(epb::kAccelBias);
    if (covariances.empty()) continue;
    const Matrix15& p = covariances[k];
    const Vector15 sigma = p.diagonal().cwiseSqrt();
    e.sigmas.push_back(sigma);
    for (int b = 0; b < 5; ++b) {
      inside[b] += (error.segment<3>(3 * b).cwiseAbs().array() <=
                    3.0 * sigma.segment<3>(3 * b).array())
                       .count();
    }
    const Eigen::Matrix<double, 9, 1> pose_error = error.head<9>();
    nees_pose += pose_error.dot(p.topLeftCorner<9, 9>().ldlt().solve(pose_error));
    nees_state += error.dot(p.ldlt().solve(error));
    e.final_gyro_bias_sigmas =
        (error.segment<3>(epb::kGyroBias).cwiseAbs().array() /
         sigma.segment<3>(epb::kGyroBias).array())
            .maxCoeff();
    e.final_accel_bias_sigmas =
        (error.segment<3>(epb::kAccelBias).cwiseAbs().array() /
         sigma.segment<3>(epb::kAccelBias).array())
            .maxCoeff();
  }
  if (e.evaluated == 0) return e;
  const double n = e.evaluated;
  e.attitude_rmse_deg = std::sqrt(sums[0] / n) * 180.0 / M_PI;
  e.velocity_rmse = std::sqrt(sums[1] / n);
  e.position_rmse = std::sqrt(sums[2] / n);
  e.gyro_bias_rmse = std::sqrt(sums[3] / n);
  e.accel_bias_rmse = std::sqrt(sums[4] / n);
  for (int b = 0; b < 5; ++b) e.within_3_sigma[b] = inside[b] / (3.0 * n);
  e.nees_pose = nees_pose / n;
  e.nees_state = nees_state / n;
  if (!has_attitude) {
    e.attitude_rmse_deg = e.attitude_max_deg = kNaN;
    e.within_3_sigma[0] = kNaN;
  }
  if (!has_state) {
    e.velocity_rmse = e.velocity_max = e.gyro_bias_rmse = e.accel_bias_rmse = kNaN;
    e.final_gyro_bias_sigmas = e.final_accel_bias_sigmas = kNaN;
    e.final_gyro_bias_error.setConstant(kNaN);
    e.final_accel_bias_error.setConstant(kNaN);
    for (int b = 1; b < 5; ++b) {
      if (b != 2) e.within_3_sigma[b] = kNaN;
    }
    e.nees_pose = e.nees_state = kNaN;
  }
  if (covariances.empty()) {
    for (double& share : e.within_3_sigma) share = kNaN;
    e.nees_pose = e.nees_state = kNaN;
    e.final_gyro_bias_sigmas = e.final_accel_bias_sigmas = kNaN;
  }
  return e;
}

RecordedSolution SolveRecording(Dataset& data, const Recording& recording,
                                const RecordedSolveOptions& options) {
  const GroundTruth& truth = recording.truth;
  RecordedSolution result;
  const auto start = std::chrono::steady_clock::now();
  std::vector<RecordedSample> before;
  for (const RecordedSample& sample : recording.samples) {
    if (!data.stamps.empty() && sample.stamp < data.stamps.front()) {
      before.push_back(sample);
    }
  }
  result.start = StartFromData(data, before);
  data.prior = PriorFromStart(data, result.start);
  result.start_time = SecondsSince(start);
  result.smoother = SolveKeyframes(data, options.keyframes, options.solve);
  for (int k : result.smoother.keyframes) {
    result.keyframe_stamps.push_back(data.stamps.empty() ? 0 : data.stamps[k]);
  }
  if (truth.samples.empty() || data.stamps.empty()) return result;
  result.smoother_evaluation =
      EvaluateAgainstTruth(truth, result.keyframe_stamps,
                           result.smoother.solution.estimate.states,
                           result.smoother.covariances);
  if (!options.baselines) return result;
  const Estimate dead_reckoning =
      EstimateAt(DeadReckon(data, data.prior.mean), result.smoother.keyframes);
  result.dead_reckoning_evaluation = EvaluateAgainstTruth(
      truth, result.keyframe_stamps, dead_reckoning.states, {});
  const auto filter_start = std::chrono::steady_clock::now();
  std::vector<Matrix15> filter_covariances;
  const Estimate filtered = filter::RunImuSlamFilter(data, &filter_covariances);
  result.filter_time = SecondsSince(filter_start);
  Estimate at_keyframes;
  std::vector<Matrix15> covariances;
  for (int k : result.smoother.keyframes) {
    const ExtendedPoseBiasd& x = filtered.states[k];
    at_keyframes.states.push_back(x);
    const Matrix15 a = TangentToPoseAxes(x, Perturbation::kRight);
    covariances.push_back(a * filter_covariances[k] * a.transpose());
  }
  result.filter_evaluation = EvaluateAgainstTruth(truth, result.keyframe_stamps,
                                                  at_keyframes.states, covariances);
  return result;
}

}  // namespace lieslam::imu
