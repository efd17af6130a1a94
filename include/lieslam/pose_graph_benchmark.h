// The pose-graph benchmark behind `lieslam bench-pgo`: every dataset with
// analytic and autodiff factors, left and right perturbation, 1 and 2
// threads; each configuration solved `runs` times from the same start, the
// median of each time reported (costs and iterations are deterministic).
#ifndef LIESLAM_POSE_GRAPH_BENCHMARK_H_
#define LIESLAM_POSE_GRAPH_BENCHMARK_H_

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "lieslam/pose_graph.h"

namespace lieslam {

struct PoseGraphBenchmarkRow {
  std::string dataset;
  bool autodiff = false;
  Perturbation perturbation = Perturbation::kRight;
  int threads = 1;
  int vertices = 0;
  int edges = 0;
  double initial_cost = 0;
  double final_cost = 0;
  int iterations = 0;
  // Medians over the runs.
  double total_seconds = 0;
  double evaluation_seconds = 0;
  double linear_solver_seconds = 0;
};

struct PoseGraphBenchmarkOptions {
  std::vector<std::string> paths;
  int runs = 5;
  // Solver settings shared by every configuration (the factor kind,
  // perturbation and threads are varied).
  PoseGraphOptions base;
};

// Runs the benchmark; calls on_row after each configuration (for progress).
std::vector<PoseGraphBenchmarkRow> RunPoseGraphBenchmark(
    const PoseGraphBenchmarkOptions& options,
    const std::function<void(const PoseGraphBenchmarkRow&)>& on_row);

// Fixed-width table line and CSV line of a row, and their headers.
std::string BenchmarkTableHeader();
std::string BenchmarkTableLine(const PoseGraphBenchmarkRow& row);
std::string BenchmarkCsvHeader();
std::string BenchmarkCsvLine(const PoseGraphBenchmarkRow& row);

}  // namespace lieslam

#endif  // LIESLAM_POSE_GRAPH_BENCHMARK_H_
