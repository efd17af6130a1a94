// Flags shared by several commands, each defined once in common_flags.cc
// (gflags aborts on a second definition), and their parsing into the
// library's options: a command reads a shared flag only through these, so
// that its meaning, its check and its message are the same everywhere.
// Command-specific flags live in the command's own file.
#ifndef LIESLAM_APPS_COMMON_FLAGS_H_
#define LIESLAM_APPS_COMMON_FLAGS_H_

#include <gflags/gflags.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "lieslam/factors/invariant_error.h"
#include "lieslam/lie/manifold.h"
#include "lieslam/solver/incremental_initialization.h"
#include "lieslam/solver/init_strategy.h"
#include "lieslam/solver/robust_loss.h"
#include "lieslam/solver/solve.h"

DECLARE_string(output);
DECLARE_string(out);
DECLARE_string(perturbation);
DECLARE_string(error);
DECLARE_string(solver);
DECLARE_int32(max_iterations);
DECLARE_int32(threads);
DECLARE_string(robust);
DECLARE_double(robust_width);
DECLARE_uint64(seed);
DECLARE_string(data);
DECLARE_string(init);
DECLARE_string(window_length);
DECLARE_int32(window_lag);
DECLARE_int32(approach);
DECLARE_string(jacobians);
DECLARE_int32(repeats);
DECLARE_string(sweep);
DECLARE_string(levels);
DECLARE_int32(trials);
DECLARE_string(approaches);
DECLARE_string(landmarks);
DECLARE_string(measurement);
DECLARE_string(window);

namespace lieslam::app {

// Throws std::invalid_argument("--NAME=VALUE: expected ALLOWED").
[[noreturn]] void BadFlag(const std::string& name, const std::string& value,
                          const std::string& allowed);

// Throws std::invalid_argument("--NAME " + why) for the first of `names`
// given on the command line.
void RejectGivenFlags(std::initializer_list<const char*> names,
                      const std::string& why);

// Whether the flag was given on the command line.
bool FlagGiven(const char* name);

// --perturbation.
Perturbation PerturbationFromFlag();
// --error; `command_default` (the library's default for the command's
// problem) when it is not given.
InvariantError InvariantErrorFromFlag(InvariantError command_default);
// --robust; checks --robust_width > 0.
RobustLoss RobustLossFromFlags();
// --solver, --max_iterations (>= 0) and --threads (>= 1).
SolveOptions SolveOptionsFromFlags();
// --init among `allowed`; `command_default` when it is not given.
InitStrategy InitStrategyFromFlag(InitStrategy command_default,
                                  std::initializer_list<InitStrategy> allowed);
// --window_length and --window_lag (>= -1).
IncrementalOptions IncrementalOptionsFromFlags();

// The non-empty items of a comma-separated list.
std::vector<std::string> CommaSeparated(const std::string& text);

// --shard=I/N of the study commands; throws std::invalid_argument for
// anything else (the range 0 <= I < N is the runner's to check).
void ParseShardFlag(const std::string& text, int* index, int* count);

}  // namespace lieslam::app

#endif  // LIESLAM_APPS_COMMON_FLAGS_H_
