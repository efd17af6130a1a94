#include "lieslam/filter/filter_log.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "lieslam/io/atomic_file.h"
#include "lieslam/io/input_error.h"
#include "lieslam/lie/rotation_math.h"
#include "lieslam/solver/chi_squared.h"
#include "src/io/log_records.h"

namespace lieslam::filter {
namespace {

using log_format::LineParser;


// A variance that may be zero (the bias walk).
double NonNegative(const LineParser& p, size_t i, const char* what) {
  const double value = p.Double(i);
  if (!(value >= 0)) p.Fail(std::string(what) + " must be >= 0");
  return value;
}

}  // namespace

FilterDataset ReadFilterLog(std::istream& in, const std::string& name) {
  log_format::RecordReader reader(in, name);
  const LogModel model = log_format::ReadLogHeader(reader).model;
  if (model != LogModel::kSe3Landmarks) {
    throw InputError(name, reader.line_number(),
                     (model == LogModel::kImu ? std::string("an IMU")
                                              : std::string("a ") + LogModelName(model)) +
                         " log, not an se3_landmarks log");
  }
  FilterDataset data;
  log_format::HeaderTracker header(
      {"noise", "prior", "gyro_bias_prior", "landmarks", "start_time"},
      {"gyrovel", "position", "relpos", "landmark", "true_pose", "true_gyro_bias"});
  double next_time = 0.0;
  while (reader.Next()) {
    const LineParser p = reader.record();
    const std::string& type = p.type();
    if (header.Header(p)) {
      if (type == "noise") {
        p.ExpectCount(12);
        for (int i = 0; i < 6; ++i) {
          data.input_variances(i) = p.Positive(1 + i, "noise variances");
        }
        for (int i = 0; i < 3; ++i) {
          data.bias_variances(i) = NonNegative(p, 7 + i, "bias walk variances");
        }
        for (int i = 0; i < 3; ++i) {
          data.measurement_variances(i) = p.Positive(10 + i, "noise variances");
        }
      } else if (type == "prior") {
        log_format::ReadPrior(p, 7, log_format::ReadPose, &data.prior);
      } else if (type == "gyro_bias_prior") {
        p.ExpectCount(6);
        data.bias_prior_mean = p.Vector(1);
        for (int i = 0; i < 3; ++i) {
          data.bias_prior_sigma(i) = p.Positive(4 + i, "gyro bias prior sigma");
        }
      } else {
        log_format::ReadSharedHeaderRecord(p, &data.num_landmarks,
                                           &data.start_time, &next_time);
      }
      continue;
    }
    header.Data(p);
    const int num_inputs = static_cast<int>(data.inputs.size());
    if (type == "gyrovel") {
      const log_format::TimedInput input = log_format::ReadTimedInput(p, &next_time);
      FilterInput u;
      u.dt = input.dt;
      u.u << input.first, input.second;
      data.inputs.push_back(u);
    } else if (type == "position") {
      p.ExpectCount(4);
      const int pose = p.Int(1);
      if (pose > num_inputs) {
        p.Fail("pose " + p.token(1) + " not reached by the gyrovel records (" +
               std::to_string(num_inputs) + " so far)");
      }
      if (!data.positions.empty() && pose < data.positions.back().pose) {
        p.Fail("position records must be in pose order");
      }
      data.positions.push_back({pose, p.Vector(2)});
    } else if (type == "relpos") {
      p.ExpectCount(5);
      log_format::CheckMeasurement(
          p, "pose", "gyrovel", num_inputs,
          data.relatives.empty() ? 0 : data.relatives.back().pose,
          data.num_landmarks);
      data.relatives.push_back({p.Int(1), p.Int(2), p.Vector(3)});
    } else if (type == "landmark") {
      p.ExpectCount(4);
      log_format::CheckNextIndex(p, data.landmarks.size());
      if (p.Int(1) >= data.num_landmarks) {
        p.Fail("landmark " + p.token(1) + " out of range (landmarks " +
               std::to_string(data.num_landmarks) + ")");
      }
      data.landmarks.push_back(p.Vector(2));
    } else if (type == "true_pose") {
      p.ExpectCount(8);
      log_format::CheckNextIndex(p, data.true_poses.size());
      data.true_poses.push_back(log_format::ReadPose(p, 2));
    } else {
      p.ExpectCount(4);
      log_format::CheckNextIndex(p, data.true_gyro_biases.size());
      data.true_gyro_biases.push_back(p.Vector(2));
    }
  }
  const int line_number = reader.line_number();
  if (!header.in_body()) throw InputError(name, line_number, "no data records");
  log_format::CheckSequenceLength(name, line_number, "true_pose",
                                  data.true_poses.size(), "poses", "gyrovel",
                                  data.num_poses());
  log_format::CheckSequenceLength(name, line_number, "true_gyro_bias",
                                  data.true_gyro_biases.size(), "poses",
                                  "gyrovel", data.num_poses());
  if (!data.landmarks.empty() &&
      static_cast<int>(data.landmarks.size()) != data.num_landmarks) {
    throw InputError(name, line_number,
                     "landmark records for " + std::to_string(data.landmarks.size()) +
                         " landmarks, but 'landmarks' says " +
                         std::to_string(data.num_landmarks));
  }
  return data;
}

FilterDataset ReadFilterLog(const std::string& path) {
  return log_format::ReadLogFile(path, [](std::istream& in, const std::string& name) {
    return ReadFilterLog(in, name);
  });
}

void WriteFilterLog(const FilterDataset& data, std::ostream& out) {
  using log_format::WriteDoubles;
  log_format::WriteLogHeader(out, {3, LogModel::kSe3Landmarks});
  out << "noise";
  for (int i = 0; i < 6; ++i) WriteDoubles(out, {data.input_variances(i)});
  log_format::WriteVector(out, data.bias_variances);
  log_format::WriteVector(out, data.measurement_variances);
  out << "\nprior";
  log_format::WritePose(out, data.prior.mean);
  for (int i = 0; i < 6; ++i) WriteDoubles(out, {data.prior.sigma(i)});
  out << "\ngyro_bias_prior";
  log_format::WriteVector(out, data.bias_prior_mean);
  log_format::WriteVector(out, data.bias_prior_sigma);
  out << "\n";
  log_format::WriteSharedHeader(out, data.num_landmarks, data.start_time);
  for (size_t j = 0; j < data.landmarks.size(); ++j) {
    out << "landmark " << j;
    log_format::WriteVector(out, data.landmarks[j]);
    out << "\n";
  }
  size_t next_position = 0, next_relative = 0;
  log_format::WriteStateSequence(
      data.num_poses(), data.start_time,
      [&](int k) {
        if (data.has_truth()) {
          out << "true_pose " << k;
          log_format::WritePose(out, data.true_poses[k]);
          out << "\n";
        }
        if (!data.true_gyro_biases.empty()) {
          out << "true_gyro_bias " << k;
          log_format::WriteVector(out, data.true_gyro_biases[k]);
          out << "\n";
        }
      },
      [&](int k) {
        for (; next_position < data.positions.size() &&
               data.positions[next_position].pose == k;
             ++next_position) {
          out << "position " << k;
          log_format::WriteVector(out, data.positions[next_position].y);
          out << "\n";
        }
        for (; next_relative < data.relatives.size() &&
               data.relatives[next_relative].pose == k;
             ++next_relative) {
          const RelativeLandmarkRecord& m = data.relatives[next_relative];
          out << "relpos " << k << " " << m.landmark;
          log_format::WriteVector(out, m.y);
          out << "\n";
        }
      },
      [&](int k, double t) {
        const FilterInput& u = data.inputs[k];
        log_format::WriteTimedInput(out, "gyrovel", t, u.dt, u.u.head<3>(),
                                    u.u.tail<3>());
        return u.dt;
      });
}

void WriteFilterLog(const FilterDataset& data, const std::string& path) {
  log_format::WriteLogFile(path, [&](std::ostream& out) { WriteFilterLog(data, out); });
}

FilterDataset DatasetFromScenario(const Scenario& s, const Vector6& prior_sigma) {
  FilterDataset data;
  data.input_variances = s.input_variances;
  data.bias_variances = Eigen::Vector3d::Constant(s.bias_variance);
  data.measurement_variances = Eigen::Vector3d::Constant(s.measurement_variance);
  data.prior.mean = s.truth[0];
  data.prior.sigma = prior_sigma;
  data.num_landmarks = static_cast<int>(s.landmarks.size());
  for (const Vector6& u : s.inputs) data.inputs.push_back({s.dt, u});
  for (size_t c = 0; c < s.positions.size(); ++c) {
    const int pose = static_cast<int>((c + 1) * s.correction_stride);
    data.positions.push_back({pose, s.positions[c]});
    for (size_t j = 0; j < s.landmarks.size(); ++j) {
      data.relatives.push_back(
          {pose, static_cast<int>(j), s.landmark_measurements[c][j]});
    }
  }
  data.landmarks = s.landmarks;
  data.true_poses = s.truth;
  if (s.bias_variance > 0) data.true_gyro_biases = s.gyro_biases;
  return data;
}

LogFilter ParseLogFilter(const std::string& name) {
  for (LogFilter f : {LogFilter::kLiekf, LogFilter::kRiekf, LogFilter::kMekfL,
                      LogFilter::kMekfR}) {
    if (name == LogFilterName(f)) return f;
  }
  throw std::invalid_argument("--filter must be liekf | riekf | mekf-l | mekf-r, got '" +
                              name + "'");
}

const char* LogFilterName(LogFilter filter) {
  switch (filter) {
    case LogFilter::kLiekf:
      return "liekf";
    case LogFilter::kRiekf:
      return "riekf";
    case LogFilter::kMekfL:
      return "mekf-l";
    case LogFilter::kMekfR:
      return "mekf-r";
  }
  return "";
}

LogFilterRun RunFilterOnLog(const FilterDataset& data, LogFilter which, bool bias) {
  const bool landmarks = which == LogFilter::kRiekf || which == LogFilter::kMekfR;
  const FilterKind kind = which == LogFilter::kLiekf   ? FilterKind::kLeftInvariant
                          : which == LogFilter::kRiekf ? FilterKind::kRightInvariant
                                                       : FilterKind::kMultiplicative;
  if (bias && !landmarks) {
    throw std::invalid_argument(
        "--bias: the bias filters take landmarks (--filter=riekf or mekf-r)");
  }
  if (landmarks && (data.relatives.empty() || data.landmarks.empty())) {
    throw std::invalid_argument(std::string(LogFilterName(which)) +
                                ": the log has no relpos records or no landmark map");
  }
  if (!landmarks && data.positions.empty()) {
    throw std::invalid_argument(std::string(LogFilterName(which)) +
                                ": the log has no position records");
  }
  Matrix9 p0 = Matrix9::Zero();
  p0.diagonal() << data.prior.sigma.cwiseAbs2(), data.bias_prior_sigma.cwiseAbs2();
  Se3Filter pose_filter(kind, data.prior.mean, p0.topLeftCorner<6, 6>());
  Se3BiasFilter bias_filter(landmarks ? kind : FilterKind::kRightInvariant,
                            BiasedPose{data.prior.mean, data.bias_prior_mean}, p0);
  Vector9 variances;
  variances << data.input_variances, data.bias_variances;
  const Eigen::Matrix3d r = data.measurement_variances.asDiagonal();
  const int dof = bias ? 9 : 6;
  const double low = ChiSquaredQuantile(dof, 0.005), high = ChiSquaredQuantile(dof, 0.995);
  LogFilterRun run;
  std::vector<Eigen::Vector3d> points, measured;
  size_t next_position = 0, next_relative = 0;
  double time = data.start_time, attitude_sum = 0.0, position_sum = 0.0;
  int inside = 0;
  for (int k = 0; k < data.num_poses(); ++k) {
    if (k > 0) {
      const FilterInput& u = data.inputs[k - 1];
      if (bias) {
        bias_filter.Predict(u.u, u.dt, variances);
      } else {
        pose_filter.Predict(u.u, u.dt, data.input_variances);
      }
      time += u.dt;
    }
    bool updated = false;
    if (landmarks) {
      points.clear();
      measured.clear();
      for (; next_relative < data.relatives.size() &&
             data.relatives[next_relative].pose == k;
           ++next_relative) {
        points.push_back(data.landmarks[data.relatives[next_relative].landmark]);
        measured.push_back(data.relatives[next_relative].y);
      }
      if (!points.empty()) {
        const int count = static_cast<int>(points.size());
        if (bias) {
          bias_filter.UpdateLandmarks(points.data(), measured.data(), count, r);
        } else {
          pose_filter.UpdateLandmarks(points.data(), measured.data(), count, r);
        }
        updated = true;
      }
    } else {
      for (; next_position < data.positions.size() &&
             data.positions[next_position].pose == k;
           ++next_position) {
        pose_filter.UpdatePosition(data.positions[next_position].y, r);
        updated = true;
      }
    }
    const SE3d& x = bias ? bias_filter.estimate().pose : pose_filter.estimate();
    const Matrix6 pose_covariance = bias
                                        ? Matrix6(bias_filter.covariance().topLeftCorner<6, 6>())
                                        : pose_filter.covariance();
    const Matrix6 g = ErrorToPoseAxes(kind, x);
    const Vector6 sigma = (g * pose_covariance * g.transpose()).diagonal().cwiseSqrt();
    run.times.push_back(time);
    run.estimates.push_back(x);
    run.sigmas.push_back(sigma);
    if (updated) ++run.updates;
    if (!data.has_truth()) continue;
    const SE3d& truth = data.true_poses[k];
    const double attitude =
        rotation::LogQuaternion(Eigen::Quaterniond(x.quaternion().conjugate() *
                                                   truth.quaternion()))
            .norm();
    const double position = (truth.vector(0) - x.vector(0)).norm();
    double nees = 0.0;
    if (bias) {
      const BiasedPose true_state{truth, data.true_gyro_biases.empty()
                                             ? Eigen::Vector3d::Zero()
                                             : data.true_gyro_biases[k]};
      const Vector9 e = BiasErrorOf(kind, bias_filter.estimate(), true_state);
      nees = e.dot(bias_filter.covariance().llt().solve(e));
    } else {
      const Vector6 e = ErrorOf(kind, x, truth);
      nees = e.dot(pose_filter.covariance().llt().solve(e));
    }
    run.attitude_errors.push_back(attitude);
    run.position_errors.push_back(position);
    run.nees.push_back(nees);
    attitude_sum += attitude * attitude;
    position_sum += position * position;
    if (updated && nees >= low && nees <= high) ++inside;
  }
  if (data.has_truth()) {
    run.attitude_rmse = std::sqrt(attitude_sum / data.num_poses());
    run.position_rmse = std::sqrt(position_sum / data.num_poses());
    run.nees_inside = run.updates > 0 ? static_cast<double>(inside) / run.updates : 0.0;
  }
  return run;
}

void WriteNeesCsv(const LogFilterRun& run, int dof, const std::string& path) {
  if (run.nees.empty()) throw std::invalid_argument("--nees_output: the log has no ground truth");
  const double low = ChiSquaredQuantile(dof, 0.005), high = ChiSquaredQuantile(dof, 0.995);
  AtomicFile file(path);
  file.stream() << "t,nees,lower_99,upper_99\n";
  char line[160];
  for (size_t k = 0; k < run.nees.size(); ++k) {
    std::snprintf(line, sizeof(line), "%.17g,%.17g,%.17g,%.17g\n", run.times[k],
                  run.nees[k], low, high);
    file.stream() << line;
  }
  file.Commit();
}

}  // namespace lieslam::filter
