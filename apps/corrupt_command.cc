// lieslam corrupt: a g2o pose graph with wrong loop closures added (or
// existing ones replaced) and the list of them, for robustness benchmarks
// (lieslam/pgo/corrupt.h).
#include <gflags/gflags.h>

#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "lieslam/io/g2o.h"
#include "lieslam/pgo/corrupt.h"
#include "lieslam/pgo/pose_graph.h"

DEFINE_double(outliers, 0.1,
              "corrupt: outliers as a fraction of the file's loop closures, in "
              "[0, 1)");
DEFINE_string(truth, "",
              "corrupt: write the outliers' edge indices and ids to this CSV");
DEFINE_string(mode, "add",
              "corrupt: add (new random loop closures) | replace (random "
              "measurements in place of existing loop closures)");

namespace lieslam::app {
namespace {

int RunCorruptCommand(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr,
                 "usage: lieslam corrupt INPUT.g2o --outliers=FRACTION "
                 "--seed=S --output=OUT.g2o --truth=LIST.csv [--mode=add|"
                 "replace]\n");
    return kExitUsage;
  }
  CorruptionOptions options;
  AsUsageErrors([&] {
    options.fraction = FLAGS_outliers;
    options.seed = FLAGS_seed;
    options.mode = ParseCorruptionMode(FLAGS_mode);
    if (FLAGS_output.empty() || FLAGS_truth.empty()) {
      throw std::invalid_argument("--output=OUT.g2o and --truth=LIST.csv are "
                                  "required");
    }
    if (FLAGS_output == FLAGS_truth) {
      throw std::invalid_argument("--output and --truth name the same file");
    }
    CheckOutlierFraction(options.fraction);
  });
  std::vector<std::string> warnings;
  const G2oGraph graph = ReadG2o(argv[1], G2oReadOptions(), &warnings);
  for (const std::string& warning : warnings) {
    std::fprintf(stderr, "%s\n", warning.c_str());
  }
  const Corruption corruption = CorruptLoopClosures(graph, options);
  WriteOutlierList(corruption, options, FLAGS_truth);
  // A file without vertex lines stays without them: the reader's stand-in
  // vertices carry no estimate.
  G2oGraph output = corruption.graph;
  if (!output.has_vertex_lines) output.vertices.clear();
  try {
    WriteG2oFile(output, FLAGS_output, "");
  } catch (const std::exception&) {
    // Both files or neither.
    std::remove(FLAGS_truth.c_str());
    throw;
  }
  std::printf("corrupt: %zu outliers (%s) among %d loop closures of %s -> %s, "
              "list %s\n",
              corruption.outliers.size(), CorruptionModeName(options.mode),
              corruption.loop_closures, argv[1], FLAGS_output.c_str(),
              FLAGS_truth.c_str());
  return kExitSuccess;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND_WITH_ERROR_PREFIX(
    kCorrupt, "corrupt",
    "add wrong loop closures to a g2o pose graph (or "
    "replace some) and list them",
    lieslam::app::RunCorruptCommand, lieslam::app::ErrorPrefix::kUsageOnly);
