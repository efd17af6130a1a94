#include "apps/common_flags.h"

#include <sstream>
#include <stdexcept>

DEFINE_string(output, "",
              "output file (written atomically: temporary + rename)");
DEFINE_string(perturbation, "right", "manifold perturbation: left | right");
DEFINE_string(solver, "lm",
              "lm | dogleg | gauss_newton (Levenberg-Marquardt with an "
              "effectively unbounded trust region)");
DEFINE_int32(max_iterations, 100,
             "maximum solver iterations; 0 only evaluates the cost");
DEFINE_int32(threads, 1, "threads");
DEFINE_string(robust, "none",
              "robust loss: none | huber | cauchy; pgo also gnc_tls | gnc_gm "
              "(graduated non-convexity)");
DEFINE_double(robust_width, 1.0, "robust loss width (whitened units)");
DEFINE_uint64(seed, 1, "random seed");
DEFINE_string(data, "", "input data file (log format, docs/LOG_FORMAT.md)");
DEFINE_int32(approach, 1, "approach of thesis Chapter 5, 1..6");
DEFINE_string(jacobians, "exact",
              "exact (docs/THEORY.md 3.2/6.2) | thesis (Tables 5.1/5.2 as printed, "
              "corrected D^R and Approach 6)");
DEFINE_string(window_length, lieslam::kDefaultWindowLength,
              "incremental initialization window: SECONDS with an s suffix "
              "(e.g. 1s) or a number of states (e.g. 100)");
DEFINE_int32(window_lag, lieslam::kAllWindows,
             "incremental initialization: earlier windows each window solve "
             "frees besides the new one (older states keep their solved "
             "values; linear in the run); -1 frees the whole prefix");

DEFINE_int32(repeats, 5, "bench-slam, bench-marginals: number of timed runs (median reported)");

DEFINE_string(out, "", "simulate: output log file; montecarlo, init-basin: output folder "
              "(written atomically)");

DEFINE_string(sweep, "all",
              "montecarlo: gyro | accel | gyro_bias | accel_bias | landmark | "
              "all");
DEFINE_string(levels, "",
              "montecarlo: noise levels START:STEP:END for every sweep; empty "
              "= Table 5.3 (sensors 0.05:0.05:1, biases 0.005:0.005:0.1)");
DEFINE_int32(trials, 25, "montecarlo: trials per noise level");
DEFINE_string(approaches, "1-6", "montecarlo: approaches, e.g. 1-6 or 1,4");

DEFINE_string(error, "",
              "invariant error (lieslam/factors/invariant_error.h) of the "
              "residuals that offer both: left | right. pgo (relative poses, "
              "information transformed to the same cost): left (default) "
              "Log(T_j^-1 T_i Z) | right Log(Z T_j^-1 T_i). slam on "
              "gyro_velocity logs (process): left Log(T_k+1^-1 T_k Exp(dt u)) "
              "| right (default) Log(T_k Exp(dt u) T_k+1^-1)");
// One flag for pgo and slam, each with its own strategies and default.
DEFINE_string(init, "",
              "initial guess. pgo: chordal (default, but --max_iterations=0 "
              "evaluates the file's vertices: rotations by chordal "
              "relaxation, then translations, both linear least squares) | "
              "file (the file's vertices; chordal if it has none) | "
              "spanning_tree (chain the measurements outward from the gauge) | "
              "compare (solve from each of file, spanning_tree and chordal, "
              "print each final cost, keep the lowest). slam: dead_reckoning "
              "(default: from the prior) | incremental (grow the batch over "
              "--window_length windows, each warm-started from the previous "
              "solution plus dead reckoning) | filter (one forward filter pass: "
              "the IMU EKF-SLAM on IMU data, the RIEKF-C over the surveyed "
              "landmarks on gyro_velocity logs) | truth "
              "(needs ground truth) | "
              "compare (solve from each truth-free start, keep the lowest "
              "final cost; with ground truth also the cost reached from the "
              "truth)");

DEFINE_string(landmarks, "known",
              "gyro_velocity logs: known (the log's landmark positions, held "
              "constant) | estimated (triangulated from the first sighting, "
              "then solved for)");
DEFINE_string(measurement, "stereo",
              "gyro_velocity logs: stereo (pixel factor) | relative (the "
              "relative-landmark pseudo-measurement of thesis 4.2.3)");
DEFINE_string(window, "",
              "gyro_velocity logs: K1:K2, solve poses K1..K2 of the log "
              "(inclusive, 0-based); empty: all");

namespace lieslam::app {

void BadFlag(const std::string& name, const std::string& value,
             const std::string& allowed) {
  throw std::invalid_argument("--" + name + "=" + value + ": expected " +
                              allowed);
}

bool FlagGiven(const char* name) {
  return !gflags::GetCommandLineFlagInfoOrDie(name).is_default;
}

void RejectGivenFlags(std::initializer_list<const char*> names,
                      const std::string& why) {
  for (const char* name : names) {
    if (FlagGiven(name)) {
      throw std::invalid_argument(std::string("--") + name + " " + why);
    }
  }
}

Perturbation PerturbationFromFlag() {
  if (FLAGS_perturbation == "left") return Perturbation::kLeft;
  if (FLAGS_perturbation != "right") {
    BadFlag("perturbation", FLAGS_perturbation, "left | right");
  }
  return Perturbation::kRight;
}

InvariantError InvariantErrorFromFlag(InvariantError command_default) {
  if (FLAGS_error.empty()) return command_default;
  if (FLAGS_error == "left") return InvariantError::kLeft;
  if (FLAGS_error != "right") BadFlag("error", FLAGS_error, "left | right");
  return InvariantError::kRight;
}

RobustLoss RobustLossFromFlags() {
  if (!(FLAGS_robust_width > 0)) {
    BadFlag("robust_width", std::to_string(FLAGS_robust_width), "> 0");
  }
  return ParseRobustLoss(FLAGS_robust);
}

SolveOptions SolveOptionsFromFlags() {
  SolveOptions options;
  options.solver = ParseSolverKind(FLAGS_solver);
  if (FLAGS_max_iterations < 0) {
    BadFlag("max_iterations", std::to_string(FLAGS_max_iterations), ">= 0");
  }
  if (FLAGS_threads < 1) {
    BadFlag("threads", std::to_string(FLAGS_threads), ">= 1");
  }
  options.max_iterations = FLAGS_max_iterations;
  options.threads = FLAGS_threads;
  return options;
}

InitStrategy InitStrategyFromFlag(InitStrategy command_default,
                                  std::initializer_list<InitStrategy> allowed) {
  if (FLAGS_init.empty()) return command_default;
  return ParseInitStrategy(FLAGS_init, allowed);
}

IncrementalOptions IncrementalOptionsFromFlags() {
  if (FLAGS_window_lag < kAllWindows) {
    throw std::invalid_argument("--window_lag must be >= -1, got " +
                                std::to_string(FLAGS_window_lag));
  }
  IncrementalOptions options;
  options.window = ParseWindowLength(FLAGS_window_length);
  options.window_lag = FLAGS_window_lag;
  return options;
}

std::vector<std::string> CommaSeparated(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

void ParseShardFlag(const std::string& text, int* index, int* count) {
  const size_t slash = text.find('/');
  try {
    size_t used_index = 0, used_count = 0;
    if (slash == std::string::npos) throw std::invalid_argument("");
    *index = std::stoi(text.substr(0, slash), &used_index);
    *count = std::stoi(text.substr(slash + 1), &used_count);
    if (used_index != slash || used_count != text.size() - slash - 1) {
      throw std::invalid_argument("");
    }
  } catch (const std::exception&) {
    throw std::invalid_argument("--shard must be I/N, got '" + text + "'");
  }
}

}  // namespace lieslam::app
