// lieslam bench-pgo: the pose-graph benchmarks (include/lieslam/
// pose_graph_benchmark.h): --bench_mode=model (the default configuration's
// performance model next to Ceres's example), strategies (the choice of the
// defaults), factorization (stand-alone CHOLMOD per ordering) and factors
// (analytic vs autodiff, left vs right, 1 vs 2 threads). Flag parsing and
// printing only.
#include <gflags/gflags.h>

#include <cstdio>
#include <sstream>
#include <string>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "lieslam/io/atomic_file.h"
#include "bench/pose_graph_benchmark.h"

DEFINE_string(bench_dir, "data/external/g2o",
              "folder of the g2o files (scripts/get_datasets.sh fills the "
              "default)");
DEFINE_string(bench_datasets,
              "sphere2500,parking-garage,smallGrid3D,intel,MIT,manhattan",
              "comma-separated dataset names (NAME.g2o in --bench_dir)");
DEFINE_int32(bench_runs, 5, "runs per configuration (the median is reported)");
DEFINE_string(bench_mode, "model",
              "model (performance model and Ceres's example) | strategies "
              "(trust region, scaling, initialization, residual, linear "
              "solver) | factorization (stand-alone CHOLMOD per ordering) | "
              "factors (analytic/autodiff, left/right, 1/2 threads)");

namespace lieslam::app {
namespace {

template <class Row>
void WriteCsv(const std::string& header, const std::vector<Row>& rows,
              std::string (*line)(const Row&)) {
  if (FLAGS_output.empty()) return;
  AtomicFile csv(FLAGS_output);
  csv.stream() << header << "\n";
  for (const Row& row : rows) csv.stream() << line(row) << "\n";
  csv.Commit();
}

template <class Row>
void PrintRow(const Row& row, std::string (*line)(const Row&)) {
  std::printf("%s\n", line(row).c_str());
  std::fflush(stdout);
}

int RunBenchPgoCommand(int argc, char** /*argv*/) {
  // --init is shared with pgo and slam (apps/common_flags.cc); chordal is
  // pgo's default.
  const std::string init = FLAGS_init.empty() ? "chordal" : FLAGS_init;
  const bool known_mode =
      FLAGS_bench_mode == "model" || FLAGS_bench_mode == "strategies" ||
      FLAGS_bench_mode == "factorization" || FLAGS_bench_mode == "factors";
  if (argc != 1 || !known_mode || FLAGS_bench_runs < 1 ||
      FLAGS_max_iterations < 1 || FLAGS_threads < 1 ||
      (init != "file" && init != "spanning_tree" && init != "chordal")) {
    std::fprintf(stderr,
                 "usage: lieslam bench-pgo "
                 "[--bench_mode=model|strategies|factorization|factors] "
                 "[--bench_dir=DIR] [--bench_datasets=A,B] "
                 "[--bench_runs=N>=1] [--max_iterations=N>=1] "
                 "[--threads=N>=1] [--init=file|spanning_tree|chordal] "
                 "[--output=CSV]\n");
    return 2;
  }
  PoseGraphBenchmarkOptions options;
  options.runs = FLAGS_bench_runs;
  options.base.solve.max_iterations = FLAGS_max_iterations;
  options.base.solve.threads = FLAGS_threads;
  options.base.initialization = ParseInitStrategy(
      init, {InitStrategy::kFile, InitStrategy::kSpanningTree,
             InitStrategy::kChordal});
  std::stringstream names(FLAGS_bench_datasets);
  std::string name;
  while (std::getline(names, name, ',')) {
    if (!name.empty()) {
      options.paths.push_back(FLAGS_bench_dir + "/" + name + ".g2o");
    }
  }
  if (FLAGS_bench_mode == "model") {
    std::printf("%s\n", ModelTableHeader().c_str());
    const auto rows = RunPoseGraphModel(
        options, [](const PoseGraphModelRow& r) { PrintRow(r, ModelTableLine); });
    WriteCsv(ModelCsvHeader(), rows, ModelCsvLine);
  } else if (FLAGS_bench_mode == "strategies") {
    std::printf("%s\n", StrategyTableHeader().c_str());
    const auto rows = RunPoseGraphStrategies(
        options,
        [](const PoseGraphStrategyRow& r) { PrintRow(r, StrategyTableLine); });
    WriteCsv(StrategyCsvHeader(), rows, StrategyCsvLine);
  } else if (FLAGS_bench_mode == "factorization") {
    for (const std::string& line : FactorizationLines(options)) {
      std::printf("%s\n", line.c_str());
    }
  } else {
    std::printf("%s\n", BenchmarkTableHeader().c_str());
    const auto rows = RunPoseGraphBenchmark(
        options, [](const PoseGraphBenchmarkRow& r) {
          PrintRow(r, BenchmarkTableLine);
        });
    WriteCsv(BenchmarkCsvHeader(), rows, BenchmarkCsvLine);
  }
  return 0;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND_WITH_ERROR_PREFIX(
    kBenchPgo, "bench-pgo",
    "benchmark pose-graph optimization on the bundled "
    "g2o files (performance model, solver strategies, "
    "factorizations, factor kinds)",
    lieslam::app::RunBenchPgoCommand, lieslam::app::ErrorPrefix::kNone);
