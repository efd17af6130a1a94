#include "apps/common_flags.h"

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
