#include "apps/imu_scenario.h"

#include <malloc.h>

#include <stdexcept>
#include <string>

#include "apps/common_flags.h"
#include "lieslam/imu/imu_log.h"

// Scenario flags, defined in apps/simulate_command.cc.
DECLARE_double(duration);
DECLARE_double(imu_rate);
DECLARE_double(measurement_rate);
DECLARE_int32(num_landmarks);
DECLARE_double(max_range);
DECLARE_double(noise_scale);
DECLARE_double(sigma_gyro);
DECLARE_double(sigma_accel);
DECLARE_double(sigma_gyro_bias);
DECLARE_double(sigma_accel_bias);
DECLARE_double(sigma_landmark);
DECLARE_double(sigma_position);
DECLARE_string(simulator);
DECLARE_double(gyro_density);
DECLARE_double(accel_density);
DECLARE_double(gyro_random_walk);
DECLARE_double(accel_random_walk);
DECLARE_int32(substeps);
DECLARE_double(time_jitter);
DECLARE_double(drop_probability);

namespace lieslam::app {

imu::InitializationOptions InitializationOptionsFromFlags() {
  imu::InitializationOptions options;
  options.approach = FLAGS_approach;
  options.mode = ParseJacobianMode(FLAGS_jacobians);
  options.solve = SolveOptionsFromFlags();
  options.incremental = IncrementalOptionsFromFlags();
  return options;
}

ImuSimulator SimulatorFromFlag() {
  if (FLAGS_simulator == "thesis") return ImuSimulator::kThesis;
  if (FLAGS_simulator == "continuous") return ImuSimulator::kContinuous;
  BadFlag("simulator", FLAGS_simulator, "thesis | continuous");
}

imu::SimulationOptions ScenarioFromFlags() {
  if (SimulatorFromFlag() == ImuSimulator::kContinuous) {
    throw std::invalid_argument(
        "--simulator=continuous: this command simulates with the thesis "
        "model only (simulate, slam, compare and bench-slam without "
        "--scaling take the continuous simulator)");
  }
  RejectGivenFlags({"gyro_density", "accel_density", "gyro_random_walk",
                    "accel_random_walk", "substeps", "time_jitter",
                    "drop_probability"},
                   "is for --simulator=continuous");
  imu::SimulationOptions options;
  options.duration = FLAGS_duration;
  options.imu_rate = FLAGS_imu_rate;
  options.measurement_rate = FLAGS_measurement_rate;
  options.num_landmarks = FLAGS_num_landmarks;
  options.max_range = FLAGS_max_range;
  options.noise_scale = FLAGS_noise_scale;
  options.noise = {FLAGS_sigma_gyro, FLAGS_sigma_accel, FLAGS_sigma_gyro_bias,
                   FLAGS_sigma_accel_bias, FLAGS_sigma_landmark,
                   FLAGS_sigma_position};
  options.seed = FLAGS_seed;
  return options;
}

imu::ContinuousSimulationOptions ContinuousScenarioFromFlags() {
  RejectGivenFlags({"sigma_gyro", "sigma_accel", "sigma_gyro_bias",
                    "sigma_accel_bias", "sigma_position"},
                   "is for --simulator=thesis (the continuous simulator "
                   "takes --gyro_density, --accel_density, "
                   "--gyro_random_walk and --accel_random_walk)");
  imu::ContinuousSimulationOptions options;
  options.duration = FLAGS_duration;
  options.imu_rate = FLAGS_imu_rate;
  options.measurement_rate = FLAGS_measurement_rate;
  options.num_landmarks = FLAGS_num_landmarks;
  options.max_range = FLAGS_max_range;
  options.noise_scale = FLAGS_noise_scale;
  options.noise_density = {FLAGS_gyro_density, FLAGS_accel_density,
                           FLAGS_gyro_random_walk, FLAGS_accel_random_walk};
  options.sigma_landmark = FLAGS_sigma_landmark;
  options.substeps = FLAGS_substeps;
  options.time_jitter = FLAGS_time_jitter;
  options.drop_probability = FLAGS_drop_probability;
  options.seed = FLAGS_seed;
  return options;
}

imu::Dataset SimulateFromFlags() {
  if (SimulatorFromFlag() == ImuSimulator::kContinuous) {
    return imu::SimulateContinuous(ContinuousScenarioFromFlags());
  }
  return imu::Simulate(ScenarioFromFlags());
}

imu::Dataset LoadOrSimulate() {
  // A bad --simulator is an error with --data too, rather than ignored.
  SimulatorFromFlag();
  if (!FLAGS_data.empty()) return imu::ReadImuLog(FLAGS_data);
  return SimulateFromFlags();
}

void RejectUnusedCommonFlags(bool writes_output) {
  const std::string why =
      "is not used by this command (the approach fixes the perturbation and "
      "the error; no robust loss; only slam writes --output)";
  RejectGivenFlags({"perturbation", "error", "robust", "robust_width"}, why);
  if (!writes_output) RejectGivenFlags({"output"}, why);
}

void KeepSolverBuffersMapped() {
  // glibc serves the multi-megabyte buffers of each sparse factorization
  // with mmap and returns them with munmap; faulting the pages back in every
  // iteration cost about a quarter of a default solve (bench-slam: 0.245 s
  // vs 0.181 s). Serve them from the heap and keep it.
  constexpr int kOneGigabyte = 1 << 30;
  mallopt(M_MMAP_THRESHOLD, kOneGigabyte);
  mallopt(M_TRIM_THRESHOLD, kOneGigabyte);
}

}  // namespace lieslam::app
