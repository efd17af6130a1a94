// Python bindings of recorded IMU data (lieslam/imu/asl_folder.h,
// lieslam/imu/fix_file.h, lieslam/imu/recording.h): read an ASL folder into
// arrays, draw fixes from its ground truth into a fix file, and solve it with
// fixes on keyframes, getting the estimate, its sigmas and the evaluation
// against the ground truth back as arrays. Reader errors raise
// lieslam.InputError with the command line's "FILE:LINE: what" message; bad
// options raise ValueError.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lieslam/imu/asl_folder.h"
#include "lieslam/imu/fix_file.h"
#include "lieslam/imu/initialization.h"
#include "lieslam/imu/recording.h"
#include "lieslam/solver/init_strategy.h"
#include "lieslam/solver/solve.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace lieslam::python {
namespace {

py::array_t<std::int64_t> StampArray(const std::vector<std::int64_t>& stamps) {
  py::array_t<std::int64_t> out(static_cast<py::ssize_t>(stamps.size()));
  for (size_t i = 0; i < stamps.size(); ++i) out.mutable_at(i) = stamps[i];
  return out;
}

py::dict TruthDict(const imu::GroundTruth& truth) {
  std::vector<std::int64_t> stamps;
  Rows<4> attitude(truth.samples.size(), 4);
  Rows<3> position(truth.samples.size(), 3), velocity(truth.samples.size(), 3),
      gyro_bias(truth.samples.size(), 3), accel_bias(truth.samples.size(), 3);
  for (size_t i = 0; i < truth.samples.size(); ++i) {
    const imu::GroundTruthSample& s = truth.samples[i];
    stamps.push_back(s.stamp);
    attitude.row(i) << s.attitude.w(), s.attitude.x(), s.attitude.y(), s.attitude.z();
    position.row(i) = s.position.transpose();
    velocity.row(i) = s.velocity.transpose();
    gyro_bias.row(i) = s.gyro_bias.transpose();
    accel_bias.row(i) = s.accel_bias.transpose();
  }
  py::dict d;
  d["kind"] = imu::GroundTruthKindName(truth.kind);
  d["file"] = truth.file;
  d["t_ns"] = StampArray(stamps);
  d["attitude_wxyz"] = attitude;
  d["position"] = position;
  d["velocity"] = velocity;
  d["gyro_bias"] = gyro_bias;
  d["accel_bias"] = accel_bias;
  return d;
}

py::dict ReadRecording(const std::string& folder) {
  const imu::Recording r = imu::ReadAslFolder(folder);
  std::vector<std::int64_t> stamps;
  Rows<3> gyro(r.samples.size(), 3), accel(r.samples.size(), 3);
  for (size_t i = 0; i < r.samples.size(); ++i) {
    stamps.push_back(r.samples[i].stamp);
    gyro.row(i) = r.samples[i].gyro.transpose();
    accel.row(i) = r.samples[i].accel.transpose();
  }
  py::dict d;
  d["folder"] = r.folder;
  d["t_ns"] = StampArray(stamps);
  d["gyro"] = gyro;
  d["accel"] = accel;
  d["noise"] = r.sensor.noise;
  d["rate_hz"] = r.sensor.rate_hz;
  d["median_period"] = r.median_period;
  d["truth"] = TruthDict(r.truth);
  return d;
}

int DrawFixesToFile(const std::string& folder, const std::string& output,
                    const std::string& kind, double rate_hz, double sigma,
                    double sigma_rotation, std::uint64_t seed,
                    std::optional<std::pair<double, double>> outage,
                    std::optional<Eigen::Vector3d> lever_arm) {
  imu::DrawFixOptions options;
  options.kind = imu::ParseFixKind(kind);
  options.rate_hz = rate_hz;
  options.sigma = sigma;
  options.sigma_rotation = sigma_rotation;
  options.seed = seed;
  if (outage) {
    if (!(outage->second > outage->first)) {
      throw std::invalid_argument("outage: T2 must exceed T1");
    }
    options.outage = outage;
  }
  if (lever_arm) options.lever_arm = *lever_arm;
  const imu::FixFile file = imu::DrawFixFile(folder, options, output);
  return static_cast<int>(file.fixes.size());
}

py::dict EvaluationDict(const imu::RecordedEvaluation& e) {
  py::dict d;
  d["evaluated"] = e.evaluated;
  d["attitude_rmse_deg"] = e.attitude_rmse_deg;
  d["attitude_max_deg"] = e.attitude_max_deg;
  d["velocity_rmse"] = e.velocity_rmse;
  d["velocity_max"] = e.velocity_max;
  d["position_rmse"] = e.position_rmse;
  d["position_max"] = e.position_max;
  d["gyro_bias_rmse"] = e.gyro_bias_rmse;
  d["accel_bias_rmse"] = e.accel_bias_rmse;
  d["within_3_sigma"] = std::vector<double>(e.within_3_sigma, e.within_3_sigma + 5);
  d["nees_pose"] = e.nees_pose;
  d["nees_state"] = e.nees_state;
  d["final_gyro_bias_sigmas"] = e.final_gyro_bias_sigmas;
  d["final_accel_bias_sigmas"] = e.final_accel_bias_sigmas;
  d["t_ns"] = StampArray(e.stamps);
  d["errors"] = VectorRows<15>(e.errors);
  d["sigmas"] = VectorRows<15>(e.sigmas);
  return d;
}

// A number (one factor on all four densities) or four numbers (gyro, accel,
// gyro walk, accel walk), checked as the command line's --imu_noise_scale.
imu::ImuNoiseScale NoiseScaleOf(const py::object& scale) {
  if (py::isinstance<py::float_>(scale) || py::isinstance<py::int_>(scale)) {
    return imu::ParseImuNoiseScale(py::str(scale).cast<std::string>());
  }
  const std::vector<double> factors = scale.cast<std::vector<double>>();
  std::string text;
  for (const double factor : factors) {
    text += (text.empty() ? "" : ",") + py::str(py::float_(factor)).cast<std::string>();
  }
  return imu::ParseImuNoiseScale(text);
}

py::dict SolveRecordingFolder(const std::string& folder,
                              const std::vector<std::string>& fixes,
                              const std::string& keyframes,
                              const std::string& solver, int max_iterations,
                              const py::object& imu_noise_scale,
                              double gravity, const std::string& init,
                              bool baselines, int threads) {
  imu::RecordedSolveOptions options;
  options.solve = SolveOptionsOf(solver, max_iterations, threads);
  options.keyframes.schedule = imu::ParseKeyframeSchedule(keyframes);
  options.keyframes.start = ParseInitStrategy(init, imu::kTruthFreeStrategies);
  options.baselines = baselines;
  imu::RecordingOptions recording_options;
  recording_options.gravity = gravity;
  recording_options.noise_scale = NoiseScaleOf(imu_noise_scale);
  const imu::Recording recording = imu::ReadAslFolder(folder);
  std::vector<imu::FixFile> files;
  for (const std::string& path : fixes) files.push_back(imu::ReadFixFile(path));
  if (files.empty()) throw std::invalid_argument("fixes: at least one fix file");
  imu::Dataset data = imu::DatasetFromRecording(recording, files, recording_options);
  const imu::RecordedSolution result =
      WithoutGil([&] { return imu::SolveRecording(data, recording, options); });
  py::dict d;
  d["t_ns"] = StampArray(result.keyframe_stamps);
  d["states"] = StorageRows(result.smoother.solution.estimate.states);
  d["sigmas"] = VectorRows<15>(result.smoother.sigmas);
  d["converged"] = result.smoother.solution.report.converged;
  d["final_cost"] = result.smoother.solution.report.final_cost;
  d["iterations"] = result.smoother.solution.report.iterations;
  py::dict start;
  start["state"] = StorageRows(std::vector<ExtendedPoseBiasd>{result.start.state});
  start["rest_seconds"] = result.start.rest_seconds;
  start["heading_source"] = result.start.heading_source;
  start["heading_deg"] = result.start.heading_deg;
  start["heading_agreement"] = result.start.heading_agreement;
  d["start"] = start;
  if (result.smoother_evaluation.evaluated > 0) {
    d["smoother"] = EvaluationDict(result.smoother_evaluation);
    if (baselines) {
      d["filter"] = EvaluationDict(result.filter_evaluation);
      d["dead_reckoning"] = EvaluationDict(result.dead_reckoning_evaluation);
    }
  }
  return d;
}

}  // namespace

void BindRecorded(py::module_& m) {
  m.def("read_recording", &ReadRecording, py::arg("folder"),
        "Reads an ASL folder (a sequence folder or its mav0/): IMU samples "
        "(t_ns int64, gyro and accel (n, 3)), the sensor.yaml noise "
        "(ImuNoiseDensity) and the ground truth (t_ns, attitude_wxyz, "
        "position, velocity and the dataset's biases). Raises "
        "lieslam.InputError for a bad file.");
  m.def("draw_fixes", &DrawFixesToFile, py::arg("folder"), py::arg("output"),
        py::kw_only(), py::arg("kind") = "position", py::arg("rate_hz") = 10.0,
        py::arg("sigma") = 0.02, py::arg("sigma_rotation") = 0.01,
        py::arg("seed") = 1, py::arg("outage") = py::none(),
        py::arg("lever_arm") = py::none(),
        "Draws position, pose or relative fixes from the folder's ground "
        "truth into a fix file (synthetic aiding); returns their number.");
  m.def("solve_recording", &SolveRecordingFolder, py::arg("folder"),
        py::arg("fixes"), py::kw_only(), py::arg("keyframes") = "measurements",
        py::arg("solver") = "lm", py::arg("max_iterations") = 100,
        py::arg("imu_noise_scale") = py::float_(1.0), py::arg("gravity") = 9.81,
        py::arg("init") = "dead_reckoning", py::arg("baselines") = true,
        py::arg("threads") = 1,
        "Solves the folder with the fix files on keyframes (as `lieslam slam "
        "--data=DIR --fixes=...`; imu_noise_scale is one factor on the four "
        "noise densities or four, as --imu_noise_scale; init dead_reckoning, "
        "incremental or filter, as --init): keyframe stamps, "
        "states (n, 16), sigmas "
        "(n, 15), the start and, with a ground truth, the evaluations of the "
        "smoother, the forward filter and dead reckoning (RMSE, max, 3-sigma "
        "shares, NEES, errors and sigmas per keyframe).");
}

}  // namespace lieslam::python
