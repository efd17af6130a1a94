#include "lieslam/imu/fix_file.h"

#include <cmath>
#include <fstream>
#include <random>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "lieslam/io/atomic_file.h"
#include "lieslam/io/csv.h"
#include "lieslam/io/input_error.h"

namespace lieslam::imu {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

constexpr const char* kCovarianceColumns[] = {"cov_xx", "cov_xy", "cov_xz",
                                              "cov_yy", "cov_yz", "cov_zz"};
constexpr const char* kLeverColumns[] = {"lever_x", "lever_y", "lever_z"};

SE3d ReadPoseColumns(const CsvTable& table, const CsvTable::Row& row,
                     int first) {
  const Eigen::Vector3d t(table.Double(row, first), table.Double(row, first + 1),
                          table.Double(row, first + 2));
  const Eigen::Quaterniond q(
      table.Double(row, first + 3), table.Double(row, first + 4),
      table.Double(row, first + 5), table.Double(row, first + 6));
  if (std::abs(q.norm() - 1.0) > 1e-6) {
    table.Fail(row.line, "quaternion has norm " + std::to_string(q.norm()) +
                             ", not 1 (to 1e-6)");
  }
  SE3d pose;
  pose.quaternion() = q.normalized();
  pose.vector(0) = t;
  return pose;
}

Matrix6 PoseCovariance(double sigma_rotation, double sigma_position) {
  Vector6 variances;
  variances << Eigen::Vector3d::Constant(sigma_rotation * sigma_rotation),
      Eigen::Vector3d::Constant(sigma_position * sigma_position);
  return variances.asDiagonal();
}

std::string PoseFields(const SE3d& pose) {
  const Eigen::Vector3d t = pose.vector(0);
  const Eigen::Quaterniond& q = pose.quaternion();
  std::string out;
  for (double v : {t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()}) {
    out += "," + CsvDouble(v);
  }
  return out;
}

Vector6 NormalTangent(std::mt19937_64& rng, double sigma_rotation,
                      double sigma_position) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Vector6 n;
  for (int i = 0; i < 6; ++i) {
    n(i) = normal(rng) * (i < 3 ? sigma_rotation : sigma_position);
  }
  return n;
}

SE3d TruthPose(const GroundTruthSample& s) {
  SE3d pose;
  pose.quaternion() = s.attitude;
  pose.vector(0) = s.position;
  return pose;
}

}  // namespace

const char* FixKindName(FixKind kind) {
  switch (kind) {
    case FixKind::kPosition: return "position";
    case FixKind::kPose: return "pose";
    case FixKind::kRelativePose: return "relative";
  }
  return "";
}

FixKind ParseFixKind(const std::string& text) {
  for (FixKind kind : {FixKind::kPosition, FixKind::kPose, FixKind::kRelativePose}) {
    if (text == FixKindName(kind)) return kind;
  }
  throw std::invalid_argument("--kind: expected position, pose or relative, got '" +
                              text + "'");
}

FixFile ReadFixFile(std::istream& in, const std::string& name) {
  const CsvTable table(in, name);
  FixFile file;
  file.name = name;
  const bool relative = table.Find("t0_ns") >= 0;
  const bool pose = !relative && table.Find("qw") >= 0;
  file.kind = relative ? FixKind::kRelativePose
              : pose   ? FixKind::kPose
                       : FixKind::kPosition;
  const int t = table.Require(relative ? "t1_ns" : "t_ns");
  const int t0 = relative ? table.Require("t0_ns") : -1;
  const int x = table.Require("x");
  std::vector<int> columns = {t, x};
  int sigma = -1, sigma_rotation = -1, sigma_position = -1;
  int covariance[6] = {-1, -1, -1, -1, -1, -1};
  int lever[3] = {-1, -1, -1};
  if (t0 >= 0) columns.push_back(t0);
  // The named columns must be consecutive as documented: y, z (and qw..qz)
  // right after x.
  const std::vector<std::string> after_x =
      file.kind == FixKind::kPosition
          ? std::vector<std::string>{"y", "z"}
          : std::vector<std::string>{"y", "z", "qw", "qx", "qy", "qz"};
  for (size_t i = 0; i < after_x.size(); ++i) {
    if (table.Require(after_x[i]) != x + 1 + static_cast<int>(i)) {
      table.Fail(table.header_line(),
                 "column '" + after_x[i] + "' must follow '" +
                     (i == 0 ? std::string("x") : after_x[i - 1]) + "'");
    }
  }
  if (file.kind == FixKind::kPosition) {
    sigma = table.Find("sigma");
    file.full_covariance = sigma < 0;
    if (file.full_covariance) {
      for (int i = 0; i < 6; ++i) covariance[i] = table.Require(kCovarianceColumns[i]);
    }
    file.lever_arm = table.Find("lever_x") >= 0;
    if (file.lever_arm) {
      for (int i = 0; i < 3; ++i) lever[i] = table.Require(kLeverColumns[i]);
    }
  } else {
    sigma_rotation = table.Require("sigma_rotation");
    sigma_position = table.Require("sigma_position");
  }
  table.ExpectFieldCount(table.columns().size());
  std::int64_t previous = 0;
  for (const CsvTable::Row& row : table.rows()) {
    StampedFix fix;
    fix.line = row.line;
    fix.stamp = table.Int64(row, t);
    if (!file.fixes.empty() && fix.stamp <= previous) {
      table.Fail(row.line, "time stamp " + std::to_string(fix.stamp) +
                               (fix.stamp == previous
                                    ? " repeats the previous row's"
                                    : " is before the previous row's"));
    }
    previous = fix.stamp;
    if (file.kind == FixKind::kPosition) {
      fix.position.position = {table.Double(row, x), table.Double(row, x + 1),
                               table.Double(row, x + 2)};
      if (file.full_covariance) {
        Eigen::Matrix3d c;
        c << table.Double(row, covariance[0]), table.Double(row, covariance[1]),
            table.Double(row, covariance[2]), 0.0, table.Double(row, covariance[3]),
            table.Double(row, covariance[4]), 0.0, 0.0,
            table.Double(row, covariance[5]);
        c = c.selfadjointView<Eigen::Upper>();
        if (Eigen::LLT<Eigen::Matrix3d>(c).info() != Eigen::Success) {
          table.Fail(row.line, "covariance is not positive definite");
        }
        fix.position.covariance = c;
      } else {
        const double s = table.Positive(row, sigma);
        fix.position.covariance = Eigen::Matrix3d::Identity() * s * s;
      }
      if (file.lever_arm) {
        fix.position.lever_arm = {table.Double(row, lever[0]),
                                  table.Double(row, lever[1]),
                                  table.Double(row, lever[2])};
      }
    } else {
      const Matrix6 c = PoseCovariance(table.Positive(row, sigma_rotation),
                                       table.Positive(row, sigma_position));
      const SE3d measured = ReadPoseColumns(table, row, x);
      if (file.kind == FixKind::kPose) {
        fix.pose.pose = measured;
        fix.pose.covariance = c;
      } else {
        fix.first_stamp = table.Int64(row, t0);
        if (fix.first_stamp >= fix.stamp) {
          table.Fail(row.line, "t0_ns must be before t1_ns");
        }
        fix.relative.relative = measured;
        fix.relative.covariance = c;
      }
    }
    file.fixes.push_back(fix);
  }
  if (file.fixes.empty()) table.Fail(0, "no fixes");
  return file;
}

FixFile ReadFixFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open");
  return ReadFixFile(in, path);
}

void WriteFixFile(const FixFile& file, const std::string& path) {
  AtomicFile out(path);
  std::ostream& s = out.stream();
  switch (file.kind) {
    case FixKind::kPosition:
      s << "t_ns,x,y,z,"
        << (file.full_covariance ? "cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz"
                                 : "sigma")
        << (file.lever_arm ? ",lever_x,lever_y,lever_z" : "") << "\n";
      break;
    case FixKind::kPose:
      s << "t_ns,x,y,z,qw,qx,qy,qz,sigma_rotation,sigma_position\n";
      break;
    case FixKind::kRelativePose:
      s << "t0_ns,t1_ns,x,y,z,qw,qx,qy,qz,sigma_rotation,sigma_position\n";
      break;
  }
  for (const StampedFix& fix : file.fixes) {
    if (file.kind == FixKind::kPosition) {
      const PositionFix& p = fix.position;
      s << fix.stamp;
      for (int i = 0; i < 3; ++i) s << "," << CsvDouble(p.position(i));
      if (file.full_covariance) {
        for (int i = 0; i < 3; ++i) {
          for (int j = i; j < 3; ++j) s << "," << CsvDouble(p.covariance(i, j));
        }
      } else {
        s << "," << CsvDouble(std::sqrt(p.covariance(0, 0)));
      }
      if (file.lever_arm) {
        for (int i = 0; i < 3; ++i) s << "," << CsvDouble(p.lever_arm(i));
      }
    } else {
      const bool pose = file.kind == FixKind::kPose;
      const Matrix6& c = pose ? fix.pose.covariance : fix.relative.covariance;
      if (!pose) s << fix.first_stamp << ",";
      s << fix.stamp << PoseFields(pose ? fix.pose.pose : fix.relative.relative)
        << "," << CsvDouble(std::sqrt(c(0, 0))) << ","
        << CsvDouble(std::sqrt(c(3, 3)));
    }
    s << "\n";
  }
  out.Commit();
}

FixFile DrawFixes(const GroundTruth& truth, const DrawFixOptions& options) {
  if (truth.samples.size() < 2) {
    throw std::invalid_argument("the ground truth has fewer than two rows");
  }
  const bool needs_attitude = options.kind != FixKind::kPosition ||
                              options.lever_arm.squaredNorm() > 0.0;
  if (needs_attitude && truth.kind == GroundTruthKind::kPosition) {
    throw std::invalid_argument(
        std::string("the ground truth (") + truth.file +
        ") has positions only: no attitude for " +
        (options.kind == FixKind::kPosition ? "a lever arm" : "pose fixes"));
  }
  if (!(options.rate_hz > 0.0) || !std::isfinite(options.rate_hz)) {
    throw std::invalid_argument("--rate must be positive");
  }
  if (!(options.sigma > 0.0) || !(options.sigma_rotation > 0.0)) {
    throw std::invalid_argument("--sigma and --sigma_rotation must be positive");
  }
  const std::int64_t first = truth.samples.front().stamp;
  const double span = 1e-9 * static_cast<double>(truth.samples.back().stamp - first);
  const double truth_period = span / static_cast<double>(truth.samples.size() - 1);
  if (1.0 / options.rate_hz < truth_period * (1.0 - 1e-6)) {
    throw std::invalid_argument(
        "--rate is above the ground truth's own rate (" +
        std::to_string(1.0 / truth_period) + " Hz)");
  }
  FixFile file;
  file.kind = options.kind;
  file.lever_arm = options.kind == FixKind::kPosition &&
                   options.lever_arm.squaredNorm() > 0.0;
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const GroundTruthSample* previous = nullptr;
  double next = 0.0;  // s after the first row
  // A quarter of the truth's period: rows jitter by a few hundred ns about
  // their nominal times, so a row that far before a multiple takes it.
  const double tolerance = 0.25 * truth_period;
  for (const GroundTruthSample& s : truth.samples) {
    const double t = 1e-9 * static_cast<double>(s.stamp - first);
    if (t < next - tolerance) continue;
    next = (std::floor((t + tolerance) * options.rate_hz) + 1.0) / options.rate_hz;
    if (options.outage && t >= options.outage->first && t < options.outage->second) {
      previous = nullptr;
      continue;
    }
    StampedFix fix;
    fix.stamp = s.stamp;
    if (options.kind == FixKind::kPosition) {
      const Eigen::Vector3d noise(normal(rng), normal(rng), normal(rng));
      fix.position.position =
          s.position + s.attitude * options.lever_arm + options.sigma * noise;
      fix.position.covariance =
          Eigen::Matrix3d::Identity() * options.sigma * options.sigma;
      fix.position.lever_arm = options.lever_arm;
    } else if (options.kind == FixKind::kPose) {
      fix.pose.pose = TruthPose(s) * SE3d::Exp(NormalTangent(
                                         rng, options.sigma_rotation, options.sigma));
      fix.pose.covariance = PoseCovariance(options.sigma_rotation, options.sigma);
    } else {
      const bool has_previous = previous != nullptr;
      if (has_previous) {
        fix.first_stamp = previous->stamp;
        fix.relative.relative =
            TruthPose(*previous).Inverse() * TruthPose(s) *
            SE3d::Exp(NormalTangent(rng, options.sigma_rotation, options.sigma));
        fix.relative.covariance =
            PoseCovariance(options.sigma_rotation, options.sigma);
      }
      previous = &s;
      if (!has_previous) continue;
    }
    file.fixes.push_back(fix);
  }
  return file;
}

FixFile DrawFixFile(const std::string& folder, const DrawFixOptions& options,
                    const std::string& output) {
  const Recording recording = ReadAslFolder(folder);
  if (recording.truth.kind == GroundTruthKind::kNone) {
    throw std::invalid_argument(folder + ": no ground truth to draw fixes from");
  }
  FixFile file = DrawFixes(recording.truth, options);
  file.name = output;
  WriteFixFile(file, output);
  return file;
}

}  // namespace lieslam::imu
