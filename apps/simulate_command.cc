// lieslam simulate: writes a simulated IMU + landmark data set (or, with
// --model=gyro_velocity, a gyro-velocity + stereo one) in the log format
// (docs/LOG_FORMAT.md). Its IMU scenario flags, --simulator (thesis or
// continuous) among them, are shared by slam, compare and bench-slam
// (apps/imu_scenario.h).
#include <gflags/gflags.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/imu_scenario.h"
#include "lieslam/filter/filter_log.h"
#include "lieslam/gyro_velocity/gyro_velocity_log.h"
#include "lieslam/gyro_velocity/simulator.h"
#include "lieslam/imu/imu_log.h"

DEFINE_string(model, "imu",
              "simulate: imu (IMU + relative-position landmarks) | "
              "gyro_velocity (gyro + body velocity + stereo camera; uses "
              "--duration, --imu_rate as the input rate (default 16 Hz), "
              "--num_landmarks, --noise_scale, --seed) | se3_landmarks (the "
              "filters' scenario of thesis Section 4.1.5.1: position and "
              "relative landmarks at 10 Hz, 100 Hz inputs; uses --duration "
              "(default 31.4 s), --num_landmarks, --sigma_gyro, "
              "--sigma_landmark for every measurement, --sigma_gyro_bias for "
              "the bias walk (0 unless given), --seed)");
DEFINE_double(duration, 10.0, "scenario length (s)");
DEFINE_double(imu_rate, 100.0, "IMU rate (Hz)");
DEFINE_double(measurement_rate, 10.0, "landmark measurement rate (Hz)");
DEFINE_int32(num_landmarks, 10, "number of landmarks around the path");
DEFINE_double(max_range, 0.0, "landmark sensor range (m); 0 = unlimited");
DEFINE_double(noise_scale, 1.0,
              "scale of every drawn noise (0: noise-free data, nominal weights)");
DEFINE_double(sigma_gyro, 0.05, "gyro noise per sample (rad/s)");
DEFINE_double(sigma_accel, 0.05, "accelerometer noise per sample (m/s^2)");
DEFINE_double(sigma_gyro_bias, 0.005, "gyro bias rate noise (rad/s^2)");
DEFINE_double(sigma_accel_bias, 0.005, "accelerometer bias rate noise (m/s^3)");
DEFINE_double(sigma_landmark, 0.05, "landmark sensor noise (m)");
DEFINE_double(sigma_position, 1e-3,
              "position process noise per step (m), makes Q full rank");
DEFINE_string(simulator, "thesis",
              "IMU scenario: thesis (the truth drawn from the estimator's own "
              "discrete model; noise from --sigma_*) | continuous (the truth "
              "a continuous trajectory, samples its interval means; noise "
              "from --gyro_density, --accel_density, --gyro_random_walk, "
              "--accel_random_walk; also --substeps, --time_jitter, "
              "--drop_probability)");
DEFINE_double(gyro_density, 0.005,
              "--simulator=continuous: gyro noise density (rad/s/sqrt(Hz))");
DEFINE_double(accel_density, 0.005,
              "--simulator=continuous: accelerometer noise density "
              "(m/s^2/sqrt(Hz))");
DEFINE_double(gyro_random_walk, 0.0005,
              "--simulator=continuous: gyro bias random walk "
              "(rad/s^2/sqrt(Hz))");
DEFINE_double(accel_random_walk, 0.0005,
              "--simulator=continuous: accelerometer bias random walk "
              "(m/s^3/sqrt(Hz))");
DEFINE_int32(substeps, 100,
             "--simulator=continuous: integration sub-steps of the truth per "
             "IMU sample");
DEFINE_double(time_jitter, 0.0,
              "--simulator=continuous: fraction of the IMU period by which "
              "sample intervals vary, in [0, 0.5)");
DEFINE_double(drop_probability, 0.0,
              "--simulator=continuous: probability that an IMU sample (not "
              "the first or last) is dropped, in [0, 1)");

namespace lieslam::app {

namespace {

int RunSimulateCommand(int /*argc*/, char** /*argv*/) {
  if (FLAGS_out.empty()) throw UsageError("--out FILE is required");
  if (FLAGS_model != "imu" && FlagGiven("simulator")) {
    throw std::invalid_argument("--simulator is for --model=imu");
  }
  if (FLAGS_model == "gyro_velocity") {
    gyro_velocity::SimulationOptions options;
    options.duration = FLAGS_duration;
    if (!gflags::GetCommandLineFlagInfoOrDie("imu_rate").is_default) {
      options.rate = FLAGS_imu_rate;
    }
    options.num_landmarks = FLAGS_num_landmarks;
    options.noise_scale = FLAGS_noise_scale;
    options.seed = FLAGS_seed;
    const gyro_velocity::Dataset data = gyro_velocity::Simulate(options);
    gyro_velocity::WriteGyroVelocityLog(data, FLAGS_out);
    std::printf("simulate: gyro_velocity, %d poses, %d landmarks, %zu stereo "
                "measurements -> %s\n",
                data.num_poses(), data.num_landmarks,
                data.measurements.size(), FLAGS_out.c_str());
    return 0;
  }
  if (FLAGS_model == "se3_landmarks") {
    filter::ScenarioOptions options;
    if (FlagGiven("duration")) options.duration = FLAGS_duration;
    options.num_landmarks = FLAGS_num_landmarks;
    options.sigma_gyro = FLAGS_sigma_gyro;
    options.sigma_measurement = FLAGS_sigma_landmark;
    if (FlagGiven("sigma_gyro_bias")) options.sigma_gyro_bias = FLAGS_sigma_gyro_bias;
    options.seed = FLAGS_seed;
    const filter::Scenario scenario = filter::Simulate(options);
    // The filters start from the prior: the true pose 0 with Table 4.1's
    // sigmas (attitude pi/4, position 0.1).
    Eigen::Matrix<double, 6, 1> prior_sigma;
    prior_sigma << Eigen::Vector3d::Constant(M_PI / 4), Eigen::Vector3d::Constant(0.1);
    const filter::FilterDataset data =
        filter::DatasetFromScenario(scenario, prior_sigma);
    filter::WriteFilterLog(data, FLAGS_out);
    std::printf("simulate: se3_landmarks, %d poses, %d landmarks, %zu position "
                "and %zu relpos measurements -> %s\n",
                data.num_poses(), data.num_landmarks, data.positions.size(),
                data.relatives.size(), FLAGS_out.c_str());
    return 0;
  }
  if (FLAGS_model != "imu") {
    throw std::invalid_argument("--model must be imu, gyro_velocity or se3_landmarks, got '" +
                                FLAGS_model + "'");
  }
  const imu::Dataset data = SimulateFromFlags();
  imu::WriteImuLog(data, FLAGS_out);
  std::printf("simulate: %s, %d states, %d landmarks, %zu measurements -> "
              "%s\n",
              FLAGS_simulator.c_str(), data.num_states(), data.num_landmarks,
              data.measurements.size(), FLAGS_out.c_str());
  return 0;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kSimulate, "simulate",
                         "simulate IMU + landmark data (--out FILE)",
                         lieslam::app::RunSimulateCommand);
