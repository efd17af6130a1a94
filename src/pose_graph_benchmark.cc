#include "lieslam/pose_graph_benchmark.h"

#include <algorithm>
#include <cstdio>

#include "lieslam/statistics.h"

namespace lieslam {
namespace {

std::string DatasetName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = name.rfind(".g2o");
  return dot == std::string::npos ? name : name.substr(0, dot);
}

}  // namespace

std::vector<PoseGraphBenchmarkRow> RunPoseGraphBenchmark(
    const PoseGraphBenchmarkOptions& options,
    const std::function<void(const PoseGraphBenchmarkRow&)>& on_row) {
  std::vector<PoseGraphBenchmarkRow> rows;
  for (const std::string& path : options.paths) {
    std::vector<std::string> warnings;
    const G2oGraph graph = ReadG2o(path, options.base.read, &warnings);
    for (const bool autodiff : {false, true}) {
      for (const Perturbation perturbation :
           {Perturbation::kLeft, Perturbation::kRight}) {
        for (const int threads : {1, 2}) {
          PoseGraphOptions run_options = options.base;
          run_options.autodiff = autodiff;
          run_options.perturbation = perturbation;
          run_options.threads = threads;
          PoseGraphBenchmarkRow row;
          row.dataset = DatasetName(path);
          row.autodiff = autodiff;
          row.perturbation = perturbation;
          row.threads = threads;
          std::vector<double> total, evaluation, linear;
          for (int run = 0; run < options.runs; ++run) {
            PoseGraph pose_graph(graph, run_options);
            const PoseGraphSummary s = pose_graph.Optimize();
            row.vertices = s.num_vertices;
            row.edges = s.num_edges;
            row.initial_cost = s.initial_cost;
            row.final_cost = s.final_cost;
            row.iterations = s.iterations;
            total.push_back(s.total_seconds);
            evaluation.push_back(s.evaluation_seconds);
            linear.push_back(s.linear_solver_seconds);
          }
          row.total_seconds = Median(total);
          row.evaluation_seconds = Median(evaluation);
          row.linear_solver_seconds = Median(linear);
          rows.push_back(row);
          on_row(row);
        }
      }
    }
  }
  return rows;
}

std::string BenchmarkTableHeader() {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "%-15s %-8s %-5s %2s %8s %6s %14s %20s %5s %9s %9s %9s",
                "dataset", "factors", "pert", "th", "vertices", "edges",
                "initial_cost", "final_cost", "iter", "total_s", "eval_s",
                "linear_s");
  return buffer;
}

std::string BenchmarkTableLine(const PoseGraphBenchmarkRow& r) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "%-15s %-8s %-5s %2d %8d %6d %14.6e %20.12e %5d %9.4f %9.4f "
                "%9.4f",
                r.dataset.c_str(), r.autodiff ? "autodiff" : "analytic",
                PerturbationName(r.perturbation), r.threads, r.vertices,
                r.edges, r.initial_cost, r.final_cost, r.iterations,
                r.total_seconds, r.evaluation_seconds, r.linear_solver_seconds);
  return buffer;
}

std::string BenchmarkCsvHeader() {
  return "dataset,factors,perturbation,threads,vertices,edges,initial_cost,"
         "final_cost,iterations,total_s,evaluation_s,linear_solver_s";
}

std::string BenchmarkCsvLine(const PoseGraphBenchmarkRow& r) {
  char buffer[512];
  std::snprintf(buffer, sizeof(buffer),
                "%s,%s,%s,%d,%d,%d,%.17g,%.17g,%d,%.6f,%.6f,%.6f",
                r.dataset.c_str(), r.autodiff ? "autodiff" : "analytic",
                PerturbationName(r.perturbation), r.threads, r.vertices,
                r.edges, r.initial_cost, r.final_cost, r.iterations,
                r.total_seconds, r.evaluation_seconds, r.linear_solver_seconds);
  return buffer;
}

}  // namespace lieslam
