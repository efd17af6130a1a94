#include "bench/pose_graph_benchmark.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "bench/ceres_example_problem.h"
#include "bench/normal_equations_timing.h"
#include "lieslam/solver/blas.h"
#include "lieslam/solver/timing.h"

namespace lieslam {
namespace {

// Solves `graph` once with `options`, timing the construction (which
// includes the initialization).
struct TimedSolve {
  PoseGraphSummary summary;
  double construction_seconds = 0;
  G2oGraph solution;
  ceres::CRSMatrix jacobian;
};

TimedSolve SolveTimed(const G2oGraph& graph, const PoseGraphOptions& options,
                      bool keep_jacobian) {
  TimedSolve solve;
  const auto start = std::chrono::steady_clock::now();
  PoseGraph pose_graph(graph, options);
  solve.construction_seconds = SecondsSince(start);
  solve.summary = pose_graph.Optimize();
  solve.solution = pose_graph.graph();
  if (keep_jacobian) solve.jacobian = pose_graph.Jacobian();
  return solve;
}

// lieslam's cost of `graph`'s vertex estimates under `options`.
double CostAt(const G2oGraph& graph, PoseGraphOptions options) {
  options.initialization = InitStrategy::kFile;
  options.solve.max_iterations = 0;
  return PoseGraph(graph, options).Optimize().solve.final_cost;
}

}  // namespace

std::string DatasetName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = name.rfind(".g2o");
  return dot == std::string::npos ? name : name.substr(0, dot);
}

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
          run_options.solve.threads = threads;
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
            row.initial_cost = s.solve.initial_cost;
            row.final_cost = s.solve.final_cost;
            row.iterations = s.solve.iterations;
            total.push_back(s.solve.wall_time);
            evaluation.push_back(s.solve.evaluation_time);
            linear.push_back(s.solve.linear_solver_time);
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

std::vector<PoseGraphModelRow> RunPoseGraphModel(
    const PoseGraphBenchmarkOptions& options,
    const std::function<void(const PoseGraphModelRow&)>& on_row) {
  SetBlasThreads(options.base.solve.threads);
  std::vector<PoseGraphModelRow> rows;
  const std::string output =
      (std::filesystem::temp_directory_path() /
       ("lieslam_bench_pgo_" + std::to_string(::getpid()) + ".g2o"))
          .string();
  for (const std::string& path : options.paths) {
    PoseGraphModelRow row;
    row.dataset = DatasetName(path);
    std::vector<double> parse, build, init, solve, evaluation, linear, write;
    G2oGraph graph;
    TimedSolve last;
    for (int run = 0; run < options.runs; ++run) {
      std::vector<std::string> warnings;
      auto start = std::chrono::steady_clock::now();
      graph = ReadG2o(path, options.base.read, &warnings);
      parse.push_back(SecondsSince(start));
      last = SolveTimed(graph, options.base, run + 1 == options.runs);
      const PoseGraphSummary& s = last.summary;
      build.push_back(last.construction_seconds - s.init_time);
      init.push_back(s.init_time);
      solve.push_back(s.solve.wall_time);
      evaluation.push_back(s.solve.evaluation_time / s.solve.linear_solves);
      linear.push_back(s.solve.linear_solver_time / s.solve.linear_solves);
      start = std::chrono::steady_clock::now();
      WriteG2oFile(last.solution, output, ConvergenceLine(last.summary));
      write.push_back(SecondsSince(start));
    }
    std::filesystem::remove(output);
    const PoseGraphSummary& s = last.summary;
    row.vertices = s.num_vertices;
    row.edges = s.num_edges;
    row.initialization = InitStrategyName(s.initialization);
    row.iterations = s.solve.iterations;
    row.linear_solves = s.solve.linear_solves;
    row.final_cost = s.solve.final_cost;
    row.parse_seconds = Median(parse);
    row.build_seconds = Median(build);
    row.initialization_seconds = Median(init);
    row.solve_seconds = Median(solve);
    row.evaluation_per_solve = Median(evaluation);
    row.linear_solver_per_solve = Median(linear);
    row.write_seconds = Median(write);
    // The floor factorizes with the ordering family the solve used.
    const NormalEquationsTiming factorization = TimeNormalEquations(
        last.jacobian,
        options.base.settings.metis_ordering ? FillOrdering::kMetis
                                             : FillOrdering::kAmd,
        true, options.runs);
    row.normal_equations_seconds = factorization.normal_equations_seconds;
    row.factorize_seconds = factorization.factorize_seconds;
    row.floor_seconds = row.linear_solves * row.factorize_seconds;
    row.total_seconds = row.parse_seconds + row.build_seconds +
                        row.initialization_seconds + row.solve_seconds +
                        row.write_seconds;
    row.floor_ratio =
        (row.total_seconds - row.parse_seconds - row.write_seconds) /
        row.floor_seconds;
    row.step_ratio =
        (row.evaluation_per_solve + row.linear_solver_per_solve) /
        row.factorize_seconds;

    PoseGraphOptions lie = options.base;
    lie.information = InformationSemantics::kLie;
    row.lie_final_cost = SolveTimed(graph, lie, false).summary.solve.final_cost;
    G2oGraph example_start = graph;
    if (!graph.has_vertex_lines) {
      PoseGraphOptions chain = lie;
      chain.initialization = InitStrategy::kSpanningTree;
      chain.solve.max_iterations = 0;
      example_start = SolveTimed(graph, chain, false).solution;
    }
    const CeresExampleSolve example = SolveLikeCeresExample(example_start);
    row.example_cost = example.final_cost;
    row.example_iterations = example.iterations;
    row.example_solve_seconds = example.solve_seconds;
    row.example_lie_cost = CostAt(example.solution, lie);
    rows.push_back(row);
    on_row(row);
  }
  return rows;
}

std::string ModelTableHeader() {
  char buffer[512];
  std::snprintf(buffer, sizeof(buffer),
                "%-15s %-8s %4s %4s %7s %7s %7s %7s %8s %8s %8s %8s %7s %7s "
                "%7s %6s %6s %20s %20s %4s %7s",
                "dataset", "init", "iter", "fact", "parse_s", "build_s",
                "init_s", "solve_s", "eval/it", "linear/it", "JtJ_s",
                "factor_s", "floor_s", "write_s", "total_s", "ratio", "step",
                "lie_cost", "example_lie_cost", "ex_it", "ex_s");
  return buffer;
}

std::string ModelTableLine(const PoseGraphModelRow& r) {
  char buffer[512];
  std::snprintf(buffer, sizeof(buffer),
                "%-15s %-8s %4d %4d %7.4f %7.4f %7.4f %7.4f %8.5f %8.5f "
                "%8.5f %8.5f %7.4f %7.4f %7.4f %6.2f %6.2f %20.12e %20.12e %4d "
                "%7.4f",
                r.dataset.c_str(), r.initialization.c_str(), r.iterations,
                r.linear_solves, r.parse_seconds, r.build_seconds,
                r.initialization_seconds, r.solve_seconds,
                r.evaluation_per_solve, r.linear_solver_per_solve,
                r.normal_equations_seconds, r.factorize_seconds,
                r.floor_seconds, r.write_seconds, r.total_seconds,
                r.floor_ratio, r.step_ratio, r.lie_final_cost,
                r.example_lie_cost,
                r.example_iterations, r.example_solve_seconds);
  return buffer;
}

std::string ModelCsvHeader() {
  return "dataset,vertices,edges,initialization,iterations,linear_solves,"
         "final_cost,parse_s,build_s,initialization_s,solve_s,"
         "evaluation_per_solve_s,linear_solver_per_solve_s,"
         "normal_equations_s,factorize_s,floor_s,write_s,total_s,"
         "floor_ratio,step_ratio,lie_final_cost,example_cost,example_iterations,example_solve_s,"
         "example_lie_cost";
}

std::string ModelCsvLine(const PoseGraphModelRow& r) {
  char buffer[1024];
  std::snprintf(buffer, sizeof(buffer),
                "%s,%d,%d,%s,%d,%d,%.17g,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,"
                "%.6f,%.6f,%.6f,%.6f,%.4f,%.4f,%.17g,%.17g,%d,%.6f,%.17g",
                r.dataset.c_str(), r.vertices, r.edges,
                r.initialization.c_str(), r.iterations, r.linear_solves,
                r.final_cost, r.parse_seconds, r.build_seconds,
                r.initialization_seconds, r.solve_seconds,
                r.evaluation_per_solve, r.linear_solver_per_solve,
                r.normal_equations_seconds, r.factorize_seconds,
                r.floor_seconds, r.write_seconds, r.total_seconds,
                r.floor_ratio, r.step_ratio, r.lie_final_cost, r.example_cost,
                r.example_iterations, r.example_solve_seconds,
                r.example_lie_cost);
  return buffer;
}

namespace {

struct Strategy {
  const char* name;
  void (*apply)(PoseGraphOptions* options);
  // Iterative linear solvers, tried on the large 3D graphs only (on
  // parking-garage's ill-conditioned system CG runs to its iteration limit
  // at every step).
  bool large_3d_only = false;
};

// sphere2500-sized 3D graphs.
bool IsLarge3d(const G2oGraph& graph) {
  return graph.vertices.size() >= 2000 &&
         graph.vertices[0].type == G2oVertexType::kSE3Quat;
}

// Each strategy changes one thing of the defaults (options.base).
const Strategy kStrategies[] = {
    {"default", [](PoseGraphOptions*) {}},
    {"lm radius 1e4 (Ceres's default)",
     [](PoseGraphOptions* o) { o->settings.initial_trust_region_radius = 1e4; }},
    {"lm radius 1e6",
     [](PoseGraphOptions* o) { o->settings.initial_trust_region_radius = 1e6; }},
    {"lm radius 1e12",
     [](PoseGraphOptions* o) {
       o->settings.initial_trust_region_radius = 1e12;
     }},
    {"gauss_newton",
     [](PoseGraphOptions* o) { o->solve.solver = SolverKind::kGaussNewton; }},
    {"dogleg radius 1e4",
     [](PoseGraphOptions* o) {
       o->solve.solver = SolverKind::kDogleg;
       o->settings.initial_trust_region_radius = 1e4;
     }},
    {"dogleg radius 1e8",
     [](PoseGraphOptions* o) {
       o->solve.solver = SolverKind::kDogleg;
       o->settings.initial_trust_region_radius = 1e8;
     }},
    {"no jacobi scaling",
     [](PoseGraphOptions* o) { o->settings.jacobi_scaling = false; }},
    {"nonmonotonic steps",
     [](PoseGraphOptions* o) { o->settings.nonmonotonic_steps = true; }},
    {"left perturbation",
     [](PoseGraphOptions* o) { o->perturbation = Perturbation::kLeft; }},
    {"right-invariant error",
     [](PoseGraphOptions* o) { o->error = InvariantError::kRight; }},
    {"init file",
     [](PoseGraphOptions* o) { o->initialization = InitStrategy::kFile; }},
    {"init spanning_tree",
     [](PoseGraphOptions* o) {
       o->initialization = InitStrategy::kSpanningTree;
     }},
    {"cholmod postordering",
     [](PoseGraphOptions* o) { o->settings.use_postordering = true; }},
    {"eigen simplicial",
     [](PoseGraphOptions* o) {
       o->settings.sparse_library = ceres::EIGEN_SPARSE;
     }},
    {"cholmod supernodal",
     [](PoseGraphOptions* o) {
       o->settings.sparse_library = ceres::SUITE_SPARSE;
     }},
    {"metis block ordering",
     [](PoseGraphOptions* o) { o->settings.metis_ordering = true; }},
    {"cgnr jacobi",
     [](PoseGraphOptions* o) {
       o->settings.linear_solver = ceres::CGNR;
       o->settings.preconditioner = ceres::JACOBI;
     },
     true},
    {"iterative_schur schur_jacobi",
     [](PoseGraphOptions* o) {
       o->settings.linear_solver = ceres::ITERATIVE_SCHUR;
       o->settings.preconditioner = ceres::SCHUR_JACOBI;
     },
     true},
};

}  // namespace

std::vector<PoseGraphStrategyRow> RunPoseGraphStrategies(
    const PoseGraphBenchmarkOptions& options,
    const std::function<void(const PoseGraphStrategyRow&)>& on_row) {
  SetBlasThreads(options.base.solve.threads);
  std::vector<PoseGraphStrategyRow> rows;
  for (const std::string& path : options.paths) {
    std::vector<std::string> warnings;
    const G2oGraph graph = ReadG2o(path, options.base.read, &warnings);
    std::vector<PoseGraphStrategyRow> dataset_rows;
    double lowest = std::numeric_limits<double>::infinity();
    for (const Strategy& strategy : kStrategies) {
      if (strategy.large_3d_only && !IsLarge3d(graph)) continue;
      PoseGraphOptions run_options = options.base;
      strategy.apply(&run_options);
      PoseGraphStrategyRow row;
      row.dataset = DatasetName(path);
      row.strategy = strategy.name;
      std::vector<double> seconds;
      for (int run = 0; run < options.runs; ++run) {
        const TimedSolve solve = SolveTimed(graph, run_options, false);
        row.initial_cost = solve.summary.solve.initial_cost;
        row.final_cost = solve.summary.solve.final_cost;
        row.iterations = solve.summary.solve.iterations;
        row.linear_solves = solve.summary.solve.linear_solves;
        row.termination = solve.summary.solve.termination;
        seconds.push_back(solve.construction_seconds +
                          solve.summary.solve.wall_time);
      }
      row.solve_seconds = Median(seconds);
      lowest = std::min(lowest, row.final_cost);
      dataset_rows.push_back(row);
    }
    for (PoseGraphStrategyRow& row : dataset_rows) {
      row.relative_to_best = (row.final_cost - lowest) / lowest;
      rows.push_back(row);
      on_row(row);
    }
  }
  return rows;
}

std::string StrategyTableHeader() {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), "%-15s %-30s %13s %22s %9s %4s %4s %-15s %8s",
                "dataset", "strategy", "initial_cost", "final_cost",
                "rel_best", "iter", "fact", "termination", "time_s");
  return buffer;
}

std::string StrategyTableLine(const PoseGraphStrategyRow& r) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "%-15s %-30s %13.6e %22.15e %9.1e %4d %4d %-15s %8.4f",
                r.dataset.c_str(), r.strategy.c_str(), r.initial_cost,
                r.final_cost, r.relative_to_best, r.iterations,
                r.linear_solves, r.termination.c_str(), r.solve_seconds);
  return buffer;
}

std::string StrategyCsvHeader() {
  return "dataset,strategy,initial_cost,final_cost,relative_to_best,"
         "iterations,linear_solves,termination,solve_s";
}

std::string StrategyCsvLine(const PoseGraphStrategyRow& r) {
  char buffer[512];
  std::snprintf(buffer, sizeof(buffer), "%s,%s,%.17g,%.17g,%.3e,%d,%d,%s,%.6f",
                r.dataset.c_str(), r.strategy.c_str(), r.initial_cost,
                r.final_cost, r.relative_to_best, r.iterations,
                r.linear_solves, r.termination.c_str(), r.solve_seconds);
  return buffer;
}

std::vector<std::string> FactorizationLines(
    const PoseGraphBenchmarkOptions& options) {
  SetBlasThreads(options.base.solve.threads);
  std::vector<std::string> lines = {"blas: " + BlasLibrary()};
  char buffer[256];
  for (const std::string& path : options.paths) {
    std::vector<std::string> warnings;
    const G2oGraph graph = ReadG2o(path, options.base.read, &warnings);
    const ceres::CRSMatrix jacobian =
        SolveTimed(graph, options.base, true).jacobian;
    for (const FillOrdering ordering :
         {FillOrdering::kAmd, FillOrdering::kMetis, FillOrdering::kNesdis}) {
      for (const bool supernodal : {true, false}) {
        const NormalEquationsTiming t =
            TimeNormalEquations(jacobian, ordering, supernodal, options.runs);
        std::snprintf(buffer, sizeof(buffer),
                      "%-15s %-7s %-11s nnz(L) %10.0f  flops %10.3e  J^T J "
                      "%.5f s  analyze %.5f s  factorize %.5f s",
                      DatasetName(path).c_str(), FillOrderingName(ordering),
                      t.supernodal ? "supernodal" : "simplicial",
                      t.nonzeros_in_factor, t.flops,
                      t.normal_equations_seconds, t.analyze_seconds,
                      t.factorize_seconds);
        lines.push_back(buffer);
      }
    }
  }
  return lines;
}

}  // namespace lieslam
