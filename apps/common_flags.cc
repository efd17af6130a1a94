#include "apps/common_flags.h"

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
DEFINE_string(robust, "none", "robust loss: none | huber | cauchy");
DEFINE_double(robust_width, 1.0, "robust loss width (whitened units)");
DEFINE_uint64(seed, 1, "random seed");
DEFINE_string(data, "", "input data file (log format, docs/LOG_FORMAT.md)");
// One flag for pgo and slam, each with its own strategies and default.
DEFINE_string(init, "",
              "initial guess. pgo: file (default: the file's vertices; "
              "chordal if it has none) | spanning_tree (chain the measurements "
              "outward from the gauge) | chordal (rotations by chordal "
              "relaxation, then translations, both linear least squares) | "
              "compare (solve from each of file, spanning_tree and chordal, "
              "print each final cost, keep the lowest). slam: dead_reckoning "
              "(default: from the prior) | incremental (grow the batch over "
              "--window_length windows, each warm-started from the previous "
              "solution plus dead reckoning) | truth (needs ground truth) | "
              "compare (solve from each truth-free start, keep the lowest "
              "final cost; with ground truth also the cost reached from the "
              "truth)");

namespace lieslam::app {

void RejectGivenFlags(std::initializer_list<const char*> names,
                      const std::string& why) {
  for (const char* name : names) {
    if (!gflags::GetCommandLineFlagInfoOrDie(name).is_default) {
      throw std::invalid_argument(std::string("--") + name + " " + why);
    }
  }
}

}  // namespace lieslam::app
