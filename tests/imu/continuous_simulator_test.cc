// The continuous-trajectory simulator: deterministic for a seed; its truth
// obeys the continuous kinematics (lieslam's discrete model converges to it
// as the rate grows, velocity is the derivative of position); its samples
// carry white noise of variance density^2 / dt and its biases walk with
// variance sigma_b^2 dt, for regular, jittered and gapped sampling; the
// measurement model holds at the truth; the options are checked; its logs
// (version 4) read back bit for bit.
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "lieslam/imu/batch_slam.h"
#include "lieslam/imu/continuous_simulator.h"
#include "lieslam/imu/imu_log.h"

namespace lieslam::imu {
namespace {

ContinuousSimulationOptions NoiseFree() {
  ContinuousSimulationOptions options;
  options.noise_scale = 0.0;
  return options;
}

TEST(ContinuousSimulator, DefaultScenarioShapeAndNoiseModels) {
  const Dataset data = SimulateContinuous(ContinuousSimulationOptions());
  EXPECT_EQ(data.num_states(), 1001);
  // 101 measurement states (k = 0, 10, ..., 1000), all 10 landmarks each.
  EXPECT_EQ(data.measurements.size(), 1010u);
  ASSERT_TRUE(data.has_truth());
  ASSERT_EQ(data.true_states.size(), 1001u);
  for (const ImuInput& input : data.inputs) EXPECT_EQ(input.dt, 0.01);
  // The densities, and the thesis's per-sample defaults they equal at 100 Hz.
  ASSERT_TRUE(data.noise_density.has_value());
  EXPECT_EQ(data.noise_density->gyro_density, 0.005);
  EXPECT_EQ(data.noise_density->accel_random_walk, 0.0005);
  const ImuNoise thesis;
  EXPECT_NEAR(data.noise.gyro, thesis.gyro, 1e-15);
  EXPECT_NEAR(data.noise.accel, thesis.accel, 1e-15);
  EXPECT_NEAR(data.noise.gyro_bias, thesis.gyro_bias, 1e-16);
  EXPECT_NEAR(data.noise.accel_bias, thesis.accel_bias, 1e-16);
  EXPECT_EQ(data.noise.landmark, 0.05);
  EXPECT_EQ(data.noise.position, 1e-3);
  for (int i = 0; i < epb::kDof; ++i) {
    EXPECT_EQ(data.prior.sigma(i), i < 9 ? 1e-3 : 0.01) << i;
  }
}

TEST(ContinuousSimulator, SameSeedSameDataOtherSeedOtherData) {
  ContinuousSimulationOptions options;
  options.time_jitter = 0.2;
  options.drop_probability = 0.05;
  const Dataset a = SimulateContinuous(options);
  const Dataset b = SimulateContinuous(options);
  options.seed = 2;
  const Dataset c = SimulateContinuous(options);
  ASSERT_EQ(a.inputs.size(), b.inputs.size());
  for (size_t k = 0; k < a.inputs.size(); ++k) {
    EXPECT_EQ(a.inputs[k].dt, b.inputs[k].dt);
    EXPECT_EQ(a.inputs[k].gyro, b.inputs[k].gyro);
    EXPECT_EQ(a.inputs[k].accel, b.inputs[k].accel);
  }
  ASSERT_EQ(a.measurements.size(), b.measurements.size());
  for (size_t i = 0; i < a.measurements.size(); ++i) {
    EXPECT_EQ(a.measurements[i].position, b.measurements[i].position);
  }
  EXPECT_EQ(a.true_states.back().vectors(), b.true_states.back().vectors());
  EXPECT_EQ(a.prior.mean.vectors(), b.prior.mean.vectors());
  EXPECT_NE(a.inputs.front().gyro, c.inputs.front().gyro);
  EXPECT_NE(a.true_states.back().vectors(), c.true_states.back().vectors());
}

// Largest attitude (rad), velocity and position errors over the states of
// lieslam's per-sample model dead-reckoned from the true X_0 through the
// noise-free samples.
struct DeadReckoningError {
  double attitude = 0.0;
  double velocity = 0.0;
  double position = 0.0;
};

DeadReckoningError DeadReckon(double imu_rate) {
  ContinuousSimulationOptions options = NoiseFree();
  options.imu_rate = imu_rate;
  const Dataset data = SimulateContinuous(options);
  DeadReckoningError error;
  ExtendedPoseBiasd x = data.true_states.front();
  for (int k = 0; k + 1 < data.num_states(); ++k) {
    x = Propagate(x, data.inputs[k], data.gravity);
    const ExtendedPoseBiasd& truth = data.true_states[k + 1];
    error.attitude = std::max(
        error.attitude, rotation::LogQuaternion<double>(
                            truth.quaternion().conjugate() * x.quaternion())
                            .norm());
    error.velocity = std::max(
        error.velocity,
        (x.vector(epb::kVelocity) - truth.vector(epb::kVelocity)).norm());
    error.position = std::max(
        error.position,
        (x.vector(epb::kPosition) - truth.vector(epb::kPosition)).norm());
    // Without noise the biases stay at their drawn values, which the
    // samples' u = true - bias undoes exactly in Propagate.
    EXPECT_EQ(truth.vectors().tail<6>(),
              data.true_states.front().vectors().tail<6>());
  }
  return error;
}

// The samples are interval means of the continuous truth, which lieslam's
// model holds constant over the sample: the attitude step Exp(T u) misses
// the rate's change within it (coning), the velocity step rotates the mean
// specific force by the attitude at the sample's start rather than along
// the sample (about T^2 |omega x f| / 2 per step, a drift that does not
// average out), and the position step is Euler. So dead reckoning departs
// from the truth by the discretization error alone: attitude O(T^2),
// velocity and position O(T) over the run. Largest errors over the default
// 10 s, measured:
//   100 Hz  6.3e-6 rad  0.171 m/s  0.725 m
//   200 Hz  1.6e-6 rad  0.085 m/s  0.363 m
//   400 Hz  3.9e-7 rad  0.043 m/s  0.181 m
//   800 Hz  9.8e-8 rad  0.021 m/s  0.091 m
// (ratios 4 and 2 per doubling of the rate).
TEST(ContinuousSimulator, DeadReckoningConvergesToTheTruthWithTheRate) {
  const DeadReckoningError slow = DeadReckon(100.0);
  const DeadReckoningError fast = DeadReckon(400.0);
  // The model is not the data's: at 100 Hz the error is far above rounding.
  EXPECT_GT(slow.attitude, 1e-6);
  EXPECT_GT(slow.velocity, 0.05);
  EXPECT_GT(slow.position, 0.1);
  // Four times the rate: 16 times (second order) and 4 times (first order)
  // smaller, with a margin.
  EXPECT_LT(fast.attitude, slow.attitude / 12.0);
  EXPECT_LT(fast.velocity, slow.velocity / 3.5);
  EXPECT_LT(fast.position, slow.position / 3.5);
}

// The sub-steps integrate the attitude to far below the samples'
// discretization error: the midpoint rule's error is O(h^2) over the run,
// and a quarter of the sub-steps moves the truth by 5.9e-9 rad (measured),
// so the default 100 are within about 4e-10 rad of the exact attitude.
TEST(ContinuousSimulator, TruthIsConvergedInTheSubsteps) {
  ContinuousSimulationOptions options = NoiseFree();
  const Dataset fine = SimulateContinuous(options);
  options.substeps = 25;
  const Dataset coarse = SimulateContinuous(options);
  double largest = 0.0;
  for (int k = 0; k < fine.num_states(); ++k) {
    largest =
        std::max(largest, rotation::LogQuaternion<double>(
                              fine.true_states[k].quaternion().conjugate() *
                              coarse.true_states[k].quaternion())
                              .norm());
  }
  EXPECT_GT(largest, 0.0);
  EXPECT_LT(largest, 2e-8);
}

// (r_{k+1} - r_k) / dt equals the mean of the end velocities to
// dt^2 |jerk| / 12 (trapezoidal rule): at most 5e-6 m/s for the path's jerk
// of at most 0.36 m/s^3, at 100 Hz with jitter stretching dt to at most
// 0.013 s (measured: 5.0e-6).
TEST(ContinuousSimulator, VelocityIsTheDerivativeOfPosition) {
  ContinuousSimulationOptions options = NoiseFree();
  options.time_jitter = 0.3;
  const Dataset data = SimulateContinuous(options);
  for (int k = 0; k + 1 < data.num_states(); ++k) {
    const ExtendedPoseBiasd& a = data.true_states[k];
    const ExtendedPoseBiasd& b = data.true_states[k + 1];
    const Eigen::Vector3d difference =
        (b.vector(epb::kPosition) - a.vector(epb::kPosition)) /
        data.inputs[k].dt;
    const Eigen::Vector3d mean =
        0.5 * (a.vector(epb::kVelocity) + b.vector(epb::kVelocity));
    EXPECT_LT((difference - mean).norm(), 1e-5) << k;
  }
}

// Chi-square sums of the whitened sample noise and bias steps. The noise of
// sample k is its input minus that of the noise-free run of the same seed
// (same timing and attitude, constant biases b_0) with the bias change
// added back: n = u - u_free - b_0 + mean of the walk over the sample. The
// walk's mean is taken as that of its ends, off by a bridge of standard
// deviation sigma_b sqrt(dt / 12) ~ 2e-5 against a noise of 0.05: a 1e-7
// relative change of the sum.
struct ChiSquare {
  double gyro = 0.0;
  double accel = 0.0;
  double gyro_walk = 0.0;
  double accel_walk = 0.0;
  int dof = 0;
};

ChiSquare NoiseChiSquare(const ContinuousSimulationOptions& options) {
  ContinuousSimulationOptions free = options;
  free.noise_scale = 0.0;
  const Dataset noisy = SimulateContinuous(options);
  const Dataset reference = SimulateContinuous(free);
  EXPECT_EQ(noisy.num_states(), reference.num_states());
  const ImuNoiseDensity& density = options.noise_density;
  const ExtendedPoseBiasd& x0 = reference.true_states.front();
  ChiSquare chi2;
  for (int k = 0; k + 1 < noisy.num_states(); ++k) {
    const double dt = noisy.inputs[k].dt;
    EXPECT_EQ(dt, reference.inputs[k].dt);
    const ExtendedPoseBiasd& a = noisy.true_states[k];
    const ExtendedPoseBiasd& b = noisy.true_states[k + 1];
    const Eigen::Vector3d gyro_noise =
        noisy.inputs[k].gyro - reference.inputs[k].gyro - x0.bias(epb::kGyro) +
        0.5 * (a.bias(epb::kGyro) + b.bias(epb::kGyro));
    const Eigen::Vector3d accel_noise =
        noisy.inputs[k].accel - reference.inputs[k].accel -
        x0.bias(epb::kAccel) +
        0.5 * (a.bias(epb::kAccel) + b.bias(epb::kAccel));
    chi2.gyro += gyro_noise.squaredNorm() / density.GyroSampleVariance(dt);
    chi2.accel += accel_noise.squaredNorm() / density.AccelSampleVariance(dt);
    chi2.gyro_walk += (b.bias(epb::kGyro) - a.bias(epb::kGyro)).squaredNorm() /
                      density.GyroBiasStepVariance(dt);
    chi2.accel_walk +=
        (b.bias(epb::kAccel) - a.bias(epb::kAccel)).squaredNorm() /
        density.AccelBiasStepVariance(dt);
    chi2.dof += 3;
  }
  return chi2;
}

// Each sum is chi-square with 3 degrees of freedom per sample, mean dof and
// standard deviation sqrt(2 dof) (77 for the 3000 of regular sampling, 73
// for the 2688 of the irregular run): 5 standard deviations, for regular
// sampling and for jittered sampling with gaps, whose dt vary from 0.7 to 3
// periods (so a variance that ignored dt would be off by far more). Measured
// (gyro, accel, gyro walk, accel walk): regular 3045, 2975, 2910, 2841;
// irregular 2671, 2677, 2694, 2697.
TEST(ContinuousSimulator, SampleNoiseAndBiasWalksHaveTheDensities) {
  ContinuousSimulationOptions regular;
  ContinuousSimulationOptions irregular;
  irregular.time_jitter = 0.3;
  irregular.drop_probability = 0.1;
  irregular.noise_density = {0.002, 0.02, 0.001, 0.003};
  irregular.seed = 7;
  for (const ContinuousSimulationOptions& options : {regular, irregular}) {
    const ChiSquare chi2 = NoiseChiSquare(options);
    const double bound = 5.0 * std::sqrt(2.0 * chi2.dof);
    EXPECT_GT(chi2.dof, 2500);
    EXPECT_NEAR(chi2.gyro, chi2.dof, bound);
    EXPECT_NEAR(chi2.accel, chi2.dof, bound);
    EXPECT_NEAR(chi2.gyro_walk, chi2.dof, bound);
    EXPECT_NEAR(chi2.accel_walk, chi2.dof, bound);
  }
}

// The measurement states must be distinct and increasing, each the state
// nearest to its measurement time.
void ExpectMeasurementStatesNearTheirTimes(const Dataset& data,
                                           double measurement_period) {
  std::vector<double> times = {0.0};
  for (const ImuInput& input : data.inputs) {
    times.push_back(times.back() + input.dt);
  }
  std::set<int> states;
  for (const LandmarkMeasurement& m : data.measurements) states.insert(m.state);
  int previous = -1;
  for (int state : states) {
    EXPECT_GT(state, previous);
    previous = state;
    const double nominal =
        std::round(times[state] / measurement_period) * measurement_period;
    for (const double t : times) {
      EXPECT_LE(std::abs(times[state] - nominal),
                std::abs(t - nominal) + 1e-12);
    }
  }
}

TEST(ContinuousSimulator, JitterGivesIrregularStepsThatSumToTheDuration) {
  ContinuousSimulationOptions options;
  options.time_jitter = 0.3;
  const Dataset data = SimulateContinuous(options);
  ASSERT_EQ(data.num_states(), 1001);
  double sum = 0.0;
  double shortest = 1.0;
  double longest = 0.0;
  for (const ImuInput& input : data.inputs) {
    sum += input.dt;
    shortest = std::min(shortest, input.dt);
    longest = std::max(longest, input.dt);
  }
  EXPECT_NEAR(sum, 10.0, 1e-12);
  EXPECT_GE(shortest, 0.01 * (1.0 - 0.3));
  EXPECT_LE(longest, 0.01 * (1.0 + 0.3));
  // Offsets of up to 0.15 periods at both ends: the extremes come near 0.3.
  EXPECT_LT(shortest, 0.0075);
  EXPECT_GT(longest, 0.0125);
  EXPECT_EQ(data.measurements.size(), 1010u);
  ExpectMeasurementStatesNearTheirTimes(data, 0.1);
}

TEST(ContinuousSimulator, DropsGiveStepsOfSeveralPeriods) {
  ContinuousSimulationOptions options;
  options.drop_probability = 0.2;
  // A measurement at every nominal sample, so that two measurement times
  // share their nearest state wherever a sample is dropped.
  options.measurement_rate = 100.0;
  options.num_landmarks = 2;
  const Dataset data = SimulateContinuous(options);
  EXPECT_LT(data.num_states(), 900);
  EXPECT_GT(data.num_states(), 700);
  int periods_seen[4] = {0, 0, 0, 0};
  double sum = 0.0;
  for (const ImuInput& input : data.inputs) {
    const double periods = input.dt / 0.01;
    EXPECT_NEAR(periods, std::round(periods), 1e-9);
    const long whole = std::lround(periods);
    if (whole <= 3) ++periods_seen[whole];
    sum += input.dt;
  }
  EXPECT_GT(periods_seen[1], 0);
  EXPECT_GT(periods_seen[2], 0);
  EXPECT_GT(periods_seen[3], 0);
  EXPECT_NEAR(sum, 10.0, 1e-12);
  // The last sample is never dropped, and nothing follows it to extend it
  // (the first, never dropped either, spans the gap when the second is).
  EXPECT_EQ(data.inputs.back().dt, 0.01);
  // Every state is measured once, at most (never twice the same state).
  EXPECT_EQ(data.measurements.size(), 2u * data.num_states());
  ExpectMeasurementStatesNearTheirTimes(data, 0.01);
}

TEST(ContinuousSimulator, MeasurementModelHoldsAtTheTruthWithoutNoise) {
  ContinuousSimulationOptions options = NoiseFree();
  options.time_jitter = 0.2;
  options.max_range = 4.0;
  const Dataset data = SimulateContinuous(options);
  EXPECT_LT(data.measurements.size(), 1010u);
  EXPECT_GT(data.measurements.size(), 0u);
  for (const LandmarkMeasurement& m : data.measurements) {
    const ExtendedPoseBiasd& x = data.true_states[m.state];
    const Eigen::Vector3d relative =
        data.true_landmarks[m.landmark] - x.vector(epb::kPosition);
    EXPECT_LE(relative.norm(), 4.0);
    EXPECT_LT((x.rotation().transpose() * relative - m.position).norm(), 1e-12);
  }
  EXPECT_EQ(data.prior.mean.vectors(), data.true_states.front().vectors());
}

// The per-sample batch solves the continuous data with its own model, the
// Dataset's `noise`: the estimate is near the truth, though not at it (the
// model's discretization error is part of the residuals). Measured over 2 s:
// position RMSE 9.8 mm, attitude 0.17 deg, in 3 iterations.
TEST(ContinuousSimulator, PerSampleBatchSolvesTheData) {
  ContinuousSimulationOptions options;
  options.duration = 2.0;
  const Dataset data = SimulateContinuous(options);
  SolveOptions solve;
  solve.solver = SolverKind::kGaussNewton;
  const Solution solution = RunApproach(1, JacobianMode::kExact, data, solve);
  EXPECT_TRUE(solution.report.converged);
  EXPECT_LT(solution.accuracy.position_rmse, 0.05);
  EXPECT_LT(solution.accuracy.attitude_rmse_deg, 1.0);
}

void ExpectRejected(const ContinuousSimulationOptions& options,
                    const std::string& message) {
  try {
    SimulateContinuous(options);
    ADD_FAILURE() << "no exception for " << message;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos)
        << e.what();
  }
}

TEST(ContinuousSimulator, RejectsBadOptions) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto with = [](auto edit) {
    ContinuousSimulationOptions options;
    edit(options);
    return options;
  };
  const std::string rates =
      "duration, imu_rate and measurement_rate must be positive";
  ExpectRejected(with([](auto& o) { o.duration = 0.0; }), rates);
  ExpectRejected(with([](auto& o) { o.imu_rate = -100.0; }), rates);
  ExpectRejected(with([&](auto& o) { o.measurement_rate = nan; }), rates);
  ExpectRejected(with([](auto& o) { o.measurement_rate = 30.0; }),
                 "measurement_rate must divide imu_rate");
  ExpectRejected(with([](auto& o) { o.measurement_rate = 200.0; }),
                 "measurement_rate must divide imu_rate");
  ExpectRejected(with([](auto& o) { o.num_landmarks = -1; }),
                 "num_landmarks must be >= 0");
  ExpectRejected(with([](auto& o) { o.max_range = -1.0; }), "max_range");
  ExpectRejected(with([](auto& o) { o.substeps = 0; }),
                 "substeps must be >= 1");
  ExpectRejected(with([](auto& o) { o.time_jitter = 0.5; }),
                 "time_jitter must be in [0, 0.5)");
  ExpectRejected(with([](auto& o) { o.time_jitter = -0.1; }),
                 "time_jitter must be in [0, 0.5)");
  ExpectRejected(with([](auto& o) { o.drop_probability = 1.0; }),
                 "drop_probability must be in [0, 1)");
  ExpectRejected(with([&](auto& o) { o.drop_probability = nan; }),
                 "drop_probability must be in [0, 1)");
  ExpectRejected(
      with([](auto& o) { o.noise_density.gyro_density = 0.0; }),
      "SimulateContinuous: gyroscope noise density must be positive");
  ExpectRejected(with([](auto& o) {
                   o.noise_density.accel_random_walk =
                       std::numeric_limits<double>::infinity();
                 }),
                 "accelerometer random walk must be positive and finite");
  ExpectRejected(with([](auto& o) { o.sigma_landmark = 0.0; }),
                 "sigma_landmark must be positive");
  ExpectRejected(with([](auto& o) { o.noise_scale = -1.0; }),
                 "noise_scale must be >= 0");
  ExpectRejected(with([](auto& o) { o.bias_prior_sigma = 0.0; }),
                 "prior sigmas must be positive");
  ExpectRejected(with([](auto& o) { o.duration = 1e12; }),
                 "1e+14 steps; a simulated run has 0 to 1e+06");
  ExpectRejected(with([](auto& o) {
                   o.duration = 1e4;
                   o.substeps = 1000;
                 }),
                 "substeps must be at most 1e8");
}

std::string ToText(const Dataset& data) {
  std::ostringstream out;
  WriteImuLog(data, out);
  return out.str();
}

TEST(ContinuousSimulatorLog, RoundTripWithDensitiesIsBitExactAndVersion4) {
  ContinuousSimulationOptions options;
  options.duration = 0.5;
  options.num_landmarks = 3;
  options.time_jitter = 0.3;
  options.drop_probability = 0.2;
  const Dataset data = SimulateContinuous(options);
  const std::string text = ToText(data);
  EXPECT_EQ(text.substr(0, text.find("\ngravity")), "lieslam-log 4\nmodel imu");
  EXPECT_NE(text.find("\nnoise_density 0.0050000000000000001 "),
            std::string::npos);
  std::istringstream in(text);
  const Dataset read = ReadImuLog(in, "mem");
  EXPECT_TRUE(ToText(read) == text);
  ASSERT_TRUE(read.noise_density.has_value());
  EXPECT_EQ(read.noise_density->gyro_density, data.noise_density->gyro_density);
  EXPECT_EQ(read.noise_density->accel_density,
            data.noise_density->accel_density);
  EXPECT_EQ(read.noise_density->gyro_random_walk,
            data.noise_density->gyro_random_walk);
  EXPECT_EQ(read.noise_density->accel_random_walk,
            data.noise_density->accel_random_walk);
  ASSERT_EQ(read.num_states(), data.num_states());
  for (size_t k = 0; k < data.inputs.size(); ++k) {
    EXPECT_EQ(read.inputs[k].dt, data.inputs[k].dt);
    EXPECT_EQ(read.inputs[k].gyro, data.inputs[k].gyro);
  }
  EXPECT_EQ(read.true_states.back().vectors(),
            data.true_states.back().vectors());

  // Without densities the same data set is written as version 1, as before.
  Dataset plain = data;
  plain.noise_density.reset();
  const std::string plain_text = ToText(plain);
  EXPECT_EQ(plain_text.substr(0, plain_text.find('\n')), "lieslam-log 1");
  EXPECT_EQ(plain_text.find("noise_density"), std::string::npos);
  std::istringstream plain_in(plain_text);
  EXPECT_FALSE(ReadImuLog(plain_in, "mem").noise_density.has_value());
}

}  // namespace
}  // namespace lieslam::imu
