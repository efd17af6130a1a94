// Logs of the filters' model, `model se3_landmarks` of log version 3
// (docs/LOG_FORMAT.md): SE(3) poses driven by gyro + body velocity (with an
// optional gyro-bias walk), position ("GPS") and relative-landmark
// measurements, the landmark map, and optionally the ground truth; and one
// filter pass over such a log (`lieslam filter`).
#ifndef LIESLAM_FILTER_FILTER_LOG_H_
#define LIESLAM_FILTER_FILTER_LOG_H_

#include <iosfwd>
#include <string>
#include <vector>

#include "lieslam/filter/se3_bias_filter.h"
#include "lieslam/filter/simulator.h"
#include "lieslam/models/prior.h"

namespace lieslam::filter {

struct FilterInput {
  double dt = 0.0;
  Vector6 u = Vector6::Zero();  // [gyro; body velocity] as measured
};
struct PositionRecord {
  int pose = 0;
  Eigen::Vector3d y = Eigen::Vector3d::Zero();
};
struct RelativeLandmarkRecord {
  int pose = 0;
  int landmark = 0;
  Eigen::Vector3d y = Eigen::Vector3d::Zero();
};

struct FilterDataset {
  // Per-sample variances of [w1; w2], of the bias walk (zero: no bias) and
  // of each measurement's axes.
  Vector6 input_variances = Vector6::Ones();
  Eigen::Vector3d bias_variances = Eigen::Vector3d::Zero();
  Eigen::Vector3d measurement_variances = Eigen::Vector3d::Ones();
  // The filters' start: mean and sigmas of pose 0 ([phi rho]) and of the
  // gyro bias.
  Prior<SE3d> prior;
  Eigen::Vector3d bias_prior_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_prior_sigma = Eigen::Vector3d::Constant(0.01);
  int num_landmarks = 0;
  double start_time = 0.0;
  std::vector<FilterInput> inputs;  // inputs[k] drives pose k to k + 1
  std::vector<PositionRecord> positions;           // poses non-decreasing
  std::vector<RelativeLandmarkRecord> relatives;   // poses non-decreasing
  std::vector<Eigen::Vector3d> landmarks;          // the map, empty or m
  std::vector<SE3d> true_poses;                    // empty or one per pose
  std::vector<Eigen::Vector3d> true_gyro_biases;   // empty or one per pose

  int num_poses() const { return static_cast<int>(inputs.size()) + 1; }
  bool has_truth() const { return !true_poses.empty(); }
};

// Throws InputError "NAME:LINE: what" for any defect (docs/LOG_FORMAT.md).
FilterDataset ReadFilterLog(std::istream& in, const std::string& name);
FilterDataset ReadFilterLog(const std::string& path);
void WriteFilterLog(const FilterDataset& data, std::ostream& out);
// Atomic (AtomicFile).
void WriteFilterLog(const FilterDataset& data, const std::string& path);

// A simulated scenario as a log: the prior at the true pose 0 with sigmas
// `prior_sigma`, every position and landmark measurement, the map and the
// truth.
FilterDataset DatasetFromScenario(const Scenario& scenario,
                                  const Vector6& prior_sigma);

// The four filters of Section 4.1 and the two bias filters of 4.3.
enum class LogFilter { kLiekf, kRiekf, kMekfL, kMekfR };
// "liekf" | "riekf" | "mekf-l" | "mekf-r"; std::invalid_argument otherwise.
LogFilter ParseLogFilter(const std::string& name);
const char* LogFilterName(LogFilter filter);

struct LogFilterRun {
  std::vector<double> times;
  std::vector<SE3d> estimates;
  // The pose's sigmas in the pose axes (ErrorToPoseAxes): attitude about
  // the body axes, position along the world axes, as `slam` writes them.
  std::vector<Vector6> sigmas;
  // With ground truth: the thesis's errors and the NEES of the pose (and
  // bias) error, per pose, and the share of correction times whose NEES lies
  // in the two-sided 99% chi-squared band.
  std::vector<double> attitude_errors;
  std::vector<double> position_errors;
  std::vector<double> nees;
  double attitude_rmse = 0.0;
  double position_rmse = 0.0;
  double nees_inside = 0.0;
  int updates = 0;
};

// One pass from the prior; `bias` runs the bias filter (RIEKF on G1 or MEKF
// with bias; landmarks only). Throws std::invalid_argument when the log lacks
// what the filter measures (no position records for the LIEKF/MEKF-L; no
// relpos records or no map for the RIEKF/MEKF-R) or for the LIEKF with bias.
LogFilterRun RunFilterOnLog(const FilterDataset& data, LogFilter filter,
                            bool bias);

// CSV `t,nees,lower_99,upper_99`: the NEES of every pose of a run with truth
// and the two-sided 99% chi-squared band of `dof` degrees of freedom.
// Atomic (AtomicFile); std::invalid_argument for a run without truth.
void WriteNeesCsv(const LogFilterRun& run, int dof, const std::string& path);

}  // namespace lieslam::filter

#endif  // LIESLAM_FILTER_FILTER_LOG_H_
