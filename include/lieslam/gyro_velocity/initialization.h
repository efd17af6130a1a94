// Starts of the SE(3) gyro-velocity + stereo batch problem over the poses of
// a window, and the solves from them:
// - dead reckoning (batch_slam.h DeadReckon);
// - incremental initialization (lieslam/solver/incremental_initialization.h):
//   each window starts from the previous window's solution dead-reckoned
//   forward, with the landmarks first seen in it triangulated from their
//   first sighting with positive disparity (estimated landmarks; known ones
//   stay at their surveyed positions), and is solved with the options'
//   measurement model (the relative-landmark one when a stereo point lies
//   behind its camera at the window's start);
// - one forward pass of the RIEKF-C (lieslam/filter/stereo_filter.h: the
//   invariant filter of the camera model, which needs no ground truth) from
//   the gauge, with the landmarks placed as dead reckoning places them
//   (batch_slam.h StartFromPoses) through the filtered poses; the filter's
//   map is the log's surveyed landmarks, so this start needs them even when
//   the batch estimates the landmarks;
// - the ground truth (batch_slam.h TruthStart);
// and the multi-start driver (lieslam/solver/multi_start.h) over them, with
// the truth-started solve for comparison when the log has ground truth.
#ifndef LIESLAM_GYRO_VELOCITY_INITIALIZATION_H_
#define LIESLAM_GYRO_VELOCITY_INITIALIZATION_H_

#include <initializer_list>
#include <optional>
#include <vector>

#include "lieslam/gyro_velocity/batch_slam.h"
#include "lieslam/solver/incremental_initialization.h"
#include "lieslam/solver/init_strategy.h"
#include "lieslam/solver/multi_start.h"

namespace lieslam::gyro_velocity {

// The starts a gyro-velocity problem takes (--init).
constexpr std::initializer_list<InitStrategy> kGyroVelocityStarts = {
    InitStrategy::kDeadReckoning, InitStrategy::kIncremental,
    InitStrategy::kFilter, InitStrategy::kTruth, InitStrategy::kCompare};

// The truth-free strategies, in the order compare runs them (ties keep the
// first).
constexpr InitStrategy kTruthFreeStrategies[] = {InitStrategy::kDeadReckoning,
                                                 InitStrategy::kIncremental,
                                                 InitStrategy::kFilter};

// The starts `strategy` stands for on `data`: kCompare gives the truth-free
// strategies the log supports (the filter start needs surveyed landmarks, so a
// log without them compares dead reckoning and incremental only), any other
// strategy itself.
std::vector<InitStrategy> StartsOf(InitStrategy strategy, const Dataset& data);

struct InitializationOptions {
  ProblemOptions problem;
  // The final solve; the window solves of the incremental strategy use the
  // same solver and threads and at most incremental.window_max_iterations
  // iterations.
  SolveOptions solve;
  IncrementalOptions incremental;
};

// The start for the whole-window solve by incremental initialization;
// stores the number of windows in *windows when not null. Throws
// std::invalid_argument as ResolveWindow, or for a lag below kAllWindows.
Estimate InitializeIncrementally(const Dataset& data,
                                 const InitializationOptions& options,
                                 int* windows);

// A stereo solve needs every measured point in front of its camera at the
// start (lieslam/factors/stereo_camera_factor.h). A start far from the truth
// may not have that; the relative-landmark problem has no such region, so
// its solution, which is close to the stereo one, is then the start. Returns
// `start` unchanged when the measurement model is not stereo or no point is
// behind its camera; otherwise the relative-landmark solution, with one line
// saying so in *note (left alone otherwise).
Estimate StartInFrontOfCameras(const Dataset& data,
                               const InitializationOptions& options,
                               const Estimate& start, std::string* note);

// The start of `strategy` (dead reckoning, incremental and filter moved in
// front of the cameras, truth as it is), with its windows, time and notes in *run
// (run->report is left to the solve). Throws std::invalid_argument for kTruth
// on a log without ground truth and for strategies not in
// kGyroVelocityStarts or kCompare.
Estimate InitialEstimate(InitStrategy strategy, const Dataset& data,
                         const InitializationOptions& options, StartRun* run);

// The start of `strategy` and the whole-window solve from it.
Solution SolveFrom(InitStrategy strategy, const Dataset& data,
                   const InitializationOptions& options, StartRun* run);

struct Comparison {
  // Every start asked for, in order, the kept one and its solution.
  MultiStart<Solution> starts;
  // The solve started from the ground truth, when asked for.
  std::optional<Solution> truth;
};

// Solves from each of `strategies` in order (SolveFromEach) and, with
// `with_truth` (which needs ground truth), from the truth too.
Comparison SolveFromStarts(const std::vector<InitStrategy>& strategies,
                           const Dataset& data,
                           const InitializationOptions& options,
                           bool with_truth);

}  // namespace lieslam::gyro_velocity

#endif  // LIESLAM_GYRO_VELOCITY_INITIALIZATION_H_
