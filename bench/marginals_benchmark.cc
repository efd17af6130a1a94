#include "bench/marginals_benchmark.h"

#include <ceres/covariance.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <utility>

#include "lieslam/gyro_velocity/gyro_velocity_log.h"
#include "lieslam/gyro_velocity/initialization.h"
#include "lieslam/imu/batch_slam.h"
#include "lieslam/imu/simulator.h"
#include "lieslam/io/g2o.h"
#include "lieslam/pgo/pose_graph.h"
#include "lieslam/solver/marginals.h"
#include "lieslam/solver/timing.h"

namespace lieslam {

MarginalsBenchmarkRow BenchmarkMarginals(
    const std::string& name, ceres::Problem& problem,
    const std::vector<const double*>& blocks, double solve_seconds,
    const MarginalsBenchmarkOptions& options) {
  MarginalsBenchmarkRow row;
  row.problem = name;
  row.blocks = static_cast<int>(blocks.size());
  row.solve = solve_seconds;
  std::vector<double*> all;
  problem.GetParameterBlocks(&all);
  for (double* block : all) {
    if (!problem.IsParameterBlockConstant(block)) {
      row.variables += problem.ParameterBlockTangentSize(block);
    }
  }
  std::vector<double> total, jacobian, analyze, factorize, invert, extract;
  std::vector<Eigen::MatrixXd> covariances;
  for (int run = 0; run < options.runs; ++run) {
    MarginalsTiming timing;
    const auto start = std::chrono::steady_clock::now();
    covariances = CovarianceBlocks(problem, blocks, options.threads, &timing);
    total.push_back(SecondsSince(start));
    jacobian.push_back(total.back() - timing.analyze - timing.factorize -
                       timing.invert - timing.extract);
    analyze.push_back(timing.analyze);
    factorize.push_back(timing.factorize);
    invert.push_back(timing.invert);
    extract.push_back(timing.extract);
    row.nonzeros_in_factor = timing.nonzeros_in_factor;
  }
  row.total = Median(total);
  row.jacobian = Median(jacobian);
  row.analyze = Median(analyze);
  row.factorize = Median(factorize);
  row.invert = Median(invert);
  row.extract = Median(extract);
  if (options.reference_runs <= 0) return row;

  std::vector<std::pair<const double*, const double*>> pairs;
  for (const double* block : blocks) pairs.emplace_back(block, block);
  std::vector<double> reference_seconds;
  for (int run = 0; run < options.reference_runs; ++run) {
    ceres::Covariance::Options covariance_options;
    covariance_options.algorithm_type = ceres::SPARSE_QR;
    covariance_options.num_threads = options.threads;
    ceres::Covariance reference(covariance_options);
    const auto start = std::chrono::steady_clock::now();
    if (!reference.Compute(pairs, &problem)) {
      throw std::runtime_error(name + ": ceres::Covariance failed");
    }
    reference_seconds.push_back(SecondsSince(start));
    if (run > 0) continue;
    for (size_t k = 0; k < blocks.size(); ++k) {
      const int size = problem.ParameterBlockTangentSize(
          const_cast<double*>(blocks[k]));
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>
          expected(size, size);
      if (!reference.GetCovarianceBlockInTangentSpace(blocks[k], blocks[k],
                                                      expected.data())) {
        throw std::runtime_error(name + ": ceres::Covariance has no block " +
                                 std::to_string(k));
      }
      const double scale = expected.cwiseAbs().maxCoeff();
      for (int r = 0; r < size; ++r) {
        for (int c = 0; c < size; ++c) {
          const double difference = std::abs(covariances[k](r, c) - expected(r, c));
          if (r == c) {
            // A variance is positive (the system is not singular).
            row.diagonal_difference = std::max(
                row.diagonal_difference, difference / std::abs(expected(r, c)));
          } else {
            row.off_diagonal_difference =
                std::max(row.off_diagonal_difference, difference / scale);
          }
        }
      }
    }
  }
  row.reference = Median(reference_seconds);
  return row;
}

MarginalsBenchmarkRow BenchmarkGyroVelocityLog(
    const std::string& path, bool estimated_landmarks,
    const MarginalsBenchmarkOptions& options) {
  const gyro_velocity::Dataset data = gyro_velocity::ReadGyroVelocityLog(path);
  gyro_velocity::InitializationOptions initialization;
  initialization.problem.landmarks = estimated_landmarks
                                         ? gyro_velocity::LandmarkMode::kEstimated
                                         : gyro_velocity::LandmarkMode::kKnown;
  initialization.solve.threads = options.threads;
  StartRun run;
  const gyro_velocity::Solution solution = gyro_velocity::SolveFrom(
      InitStrategy::kDeadReckoning, data, initialization, &run);
  gyro_velocity::SlamProblem& problem = *solution.problem;
  std::vector<const double*> blocks;
  for (int i = 0; i < problem.num_poses(); ++i) blocks.push_back(problem.pose(i));
  return BenchmarkMarginals(
      path + (estimated_landmarks ? " (estimated landmarks)" : " (known landmarks)"),
      problem.problem(), blocks, solution.report.wall_time, options);
}

MarginalsBenchmarkRow BenchmarkPoseGraphFile(
    const std::string& path, const MarginalsBenchmarkOptions& options) {
  std::vector<std::string> warnings;
  PoseGraphOptions pose_graph_options;
  pose_graph_options.solve.threads = options.threads;
  PoseGraph pose_graph(ReadG2o(path, pose_graph_options.read, &warnings),
                       pose_graph_options);
  const PoseGraphSummary summary = pose_graph.Optimize();
  std::vector<const double*> blocks;
  for (int i = 0; i < static_cast<int>(pose_graph.graph().vertices.size()); ++i) {
    double* block = pose_graph.vertex_block(i);
    if (pose_graph.problem().HasParameterBlock(block) &&
        !pose_graph.problem().IsParameterBlockConstant(block)) {
      blocks.push_back(block);
    }
  }
  return BenchmarkMarginals(path, pose_graph.problem(), blocks,
                            summary.solve.wall_time, options);
}

MarginalsBenchmarkRow BenchmarkImuScenario(
    int states, bool solve, const MarginalsBenchmarkOptions& options) {
  imu::SimulationOptions simulation;
  simulation.duration = (states - 1) / simulation.imu_rate;
  const imu::Dataset data = imu::Simulate(simulation);
  const imu::Estimate start =
      solve ? imu::Initialize(data)
            : imu::Estimate{data.true_states, data.true_landmarks};
  const std::unique_ptr<imu::SlamProblem> problem =
      imu::BuildProblem(1, JacobianMode::kExact, data, start);
  double solve_seconds = 0;
  if (solve) {
    SolveOptions solve_options;
    solve_options.threads = options.threads;
    solve_seconds = imu::Solve(*problem, solve_options, data).report.wall_time;
  }
  std::vector<const double*> blocks;
  for (int k = 0; k < problem->num_states(); ++k) {
    blocks.push_back(problem->state(k));
  }
  return BenchmarkMarginals(
      "imu scenario, " + std::to_string(data.num_states()) + " states" +
          (solve ? "" : " (at the truth)"),
      problem->problem(), blocks, solve_seconds, options);
}

std::string MarginalsTableHeader() {
  char buffer[512];
  std::snprintf(buffer, sizeof(buffer),
                "%-52s %7s %8s %10s %9s %9s %9s %9s %9s %9s %9s %9s %10s %9s "
                "%9s",
                "problem", "blocks", "vars", "nnz(L)", "solve", "total",
                "jacobian", "analyze", "factor", "invert", "extract", "inv/fac",
                "reference", "diag", "offdiag");
  return buffer;
}

std::string MarginalsTableLine(const MarginalsBenchmarkRow& row) {
  char buffer[512];
  std::snprintf(
      buffer, sizeof(buffer),
      "%-52s %7d %8d %10.0f %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f %9.2f "
      "%10.4f %9.1e %9.1e",
      row.problem.substr(std::max<long>(0, static_cast<long>(row.problem.size()) - 52))
          .c_str(),
      row.blocks, row.variables, row.nonzeros_in_factor, row.solve, row.total,
      row.jacobian, row.analyze, row.factorize, row.invert, row.extract,
      row.factorize > 0 ? row.invert / row.factorize : 0.0, row.reference,
      row.diagonal_difference, row.off_diagonal_difference);
  return buffer;
}

}  // namespace lieslam
