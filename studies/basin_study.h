// The IMU basin study: on the simulated trials of the Monte Carlo
// sweeps (monte_carlo.h: same trial keys and seeds, so a trial here is the
// montecarlo trial of the same key), solve from each truth-free start
// (initialization.h: dead reckoning, incremental, the EKF-SLAM filter) and
// from the truth, and count how often each start
// reaches the truth-started optimum (relative final-cost difference <= 1e-6).
#ifndef LIESLAM_STUDIES_BASIN_STUDY_H_
#define LIESLAM_STUDIES_BASIN_STUDY_H_

#include <string>
#include <vector>

#include "lieslam/imu/initialization.h"
#include "studies/monte_carlo.h"

namespace lieslam::imu {

struct BasinStudyConfig {
  // Scenario, sweeps, trials, approaches, modes, solver, iterations, seed.
  // When `levels` is unset, the top of each sweep's Table 5.3 range: the
  // default levels >= top_fraction times its largest (0.8: sensors 0.8..1,
  // biases 0.08..0.1), with the montecarlo level indices.
  MonteCarloConfig trials;
  double top_fraction = 0.8;
  WindowLength window;
};

// The planned trials, in key order.
std::vector<PlannedTrial> PlanBasinTrials(const BasinStudyConfig& config);

struct BasinSolve {
  PlannedTrial planned;
  int approach = 0;
  JacobianMode mode = JacobianMode::kExact;
  double truth_cost = 0.0;
  // One per kTruthFreeStrategies entry.
  std::vector<double> costs;
  std::vector<double> init_times;  // s
  int kept = 0;                    // index of the lowest cost
};

// Every (trial, mode, approach), in trial key order, modes outer; trials run
// on `threads` threads, the result does not depend on their number.
std::vector<BasinSolve> RunBasinStudy(const BasinStudyConfig& config,
                                      int threads);

// A Markdown table: per sweep, mode and approach, the trials whose start
// reached the truth-started optimum, for each truth-free start and for the
// compare choice, and the median initialization time of each start.
std::string BasinTable(const std::vector<BasinSolve>& solves);

// One CSV row per solve: key, approach, mode, truth cost, and per start its
// cost, relative difference and initialization time.
std::string BasinCsv(const std::vector<BasinSolve>& solves);

}  // namespace lieslam::imu

#endif  // LIESLAM_STUDIES_BASIN_STUDY_H_
