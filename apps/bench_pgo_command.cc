// lieslam bench-pgo: the pose-graph benchmark (analytic vs autodiff, left vs
// right, 1 vs 2 threads, median of --bench_runs). Flag parsing and printing
// only; the work is RunPoseGraphBenchmark.
#include <gflags/gflags.h>

#include <cstdio>
#include <exception>
#include <sstream>
#include <string>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "lieslam/io/atomic_file.h"
#include "lieslam/pose_graph_benchmark.h"

DEFINE_string(bench_dir, "../shared/data/g2o", "folder of the datasets");
DEFINE_string(bench_datasets,
              "sphere2500,parking-garage,smallGrid3D,intel,MIT,manhattan",
              "comma-separated dataset names (NAME.g2o in --bench_dir)");
DEFINE_int32(bench_runs, 5, "runs per configuration (the median is reported)");

namespace lieslam::app {
namespace {

int RunBenchPgoCommand(int argc, char** /*argv*/) {
  if (argc != 1 || FLAGS_bench_runs < 1 || FLAGS_max_iterations < 1 ||
      (!FLAGS_init.empty() && FLAGS_init != "file" &&
       FLAGS_init != "spanning_tree" && FLAGS_init != "chordal")) {
    std::fprintf(stderr,
                 "usage: lieslam bench-pgo [--bench_dir=DIR] "
                 "[--bench_datasets=A,B] [--bench_runs=N>=1] "
                 "[--max_iterations=N>=1] [--init=file|spanning_tree|chordal] "
                 "[--output=CSV]\n");
    return 2;
  }
  PoseGraphBenchmarkOptions options;
  options.runs = FLAGS_bench_runs;
  options.base.max_iterations = FLAGS_max_iterations;
  if (FLAGS_init == "spanning_tree") {
    options.base.initialization = Initialization::kSpanningTree;
  } else if (FLAGS_init == "chordal") {
    options.base.initialization = Initialization::kChordal;
  }
  std::stringstream names(FLAGS_bench_datasets);
  std::string name;
  while (std::getline(names, name, ',')) {
    if (!name.empty()) {
      options.paths.push_back(FLAGS_bench_dir + "/" + name + ".g2o");
    }
  }
  try {
    std::printf("%s\n", BenchmarkTableHeader().c_str());
    std::fflush(stdout);
    const std::vector<PoseGraphBenchmarkRow> rows =
        RunPoseGraphBenchmark(options, [](const PoseGraphBenchmarkRow& row) {
          std::printf("%s\n", BenchmarkTableLine(row).c_str());
          std::fflush(stdout);
        });
    if (!FLAGS_output.empty()) {
      AtomicFile csv(FLAGS_output);
      csv.stream() << BenchmarkCsvHeader() << "\n";
      for (const PoseGraphBenchmarkRow& row : rows) {
        csv.stream() << BenchmarkCsvLine(row) << "\n";
      }
      csv.Commit();
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return 1;
  }
  return 0;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kBenchPgo, "bench-pgo",
                         "benchmark pose-graph optimization on the bundled "
                         "g2o files (analytic vs autodiff, left vs right, 1 "
                         "vs 2 threads)",
                         lieslam::app::RunBenchPgoCommand);
