// The IMU scenario shared by simulate, slam, compare and bench-slam: the
// simulation options from the flags of apps/simulate_command.cc, or a log
// given with --data. --simulator picks the simulator: thesis (the truth from
// the estimator's own model, lieslam/imu/simulator.h, noise as per-sample
// --sigma_* flags) or continuous (a continuous trajectory,
// lieslam/imu/continuous_simulator.h, noise as datasheet densities).
#ifndef LIESLAM_APPS_IMU_SCENARIO_H_
#define LIESLAM_APPS_IMU_SCENARIO_H_

#include "lieslam/imu/batch_slam.h"
#include "lieslam/imu/continuous_simulator.h"
#include "lieslam/imu/dataset.h"
#include "lieslam/imu/initialization.h"
#include "lieslam/imu/simulator.h"

namespace lieslam::app {

enum class ImuSimulator { kThesis, kContinuous };
// --simulator; throws std::invalid_argument for another value.
ImuSimulator SimulatorFromFlag();
// The thesis simulator's options. Throws std::invalid_argument when
// --simulator=continuous (the commands that call this directly, the studies
// and bench-slam --scaling, sweep the thesis's per-sample noise) or a flag of
// the continuous simulator was given.
imu::SimulationOptions ScenarioFromFlags();
// The continuous simulator's options. Throws std::invalid_argument when a
// flag of the thesis simulator (--sigma_gyro, ...) was given.
imu::ContinuousSimulationOptions ContinuousScenarioFromFlags();
// The scenario of --simulator, simulated (throws std::invalid_argument for
// bad flag values).
imu::Dataset SimulateFromFlags();
// Reads --data when given (throws InputError), else SimulateFromFlags().
imu::Dataset LoadOrSimulate();
// --approach, --jacobians, the solve flags, --window_length and --window_lag
// as initialization options (throws std::invalid_argument for bad values).
imu::InitializationOptions InitializationOptionsFromFlags();
// Throws std::invalid_argument if a shared flag the IMU solve commands do not
// use was given (--perturbation: the approach fixes it; --error: the
// approach fixes it too; --robust; --output unless the command writes one).
void RejectUnusedCommonFlags(bool writes_output = false);
// Process-wide allocator setting for commands that run many solves.
void KeepSolverBuffersMapped();

}  // namespace lieslam::app

#endif  // LIESLAM_APPS_IMU_SCENARIO_H_
