// Initial estimates for the IMU batch SLAM: dead reckoning from the prior
// (batch_slam.h Initialize), incremental initialization
// (lieslam/solver/incremental_initialization.h applied to the IMU problem),
// one forward pass of the IMU EKF-SLAM (lieslam/filter/imu_slam_filter.h),
// or the ground truth; and the basin check that solves from each truth-free
// start, keeps the lowest final cost (lieslam/solver/multi_start.h) and,
// when the data has ground truth, compares it with the cost reached from the
// truth.
#ifndef LIESLAM_IMU_INITIALIZATION_H_
#define LIESLAM_IMU_INITIALIZATION_H_

#include <initializer_list>
#include <optional>
#include <vector>

#include "lieslam/imu/batch_slam.h"
#include "lieslam/solver/incremental_initialization.h"
#include "lieslam/solver/init_strategy.h"
#include "lieslam/solver/multi_start.h"

namespace lieslam::imu {

// The starts an IMU problem takes (--init).
constexpr std::initializer_list<InitStrategy> kImuStarts = {
    InitStrategy::kDeadReckoning, InitStrategy::kIncremental,
    InitStrategy::kFilter, InitStrategy::kTruth, InitStrategy::kCompare};

// The starts of one solve: every start but compare, which solves from each.
constexpr std::initializer_list<InitStrategy> kImuSingleStarts = {
    InitStrategy::kDeadReckoning, InitStrategy::kIncremental,
    InitStrategy::kFilter, InitStrategy::kTruth};

// The truth-free strategies, in the order compare runs them (ties keep the
// first); also the starts of a recording, which has no ground truth at every
// sample.
constexpr std::initializer_list<InitStrategy> kTruthFreeStrategies = {
    InitStrategy::kDeadReckoning, InitStrategy::kIncremental,
    InitStrategy::kFilter};

struct InitializationOptions {
  int approach = 1;
  JacobianMode mode = JacobianMode::kExact;
  // The final solve; the window solves of the incremental strategy use the
  // same solver and threads, at most incremental.window_max_iterations
  // iterations and no per-iteration records.
  SolveOptions solve;
  IncrementalOptions incremental;
};

// Incremental initialization of the IMU problem: windows of states solved
// with options.approach and options.mode; the estimate for the whole-problem
// solve. Stores the number of windows in *windows when not null.
Estimate InitializeIncrementallyImu(const Dataset& data,
                                    const InitializationOptions& options,
                                    int* windows);

// The initial estimate of `strategy` (dead reckoning, incremental, filter or
// truth);
// stores the number of windows in *windows (incremental only) when not null.
// Throws std::invalid_argument for kTruth on data without ground truth.
Estimate InitialEstimate(InitStrategy strategy, const Dataset& data,
                         const InitializationOptions& options, int* windows);

// The initial estimate of `strategy` and the whole-problem solve from it,
// with the start's figures in *run. Throws as InitialEstimate.
Solution SolveFrom(InitStrategy strategy, const Dataset& data,
                   const InitializationOptions& options, StartRun* run);

struct Comparison {
  // Every truth-free start in the order of kTruthFreeStrategies, the kept one
  // and its solution.
  MultiStart<Solution> starts;
  // The solve started from the ground truth, when the data has it.
  std::optional<StartRun> truth;
};

Comparison CompareInitializations(const Dataset& data,
                                  const InitializationOptions& options);

}  // namespace lieslam::imu

#endif  // LIESLAM_IMU_INITIALIZATION_H_
