// Python bindings of the batch SLAM of both models: the data sets (read from
// a log or simulated, written back in the log format), and slam(), which
// takes the options of `lieslam slam` as keyword arguments and returns the
// solve's figures, the estimate as numpy arrays and its accuracy against the
// ground truth. IMU data: the six approaches of thesis Chapter 5
// (lieslam/imu/initialization.h); gyro-velocity data: the SE(3) stereo or
// relative-landmark problem (lieslam/gyro_velocity/initialization.h), with
// the pose marginals the command line prints. IMU data on keyframes
// (keyframes=..., lieslam/imu/keyframes.h): the samples between keyframes
// preintegrated, as `lieslam slam --keyframes`. Solves run without the GIL
// and stop at Ctrl-C with KeyboardInterrupt.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "lieslam/gyro_velocity/gyro_velocity_log.h"
#include "lieslam/gyro_velocity/initialization.h"
#include "lieslam/gyro_velocity/simulator.h"
#include "lieslam/imu/continuous_simulator.h"
#include "lieslam/imu/estimate_csv.h"
#include "lieslam/imu/imu_log.h"
#include "lieslam/imu/initialization.h"
#include "lieslam/imu/keyframes.h"
#include "lieslam/imu/preintegration.h"
#include "lieslam/imu/simulator.h"
#include "lieslam/io/log.h"
#include "lieslam/io/sigma_csv.h"
#include "lieslam/io/tum.h"
#include "lieslam/solver/marginals.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace lieslam::python {
namespace {

IncrementalOptions IncrementalOptionsOf(const std::string& window_length,
                                        int window_lag) {
  if (window_lag < kAllWindows) {
    throw std::invalid_argument("window_lag must be >= -1, got " +
                                std::to_string(window_lag));
  }
  IncrementalOptions options;
  options.window = ParseWindowLength(window_length);
  options.window_lag = window_lag;
  return options;
}

// Refuses the options of the other model (given, i.e. not None), as the
// command line refuses their flags.
void RejectGiven(std::initializer_list<std::pair<const char*, bool>> options,
                 const char* why) {
  for (const auto& [name, given] : options) {
    if (given) throw std::invalid_argument(std::string(name) + " " + why);
  }
}

// What slam() returns for IMU data.
struct ImuSlamResult {
  imu::Solution solution;
  std::vector<StartRun> starts;
  int kept = 0;
  std::vector<double> times;
  bool has_truth = false;
};

// What slam() returns for IMU data on keyframes: the fields DefSolveFigures
// reads (one start, dead reckoning through the preintegrations) and the
// keyframe solve's own.
struct ImuKeyframeSlamResult {
  imu::Solution solution;  // of the keyframe states
  std::vector<StartRun> starts;
  int kept = 0;
  std::vector<double> times;  // of the keyframes
  bool has_truth = false;
  std::vector<int> keyframes;
  PreintegratedError error = PreintegratedError::kLeftInvariant;
  std::string schedule;
  int reintegrated_intervals = 0;
  int solves = 0;
  double preintegration_time = 0.0;
  double build_time = 0.0;
};

// What slam() returns for gyro-velocity data.
struct GyroVelocitySlamResult {
  gyro_velocity::Solution solution;
  std::vector<StartRun> starts;
  int kept = 0;
  std::vector<double> times;  // of the window's poses
  std::vector<Vector6d> sigmas;
  std::optional<Accuracy> accuracy;
  std::optional<Accuracy> dead_reckoning_accuracy;
  // The final cost of the solve from the ground truth, when the data has it.
  std::optional<double> truth_final_cost;
  int num_measurements = 0;
  int num_dropped_measurements = 0;
};

// The time of every state of `data`.
std::vector<double> StateTimes(const imu::Dataset& data) {
  std::vector<double> times = {data.start_time};
  for (const imu::ImuInput& input : data.inputs) {
    times.push_back(times.back() + input.dt);
  }
  return times;
}

ImuSlamResult SolveImu(const imu::Dataset& data, const std::string& source,
                       int approach,
                       const std::string& jacobians, const std::string& solver,
                       const std::string& init, int max_iterations, int threads,
                       const std::string& window_length, int window_lag) {
  imu::InitializationOptions options;
  if (approach < 1 || approach > 6) {
    throw std::invalid_argument("approach must be 1..6, got " +
                                std::to_string(approach));
  }
  options.approach = approach;
  options.mode = ParseJacobianMode(jacobians);
  options.solve = SolveOptionsOf(solver, max_iterations, threads);
  options.solve.record_iterations = true;
  options.incremental = IncrementalOptionsOf(window_length, window_lag);
  const InitStrategy strategy = ParseInitStrategy(init, imu::kImuStarts);
  if (strategy == InitStrategy::kTruth && !data.has_truth()) {
    throw std::invalid_argument("init='truth': the data has no ground truth");
  }
  imu::RejectUnmeasuredLandmarks(data, source);
  ImuSlamResult result = WithoutGil([&] {
    ImuSlamResult solved;
    if (strategy == InitStrategy::kCompare) {
      imu::Comparison comparison = imu::CompareInitializations(data, options);
      solved.starts = comparison.starts.runs;
      solved.kept = comparison.starts.kept;
      solved.solution = std::move(comparison.starts.solution);
    } else {
      solved.starts.resize(1);
      solved.starts[0].strategy = strategy;
      solved.solution = imu::SolveFrom(strategy, data, options, &solved.starts[0]);
    }
    return solved;
  });
  result.has_truth = data.has_truth();
  result.times = StateTimes(data);
  return result;
}

// As `lieslam slam --keyframes`: the start (dead reckoning through the
// preintegrations, incremental windows of keyframes, the forward filter, or
// the truth), then the solve with its re-integration rounds
// (imu::SolveKeyframes).
ImuKeyframeSlamResult SolveImuKeyframes(
    const imu::Dataset& data, const std::string& source, int approach,
    const std::string& jacobians, const std::string& keyframes,
    const std::optional<std::string>& preintegration, const std::string& solver,
    const std::string& init, int max_iterations, int threads,
    const std::string& window_length, int window_lag) {
  if (approach < 1 || approach > 6) {
    throw std::invalid_argument("approach must be 1..6, got " +
                                std::to_string(approach));
  }
  imu::KeyframeOptions options;
  options.approach = approach;
  options.mode = ParseJacobianMode(jacobians);
  options.schedule = imu::ParseKeyframeSchedule(keyframes);
  if (preintegration) options.error = ParsePreintegratedError(*preintegration);
  const SolveOptions solve = SolveOptionsOf(solver, max_iterations, threads);
  options.threads = threads;
  options.start = ParseInitStrategy(init, imu::kImuSingleStarts);
  options.incremental = IncrementalOptionsOf(window_length, window_lag);
  imu::RejectUnmeasuredLandmarks(data, source);
  imu::KeyframeSolution solved =
      WithoutGil([&] { return imu::SolveKeyframes(data, options, solve); });
  ImuKeyframeSlamResult result;
  result.solution = std::move(solved.solution);
  result.starts.resize(1);
  result.starts[0].strategy = options.start;
  result.starts[0].init_time = solved.build_time + solved.init_time;
  result.starts[0].windows = solved.windows;
  result.starts[0].report = result.solution.report;
  result.starts[0].accuracy = result.solution.accuracy;
  result.has_truth = data.has_truth();
  result.keyframes = std::move(solved.keyframes);
  result.times = std::move(solved.times);
  result.error = solved.error;
  result.schedule = imu::KeyframeScheduleName(options.schedule);
  result.reintegrated_intervals = solved.reintegrated_intervals;
  result.solves = solved.solves;
  result.preintegration_time = solved.preintegration_time;
  result.build_time = solved.build_time;
  return result;
}

GyroVelocitySlamResult SolveGyroVelocity(
    const gyro_velocity::Dataset& data, const std::string& landmarks,
    const std::string& measurement, const std::string& perturbation,
    const std::string& error, const std::string& robust, double robust_width,
    const std::optional<std::pair<int, int>>& window, const std::string& solver,
    const std::string& init, int max_iterations, int threads,
    const std::string& window_length, int window_lag, bool marginals) {
  gyro_velocity::InitializationOptions options;
  gyro_velocity::ProblemOptions& problem = options.problem;
  problem.landmarks = Choose<gyro_velocity::LandmarkMode>(
      "landmarks", landmarks,
      {{"known", gyro_velocity::LandmarkMode::kKnown},
       {"estimated", gyro_velocity::LandmarkMode::kEstimated}});
  problem.measurement = Choose<gyro_velocity::MeasurementModel>(
      "measurement", measurement,
      {{"stereo", gyro_velocity::MeasurementModel::kStereo},
       {"relative", gyro_velocity::MeasurementModel::kRelative}});
  problem.perturbation = Choose<Perturbation>(
      "perturbation", perturbation,
      {{"right", Perturbation::kRight}, {"left", Perturbation::kLeft}});
  problem.error = Choose<InvariantError>(
      "error", error,
      {{"right", InvariantError::kRight}, {"left", InvariantError::kLeft}});
  problem.robust = ParseRobustLoss(robust);
  if (!(robust_width > 0)) throw std::invalid_argument("robust_width must be > 0");
  problem.robust_width = robust_width;
  if (window) {
    if (window->first < 0 || window->second < window->first) {
      throw std::invalid_argument("window must be (K1, K2) with 0 <= K1 <= K2");
    }
    problem.window = {window->first, window->second};
  }
  options.solve = SolveOptionsOf(solver, max_iterations, threads);
  options.incremental = IncrementalOptionsOf(window_length, window_lag);
  const InitStrategy strategy =
      ParseInitStrategy(init, gyro_velocity::kGyroVelocityStarts);
  const std::vector<InitStrategy> strategies = gyro_velocity::StartsOf(strategy, data);
  GyroVelocitySlamResult result = WithoutGil([&] {
    // As `lieslam slam`: with ground truth, also the solve from the truth.
    gyro_velocity::Comparison comparison = gyro_velocity::SolveFromStarts(
        strategies, data, options,
        data.has_truth() && strategy != InitStrategy::kTruth);
    GyroVelocitySlamResult solved;
    if (comparison.truth) {
      solved.truth_final_cost = comparison.truth->report.final_cost;
    }
    solved.starts = comparison.starts.runs;
    solved.kept = comparison.starts.kept;
    solved.solution = std::move(comparison.starts.solution);
    gyro_velocity::SlamProblem& solved_problem = *solved.solution.problem;
    if (marginals && !solved.solution.report.failed) {
      try {
        solved.sigmas =
            gyro_velocity::PoseSigmas(solved_problem, problem.perturbation);
      } catch (const SingularInformationError&) {
        solved.sigmas.clear();
      }
    }
    return solved;
  });
  gyro_velocity::SlamProblem& solved_problem = *result.solution.problem;
  const gyro_velocity::Window span = solved_problem.window();
  const std::vector<double> all_times = data.PoseTimes();
  result.times.assign(all_times.begin() + span.first,
                      all_times.begin() + span.last + 1);
  result.num_measurements = solved_problem.num_measurements();
  result.num_dropped_measurements = solved_problem.num_dropped_measurements();
  if (data.has_truth()) {
    result.accuracy = gyro_velocity::EvaluateAgainstTruth(
        data, problem, result.solution.estimate.states, result.sigmas);
    result.dead_reckoning_accuracy = gyro_velocity::EvaluateAgainstTruth(
        data, problem, gyro_velocity::DeadReckon(data, problem).states, {});
  }
  return result;
}

py::object ReadLog(const std::string& path) {
  if (ReadLogHeader(path).model == LogModel::kGyroVelocity) {
    return py::cast(gyro_velocity::ReadGyroVelocityLog(path));
  }
  return py::cast(imu::ReadImuLog(path));
}

// slam(data, ...): data is a log path or a data set; the options of the
// other model must be left at None.
py::object Slam(const py::object& data, const std::optional<int>& approach,
                const std::optional<std::string>& jacobians,
                const std::optional<std::string>& landmarks,
                const std::optional<std::string>& measurement,
                const std::optional<std::string>& perturbation,
                const std::optional<std::string>& error,
                const std::optional<std::string>& robust,
                const std::optional<double>& robust_width,
                const std::optional<std::pair<int, int>>& window, bool marginals,
                const std::string& solver, const std::string& init,
                int max_iterations, int threads, const std::string& window_length,
                int window_lag, const std::optional<std::string>& keyframes,
                const std::optional<std::string>& preintegration) {
  py::object dataset = data;
  std::string source = "the data set";
  if (py::isinstance<py::str>(data)) {
    source = data.cast<std::string>();
    dataset = ReadLog(source);
  }
  if (py::isinstance<imu::Dataset>(dataset)) {
    RejectGiven({{"landmarks", landmarks.has_value()},
                 {"measurement", measurement.has_value()},
                 {"perturbation", perturbation.has_value()},
                 {"error", error.has_value()},
                 {"robust", robust.has_value()},
                 {"robust_width", robust_width.has_value()},
                 {"window", window.has_value()}},
                "is for gyro-velocity data (an IMU approach fixes the "
                "perturbation and the error)");
    if (keyframes) {
      return py::cast(SolveImuKeyframes(
          dataset.cast<const imu::Dataset&>(), source, approach.value_or(1),
          jacobians.value_or("exact"), *keyframes, preintegration, solver,
          init, max_iterations, threads, window_length, window_lag));
    }
    if (preintegration) {
      throw std::invalid_argument(
          "preintegration needs keyframes (the per-sample solve integrates "
          "nothing)");
    }
    return py::cast(SolveImu(dataset.cast<const imu::Dataset&>(), source,
                             approach.value_or(1), jacobians.value_or("exact"),
                             solver, init, max_iterations, threads,
                             window_length, window_lag));
  }
  if (py::isinstance<gyro_velocity::Dataset>(dataset)) {
    RejectGiven({{"approach", approach.has_value()},
                 {"jacobians", jacobians.has_value()}},
                "is for IMU data, not gyro-velocity data");
    RejectGiven({{"keyframes", keyframes.has_value()},
                 {"preintegration", preintegration.has_value()}},
                "is for IMU data: gyro-velocity data is solved at every pose "
                "(there is no IMU to preintegrate between keyframes)");
    return py::cast(SolveGyroVelocity(
        dataset.cast<const gyro_velocity::Dataset&>(),
        landmarks.value_or("known"), measurement.value_or("stereo"),
        perturbation.value_or("right"), error.value_or("right"),
        robust.value_or("none"), robust_width.value_or(1.0), window, solver,
        init, max_iterations, threads, window_length, window_lag, marginals));
  }
  throw py::type_error("slam: data must be a log path, an ImuDataset or a "
                       "GyroVelocityDataset");
}


std::string AccuracyRepr(const Accuracy& a) {
  char text[400];
  std::snprintf(text, sizeof(text),
                "Accuracy(attitude_rmse_deg=%.6g, attitude_max_deg=%.6g, "
                "position_rmse=%.6g, position_max=%.6g, velocity_rmse=%.6g, "
                "gyro_bias_rmse=%.6g, accel_bias_rmse=%.6g, landmark_rmse=%.6g, "
                "within_3_sigma=%.6g)",
                a.attitude_rmse_deg, a.attitude_max_deg, a.position_rmse,
                a.position_max, a.velocity_rmse, a.gyro_bias_rmse,
                a.accel_bias_rmse, a.landmark_rmse, a.within_3_sigma);
  return text;
}

// The figures every solve result shares, from its report and starts.
template <class Result>
void DefSolveFigures(py::class_<Result>& c) {
  c.def_property_readonly(
       "initial_cost",
       [](const Result& r) { return r.solution.report.initial_cost; },
       "0.5 sum r^2 at the start of the kept solve.")
      .def_property_readonly(
          "final_cost",
          [](const Result& r) { return r.solution.report.final_cost; })
      .def_property_readonly(
          "iterations",
          [](const Result& r) { return r.solution.report.iterations; })
      .def_property_readonly(
          "converged",
          [](const Result& r) { return r.solution.report.converged; })
      .def_property_readonly(
          "termination",
          [](const Result& r) { return r.solution.report.termination; },
          "Ceres's termination: CONVERGENCE, NO_CONVERGENCE, ...")
      .def_property_readonly(
          "solve_time",
          [](const Result& r) { return r.solution.report.wall_time; },
          "Seconds, the kept solve.")
      .def_property_readonly(
          "start", [](const Result& r) {
            return std::string(InitStrategyName(r.starts[r.kept].strategy));
          },
          "The start the kept solve came from (with init='compare', the one "
          "of lowest final cost).")
      .def_property_readonly(
          "starts", [](const Result& r) { return r.starts; },
          "Every start solved, in order (one unless init='compare').")
      .def_property_readonly(
          "times", [](const Result& r) { return r.times; },
          "The time of every estimated state (s).")
      .def_property_readonly(
          "landmarks",
          [](const Result& r) {
            return VectorRows<3>(r.solution.estimate.landmarks);
          },
          "Estimated landmarks, M x 3 (empty when they were known).");
}

void BindDatasets(py::module_& m) {
  py::class_<imu::Dataset>(
      m, "ImuDataset",
      "IMU inputs and relative landmark positions, with their noise, the "
      "prior on the first state and, when present, the ground truth.")
      .def_property_readonly("num_states", &imu::Dataset::num_states)
      .def_readonly("num_landmarks", &imu::Dataset::num_landmarks)
      .def_property_readonly("num_measurements",
                             [](const imu::Dataset& d) {
                               return d.measurements.size();
                             })
      .def_property_readonly("has_truth", &imu::Dataset::has_truth)
      .def_property_readonly(
          "true_states",
          [](const imu::Dataset& d) { return StorageRows(d.true_states); },
          "Ground-truth states, N x 16 in ExtendedPoseBias storage (empty "
          "without truth).")
      .def_property_readonly(
          "true_landmarks",
          [](const imu::Dataset& d) { return VectorRows<3>(d.true_landmarks); })
      .def_property_readonly(
          "noise_density",
          [](const imu::Dataset& d) { return d.noise_density; },
          "The IMU noise in datasheet units when the data states it "
          "(simulate_continuous, a log with an imu_noise_density record); "
          "None otherwise (noise_density_of derives it).")
      .def_property_readonly(
          "times", [](const imu::Dataset& d) { return StateTimes(d); },
          "The time of every state (s).")
      .def_property_readonly(
          "inputs",
          [](const imu::Dataset& d) {
            const Eigen::Index n = static_cast<Eigen::Index>(d.inputs.size());
            Eigen::VectorXd dt(n);
            Rows<3> gyro(n, 3), accel(n, 3);
            for (Eigen::Index k = 0; k < n; ++k) {
              dt(k) = d.inputs[k].dt;
              gyro.row(k) = d.inputs[k].gyro.transpose();
              accel.row(k) = d.inputs[k].accel.transpose();
            }
            return py::make_tuple(dt, gyro, accel);
          },
          "The IMU samples as (dt (N-1,), gyro (N-1, 3), accel (N-1, 3)): "
          "sample k drives state k to k + 1 (integrate_many takes them as "
          "they are).")
      .def(
          "write",
          [](const imu::Dataset& d, const std::string& path) {
            imu::WriteImuLog(d, path);
          },
          py::arg("path"), "Writes the data set as a log (docs/LOG_FORMAT.md).")
      .def("__repr__", [](const imu::Dataset& d) {
        return "ImuDataset(states=" + std::to_string(d.num_states()) +
               ", landmarks=" + std::to_string(d.num_landmarks) +
               ", measurements=" + std::to_string(d.measurements.size()) +
               ", truth=" + (d.has_truth() ? "True" : "False") + ")";
      });
  py::class_<gyro_velocity::Dataset>(
      m, "GyroVelocityDataset",
      "Gyro and body-velocity inputs and stereo pixels, with the camera, the "
      "noise, the prior on the first pose, surveyed landmarks and, when "
      "present, the ground-truth poses.")
      .def_property_readonly("num_poses", &gyro_velocity::Dataset::num_poses)
      .def_readonly("num_landmarks", &gyro_velocity::Dataset::num_landmarks)
      .def_property_readonly("num_measurements",
                             [](const gyro_velocity::Dataset& d) {
                               return d.measurements.size();
                             })
      .def_property_readonly("has_truth", &gyro_velocity::Dataset::has_truth)
      .def_readonly("camera", &gyro_velocity::Dataset::camera)
      .def_readonly("pixel_variances", &gyro_velocity::Dataset::pixel_variances)
      .def_property_readonly("times", &gyro_velocity::Dataset::PoseTimes,
                             "The time of every pose (s).")
      .def_property_readonly(
          "true_poses",
          [](const gyro_velocity::Dataset& d) { return StorageRows(d.true_poses); },
          "Ground-truth poses, N x 7 in SE3 storage (empty without truth).")
      .def_property_readonly(
          "known_landmarks",
          [](const gyro_velocity::Dataset& d) {
            return VectorRows<3>(d.known_landmarks);
          })
      .def(
          "write",
          [](const gyro_velocity::Dataset& d, const std::string& path) {
            gyro_velocity::WriteGyroVelocityLog(d, path);
          },
          py::arg("path"), "Writes the data set as a log (docs/LOG_FORMAT.md).")
      .def("__repr__", [](const gyro_velocity::Dataset& d) {
        return "GyroVelocityDataset(poses=" + std::to_string(d.num_poses()) +
               ", landmarks=" + std::to_string(d.num_landmarks) +
               ", measurements=" + std::to_string(d.measurements.size()) +
               ", truth=" + (d.has_truth() ? "True" : "False") + ")";
      });
}

void BindResults(py::module_& m) {
  py::class_<Accuracy>(m, "Accuracy",
                       "Errors against the ground truth: attitude "
                       "|Log(C_hat^T C)| in degrees, the rest in SI units; "
                       "within_3_sigma is NaN without marginals.")
      .def_readonly("attitude_rmse_deg", &Accuracy::attitude_rmse_deg)
      .def_readonly("attitude_max_deg", &Accuracy::attitude_max_deg)
      .def_readonly("position_rmse", &Accuracy::position_rmse)
      .def_readonly("position_max", &Accuracy::position_max)
      .def_readonly("velocity_rmse", &Accuracy::velocity_rmse)
      .def_readonly("gyro_bias_rmse", &Accuracy::gyro_bias_rmse)
      .def_readonly("accel_bias_rmse", &Accuracy::accel_bias_rmse)
      .def_readonly("landmark_rmse", &Accuracy::landmark_rmse)
      .def_readonly("within_3_sigma", &Accuracy::within_3_sigma)
      .def("__repr__", &AccuracyRepr);
  py::class_<StartRun>(m, "Start", "One start of a solve and its outcome.")
      .def_property_readonly(
          "strategy",
          [](const StartRun& s) { return std::string(InitStrategyName(s.strategy)); })
      .def_property_readonly("final_cost",
                             [](const StartRun& s) { return s.report.final_cost; })
      .def_property_readonly("iterations",
                             [](const StartRun& s) { return s.report.iterations; })
      .def_property_readonly("termination",
                             [](const StartRun& s) { return s.report.termination; })
      .def_readonly("init_time", &StartRun::init_time, "Seconds, building the start.")
      .def_property_readonly("solve_time",
                             [](const StartRun& s) { return s.report.wall_time; })
      .def_readonly("windows", &StartRun::windows, "Incremental starts only.")
      .def("__repr__", [](const StartRun& s) {
        return std::string("Start(") + InitStrategyName(s.strategy) +
               ", final_cost=" + std::to_string(s.report.final_cost) + ")";
      });

  py::class_<ImuSlamResult> imu_result(
      m, "ImuSlamResult", "The outcome of slam() on IMU data.");
  DefSolveFigures(imu_result);
  imu_result
      .def_property_readonly(
          "states",
          [](const ImuSlamResult& r) {
            return StorageRows(r.solution.estimate.states);
          },
          "Estimated states, N x 16 in ExtendedPoseBias storage.")
      .def_property_readonly(
          "accuracy",
          [](const ImuSlamResult& r) {
            return r.has_truth ? std::optional<Accuracy>(r.solution.accuracy)
                               : std::nullopt;
          },
          "Against the ground truth; None without it.")
      .def_property_readonly(
          "state_errors",
          [](const ImuSlamResult& r) -> std::optional<Rows<5>> {
            if (!r.has_truth || r.solution.history.empty()) return std::nullopt;
            return VectorRows<5>(r.solution.history.back().state_errors);
          },
          "Per state, N x 5: |Log(C_hat^T C)| (deg), |dv|, |dr|, |db_g|, "
          "|db_a| after the last iteration; None without truth.")
      .def_property_readonly(
          "iteration_costs",
          [](const ImuSlamResult& r) {
            std::vector<double> costs;
            for (const imu::IterationRecord& i : r.solution.history) {
              costs.push_back(i.cost);
            }
            return costs;
          },
          "The cost after every iteration, from iteration 0.")
      .def(
          "write",
          [](const ImuSlamResult& r, const std::string& path) {
            imu::WriteEstimateCsv(r.solution.estimate,
                                  r.solution.report.converged, path);
          },
          py::arg("path"), "Writes the estimate as `lieslam slam --output`.")
      .def("__repr__", [](const ImuSlamResult& r) {
        return "ImuSlamResult(states=" +
               std::to_string(r.solution.estimate.states.size()) +
               ", final_cost=" + std::to_string(r.solution.report.final_cost) +
               ", converged=" + (r.solution.report.converged ? "True" : "False") +
               ")";
      });

  py::class_<ImuKeyframeSlamResult> keyframe_result(
      m, "ImuKeyframeSlamResult",
      "The outcome of slam(..., keyframes=...) on IMU data: the estimate and "
      "times of the keyframe states only.");
  DefSolveFigures(keyframe_result);
  keyframe_result
      .def_property_readonly(
          "states",
          [](const ImuKeyframeSlamResult& r) {
            return StorageRows(r.solution.estimate.states);
          },
          "Estimated keyframe states, K x 16 in ExtendedPoseBias storage.")
      .def_readonly("keyframes", &ImuKeyframeSlamResult::keyframes,
                    "The data set's state index of every keyframe, ascending "
                    "from 0 to the last state.")
      .def_property_readonly(
          "accuracy",
          [](const ImuKeyframeSlamResult& r) {
            return r.has_truth ? std::optional<Accuracy>(r.solution.accuracy)
                               : std::nullopt;
          },
          "Against the ground truth at the keyframes; None without it.")
      .def_property_readonly(
          "preintegration",
          [](const ImuKeyframeSlamResult& r) {
            return std::string(PreintegratedErrorName(r.error));
          },
          "The preintegrated error solved: left | right | forster.")
      .def_readonly("schedule", &ImuKeyframeSlamResult::schedule,
                    "The keyframe schedule, e.g. 'every:10'.")
      .def_readonly("reintegrated_intervals",
                    &ImuKeyframeSlamResult::reintegrated_intervals,
                    "Intervals re-integrated at the estimated biases (over "
                    "every round).")
      .def_readonly("solves", &ImuKeyframeSlamResult::solves,
                    "Ceres solves: 1 + the re-integration rounds.")
      .def_readonly("preintegration_time",
                    &ImuKeyframeSlamResult::preintegration_time,
                    "Seconds preintegrating the samples.")
      .def_readonly("build_time", &ImuKeyframeSlamResult::build_time,
                    "Seconds building the problem, preintegration included.")
      .def(
          "write",
          [](const ImuKeyframeSlamResult& r, const std::string& path) {
            imu::WriteEstimateCsv(r.solution.estimate,
                                  r.solution.report.converged, path);
          },
          py::arg("path"),
          "Writes the estimate as `lieslam slam --keyframes --output`.")
      .def("__repr__", [](const ImuKeyframeSlamResult& r) {
        return "ImuKeyframeSlamResult(keyframes=" +
               std::to_string(r.keyframes.size()) + ", preintegration=" +
               PreintegratedErrorName(r.error) +
               ", final_cost=" + std::to_string(r.solution.report.final_cost) +
               ", converged=" + (r.solution.report.converged ? "True" : "False") +
               ")";
      });

  py::class_<GyroVelocitySlamResult> gv_result(
      m, "GyroVelocitySlamResult", "The outcome of slam() on gyro-velocity data.");
  DefSolveFigures(gv_result);
  gv_result
      .def_property_readonly(
          "states",
          [](const GyroVelocitySlamResult& r) {
            return StorageRows(r.solution.estimate.states);
          },
          "Estimated poses of the window, N x 7 in SE3 storage.")
      .def_property_readonly(
          "sigmas",
          [](const GyroVelocitySlamResult& r) { return VectorRows<6>(r.sigmas); },
          "Marginal sigmas of every pose, N x 6 (attitude about the body "
          "axes, position along the world axes); empty without marginals.")
      .def_readonly("accuracy", &GyroVelocitySlamResult::accuracy,
                    "Against the ground truth (with the 3-sigma share when "
                    "marginals were computed); None without truth.")
      .def_readonly("dead_reckoning_accuracy",
                    &GyroVelocitySlamResult::dead_reckoning_accuracy)
      .def_readonly("truth_final_cost", &GyroVelocitySlamResult::truth_final_cost,
                    "The final cost solved from the ground truth (None "
                    "without truth or with init='truth'): whether the kept "
                    "solve found the same optimum.")
      .def_readonly("num_measurements", &GyroVelocitySlamResult::num_measurements)
      .def_readonly("num_dropped_measurements",
                    &GyroVelocitySlamResult::num_dropped_measurements,
                    "Stereo measurements not triangulable, left out.")
      .def(
          "write_tum",
          [](const GyroVelocitySlamResult& r, const std::string& path) {
            WriteTum(path, r.times, r.solution.estimate.states,
                     ConvergenceStatus(r.solution.report.converged,
                                       r.solution.report.termination));
          },
          py::arg("path"), "Writes the poses as `lieslam slam --output` (TUM).")
      .def(
          "write_sigmas",
          [](const GyroVelocitySlamResult& r, const std::string& path) {
            WritePoseSigmas(path, r.times, r.sigmas);
          },
          py::arg("path"), "Writes the sigmas as `lieslam slam --sigma_output`.")
      .def("__repr__", [](const GyroVelocitySlamResult& r) {
        return "GyroVelocitySlamResult(poses=" +
               std::to_string(r.solution.estimate.states.size()) +
               ", final_cost=" + std::to_string(r.solution.report.final_cost) +
               ", converged=" + (r.solution.report.converged ? "True" : "False") +
               ")";
      });
}

}  // namespace

void BindSlam(py::module_& m) {
  BindDatasets(m);
  BindResults(m);
  m.def("read_log", &ReadLog, py::arg("path"),
        "Reads a log (docs/LOG_FORMAT.md): an ImuDataset or a "
        "GyroVelocityDataset by its model line. Raises lieslam.InputError "
        "naming the file and line of bad input.");
  m.def(
      "simulate",
      [](double duration, double imu_rate, double measurement_rate,
         int num_landmarks, double max_range, double noise_scale,
         double sigma_gyro, double sigma_accel, double sigma_gyro_bias,
         double sigma_accel_bias, double sigma_landmark, double sigma_position,
         std::uint64_t seed) {
        imu::SimulationOptions options;
        options.duration = duration;
        options.imu_rate = imu_rate;
        options.measurement_rate = measurement_rate;
        options.num_landmarks = num_landmarks;
        options.max_range = max_range;
        options.noise_scale = noise_scale;
        options.noise = {sigma_gyro,       sigma_accel,    sigma_gyro_bias,
                         sigma_accel_bias, sigma_landmark, sigma_position};
        options.seed = seed;
        return imu::Simulate(options);
      },
      py::kw_only(), py::arg("duration") = 10.0, py::arg("imu_rate") = 100.0,
      py::arg("measurement_rate") = 10.0, py::arg("num_landmarks") = 10,
      py::arg("max_range") = 0.0, py::arg("noise_scale") = 1.0,
      py::arg("sigma_gyro") = 0.05, py::arg("sigma_accel") = 0.05,
      py::arg("sigma_gyro_bias") = 0.005, py::arg("sigma_accel_bias") = 0.005,
      py::arg("sigma_landmark") = 0.05, py::arg("sigma_position") = 1e-3,
      py::arg("seed") = 1,
      "The IMU + landmark scenario of `lieslam simulate` (the same "
      "options and seed give the same data).");
  m.def(
      "simulate_continuous",
      [](double duration, double imu_rate, double measurement_rate,
         int num_landmarks, double max_range,
         const std::optional<imu::ImuNoiseDensity>& noise_density,
         double sigma_landmark, double noise_scale,
         const Eigen::Vector3d& gravity, double pose_prior_sigma,
         double bias_prior_sigma, int substeps, double time_jitter,
         double drop_probability, std::uint64_t seed) {
        imu::ContinuousSimulationOptions options;
        options.duration = duration;
        options.imu_rate = imu_rate;
        options.measurement_rate = measurement_rate;
        options.num_landmarks = num_landmarks;
        options.max_range = max_range;
        if (noise_density) options.noise_density = *noise_density;
        options.sigma_landmark = sigma_landmark;
        options.noise_scale = noise_scale;
        options.gravity = gravity;
        options.pose_prior_sigma = pose_prior_sigma;
        options.bias_prior_sigma = bias_prior_sigma;
        options.substeps = substeps;
        options.time_jitter = time_jitter;
        options.drop_probability = drop_probability;
        options.seed = seed;
        py::gil_scoped_release release;
        return imu::SimulateContinuous(options);
      },
      py::kw_only(), py::arg("duration") = 10.0, py::arg("imu_rate") = 100.0,
      py::arg("measurement_rate") = 10.0, py::arg("num_landmarks") = 10,
      py::arg("max_range") = 0.0, py::arg("noise_density") = py::none(),
      py::arg("sigma_landmark") = 0.05, py::arg("noise_scale") = 1.0,
      py::arg("gravity") = Eigen::Vector3d(0.0, 0.0, -9.81),
      py::arg("pose_prior_sigma") = 1e-3, py::arg("bias_prior_sigma") = 0.01,
      py::arg("substeps") = 100, py::arg("time_jitter") = 0.0,
      py::arg("drop_probability") = 0.0, py::arg("seed") = 1,
      "The IMU + landmark scenario of `lieslam simulate "
      "--simulator=continuous` (lieslam/imu/continuous_simulator.h): the "
      "truth a continuous trajectory, the samples its interval means with "
      "datasheet noise (noise_density, an ImuNoiseDensity; None: 0.005, "
      "0.005, 0.0005, 0.0005), optional time jitter and dropped samples. "
      "The same options and seed give the same data; ValueError for "
      "inconsistent options.");
  m.def("noise_density_of", &imu::NoiseDensityOf, py::arg("data"),
        "The data set's datasheet noise (ImuDataset.noise_density), or its "
        "per-sample noise at the median sample period as densities: what the "
        "keyframe solve weighs the preintegrations with.");
  m.def(
      "simulate_gyro_velocity",
      [](double duration, double rate, int num_landmarks, double noise_scale,
         std::uint64_t seed) {
        gyro_velocity::SimulationOptions options;
        options.duration = duration;
        options.rate = rate;
        options.num_landmarks = num_landmarks;
        options.noise_scale = noise_scale;
        options.seed = seed;
        return gyro_velocity::Simulate(options);
      },
      py::kw_only(), py::arg("duration") = 10.0, py::arg("rate") = 16.0,
      py::arg("num_landmarks") = 10, py::arg("noise_scale") = 1.0,
      py::arg("seed") = 1,
      "The gyro-velocity + stereo scenario of `lieslam simulate "
      "--model=gyro_velocity` (rate: the mean input rate, Hz).");
  m.def("slam", &Slam, py::arg("data"), py::kw_only(),
        py::arg("approach") = py::none(), py::arg("jacobians") = py::none(),
        py::arg("landmarks") = py::none(), py::arg("measurement") = py::none(),
        py::arg("perturbation") = py::none(), py::arg("error") = py::none(),
        py::arg("robust") = py::none(), py::arg("robust_width") = py::none(),
        py::arg("window") = py::none(), py::arg("marginals") = true,
        py::arg("solver") = "lm", py::arg("init") = "dead_reckoning",
        py::arg("max_iterations") = 100, py::arg("threads") = 1,
        py::arg("window_length") = kDefaultWindowLength,
        py::arg("window_lag") = kAllWindows, py::arg("keyframes") = py::none(),
        py::arg("preintegration") = py::none(),
        "Batch SLAM with the options of `lieslam slam` on a log path or a "
        "data set. IMU data: approach (1..6, default 1) and jacobians "
        "(exact | thesis); gyro-velocity data: landmarks (known | "
        "estimated), measurement (stereo | relative), perturbation, error, "
        "robust, robust_width, window (K1, K2) and marginals. Both: solver "
        "(lm | dogleg | gauss_newton), init (dead_reckoning | incremental | "
        "filter | truth | compare), max_iterations, threads, window_length, "
        "window_lag. IMU data on keyframes: keyframes (every:N | dt:SECONDS "
        "| measurements, as `lieslam slam --keyframes`; init any but "
        "compare) and preintegration (left | right | forster; None: "
        "the approach's error). Returns an ImuSlamResult, an "
        "ImuKeyframeSlamResult (with keyframes) or a GyroVelocitySlamResult; "
        "raises lieslam.InputError for bad data, ValueError for a bad "
        "option, KeyboardInterrupt at Ctrl-C.");
}

}  // namespace lieslam::python
