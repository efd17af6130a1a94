// Where a solve starts: one set of initialization strategies for every
// problem of lieslam (the --init flag). Each problem accepts the strategies
// that make sense for it:
//   pose graphs:          file, spanning_tree, chordal, compare
//   IMU batch SLAM:       dead_reckoning, incremental, filter, truth, compare
//   gyro-velocity logs:   dead_reckoning, incremental, filter, truth, compare
// kCompare solves from each truth-free start the problem has and keeps the
// lowest final cost (lieslam/solver/multi_start.h).
#ifndef LIESLAM_SOLVER_INIT_STRATEGY_H_
#define LIESLAM_SOLVER_INIT_STRATEGY_H_

#include <initializer_list>
#include <string>

namespace lieslam {

enum class InitStrategy {
  kFile,           // the input's own estimate (a g2o file's vertices)
  kSpanningTree,   // measurements chained outward from the gauge
  kChordal,        // the chordal relaxation (lieslam/pgo/chordal_initialization.h)
  kDeadReckoning,  // the process model integrated from the prior
  kIncremental,    // the batch grown window by window
                   // (lieslam/solver/incremental_initialization.h)
  kFilter,         // one forward Kalman filter pass (lieslam/filter/)
  kTruth,          // the ground truth (for studies: which optimum is right)
  kCompare,        // each truth-free start, the lowest final cost kept
};

// "file", "spanning_tree", "chordal", "dead_reckoning", "incremental",
// "filter", "truth", "compare".
const char* InitStrategyName(InitStrategy strategy);

// The strategy named `name` among `allowed`; throws std::invalid_argument
// "--init must be A, B or C, got 'name'" otherwise.
InitStrategy ParseInitStrategy(const std::string& name,
                               std::initializer_list<InitStrategy> allowed);

}  // namespace lieslam

#endif  // LIESLAM_SOLVER_INIT_STRATEGY_H_
