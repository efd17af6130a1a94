// The stereo filters of thesis Section 4.2 (lieslam/filter/stereo_filter.h,
// Se3Filter::UpdateStereo): the camera Jacobians (4.16), (4.17) and the
// pseudo-measurement map h(y) with its Jacobian against central differences
// at random estimates, near zero and near pi; measurements behind the camera
// or with a non-positive disparity are skipped and counted, never reach the
// state; the pseudo-measurement noise of noise-free data is zero; and every
// filter pass over a simulated log beats dead reckoning from a perturbed
// start.
#include "lieslam/filter/stereo_filter.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "lieslam/gyro_velocity/simulator.h"
#include "testing/central_difference.h"
#include "testing/random_states.h"

namespace lieslam::filter {
namespace {

using testing::CentralDifference;
constexpr double kTolerance = testing::kCentralDifferenceTolerance;

StereoCamera TestCamera() {
  StereoCamera camera;
  camera.fu = 480;
  camera.fv = 470;
  camera.cu = 320;
  camera.cv = 240;
  camera.baseline = 0.24;
  camera.camera_in_vehicle = SE3d(
      rotation::ExpQuaternion<double>(Eigen::Vector3d(0.3, -1.2, 0.5)),
      Eigen::Vector3d(0.1, -0.05, 0.2));
  return camera;
}

// The pixels of `landmark` seen from `pose`, noise-free.
Vector4d PixelsOf(const StereoCamera& camera, const SE3d& pose,
                  const Eigen::Vector3d& landmark) {
  return camera.Project<double>(
      (pose * camera.camera_in_vehicle).Inverse().Act(landmark));
}

TEST(StereoFilter, CameraJacobiansMatchTheInnovation) {
  const StereoCamera camera = TestCamera();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(-0.5, 0.5);
  for (FilterKind kind : {FilterKind::kRightInvariant, FilterKind::kMultiplicative}) {
    for (testing::AngleRegime regime : testing::kAllRegimes) {
      const SE3d predicted = testing::RandomElement<SE3d>(rng, regime, 2.0);
      // A landmark 1 to 3 m in front of the camera, off its axis.
      const Eigen::Vector3d in_camera(uniform(rng), uniform(rng), 2.0 + 2 * uniform(rng));
      const Eigen::Vector3d landmark =
          (predicted * camera.camera_in_vehicle).Act(in_camera);
      StereoJacobian j;
      ASSERT_EQ(StereoJacobians(kind, predicted, camera, landmark, &j),
                StereoCheck::kAccepted);
      EXPECT_LT((j.expected - PixelsOf(camera, predicted, landmark)).norm(), 1e-9);
      // z = y(truth) - y_check; H = dz/de. Pixels are hundreds, so the
      // central difference's rounding is eps 1e3 / 1e-6 ~ 1e-7: the
      // tolerance scales with the largest pixel value.
      const auto of_error = [&](const Vector6& e) {
        return Vector4d(PixelsOf(camera, TruthWithError(kind, predicted, e), landmark) -
                        j.expected);
      };
      SCOPED_TRACE(::testing::Message() << FilterKindName(kind) << ", "
                                        << testing::AngleRegimeName(regime));
      EXPECT_LT((j.H - CentralDifference<4, 6>(of_error)).cwiseAbs().maxCoeff(),
                1e3 * kTolerance);
    }
  }
}

TEST(StereoFilter, TheLiekfIsRefusedForStereo) {
  StereoJacobian j;
  EXPECT_THROW(StereoJacobians(FilterKind::kLeftInvariant, SE3d::Identity(), TestCamera(),
                               Eigen::Vector3d(0, 0, 3), &j),
               std::invalid_argument);
}

TEST(StereoFilter, PseudoMeasurementJacobianMatchesCentralDifferences) {
  const StereoCamera camera = TestCamera();
  const Eigen::Vector3d in_camera(0.4, -0.3, 2.5);
  const Vector4d pixels = camera.Project<double>(in_camera);
  Eigen::Vector3d point;
  Eigen::Matrix<double, 3, 4> jacobian;
  ASSERT_TRUE(PseudoMeasurement(camera, pixels, &point, &jacobian));
  EXPECT_LT((point - camera.camera_in_vehicle.Act(in_camera)).norm(), 1e-12);
  const auto h = [&](const Vector4d& d) {
    Eigen::Vector3d q;
    EXPECT_TRUE(PseudoMeasurement(camera, Vector4d(pixels + d), &q));
    return q;
  };
  // Metres out of pixels: the map's values are order one, so the shared
  // tolerance holds.
  EXPECT_LT((jacobian - CentralDifference<3, 4>(h)).cwiseAbs().maxCoeff(), kTolerance);
  EXPECT_FALSE(PseudoMeasurement(camera, Vector4d(300, 200, 300, 200), &point));
  EXPECT_FALSE(PseudoMeasurement(camera, Vector4d(300, 200, 310, 200), &point));
}

TEST(StereoFilter, BehindTheCameraAndNonPositiveDisparityAreSkippedAndCounted) {
  const StereoCamera camera = TestCamera();
  const SE3d pose = SE3d::Identity();
  const Eigen::Vector3d ahead = camera.camera_in_vehicle.Act(Eigen::Vector3d(0.2, 0.1, 2.0));
  const Eigen::Vector3d behind = camera.camera_in_vehicle.Act(Eigen::Vector3d(0.2, 0.1, -2.0));
  StereoJacobian j;
  EXPECT_EQ(StereoJacobians(FilterKind::kRightInvariant, pose, camera, behind, &j),
            StereoCheck::kBehindCamera);
  const Eigen::Vector3d landmarks[3] = {ahead, behind, ahead};
  const Vector4d good = PixelsOf(camera, pose, ahead);
  const Vector4d pixels[3] = {good, Vector4d(320, 240, 300, 240),
                              Vector4d(good(0), good(1), good(0) + 1, good(3))};
  for (FilterKind kind : {FilterKind::kRightInvariant, FilterKind::kMultiplicative}) {
    Se3Filter filter(kind, pose, 0.01 * Matrix6::Identity());
    StereoRejections rejected;
    filter.UpdateStereo(camera, landmarks, pixels, 3, Vector4d::Constant(4.0), &rejected);
    EXPECT_EQ(rejected.behind_camera, 1);
    EXPECT_EQ(rejected.non_positive_disparity, 1);
    EXPECT_TRUE(filter.estimate().Log().allFinite());
    EXPECT_TRUE(filter.covariance().allFinite());
    // The measurement that was used is noise-free at the truth.
    EXPECT_LT(filter.estimate().Log().norm(), 1e-12);
    Se3Filter unchanged(kind, pose, 0.01 * Matrix6::Identity());
    StereoRejections all;
    unchanged.UpdateStereo(camera, landmarks + 1, pixels + 1, 1, Vector4d::Constant(4.0),
                           &all);
    EXPECT_EQ(unchanged.covariance(), 0.01 * Matrix6::Identity());
  }
}

gyro_velocity::Dataset SimulatedLog(double noise_scale) {
  gyro_velocity::SimulationOptions options;
  options.duration = 30.0;
  options.num_landmarks = 20;
  options.noise_scale = noise_scale;
  options.seed = 7;
  return gyro_velocity::Simulate(options);
}

TEST(StereoFilter, NoiseFreeDataHasZeroPseudoMeasurementNoise) {
  const PseudoMeasurementNoise noise = EstimatePseudoMeasurementNoise(SimulatedLog(0.0));
  EXPECT_GT(noise.count, 100);
  EXPECT_LT(noise.mean.norm(), 1e-12);
  EXPECT_LT(noise.covariance.norm(), 1e-20);
}

TEST(StereoFilter, EveryFilterBeatsDeadReckoningFromAPerturbedStart) {
  const gyro_velocity::Dataset data = SimulatedLog(1.0);
  gyro_velocity::ProblemOptions problem;
  const gyro_velocity::Window window = gyro_velocity::ResolveWindow(data, problem);
  const double dead_reckoning =
      gyro_velocity::EvaluateAgainstTruth(
          data, problem, gyro_velocity::DeadReckon(data, problem).states, {})
          .position_rmse;
  for (StereoFilter which : kStereoFilters) {
    StereoFilterOptions options = GaugeStart(data, window, which);
    Vector6 error;
    error << 0.1, -0.05, 0.2, 0.05, 0.05, -0.05;
    options.initial = EstimateWithError(KindOf(which), options.initial, error);
    options.initial_covariance = Matrix6::Identity() * 0.2 * 0.2;
    const StereoFilterRun run = RunStereoFilter(data, options);
    ASSERT_EQ(run.estimates.size(), static_cast<size_t>(data.num_poses()));
    EXPECT_EQ(run.rejected.total(), 0);
    const Accuracy accuracy =
        gyro_velocity::EvaluateAgainstTruth(data, problem, run.estimates, run.sigmas);
    SCOPED_TRACE(StereoFilterName(which));
    EXPECT_LT(accuracy.position_rmse, 0.5 * dead_reckoning);
    EXPECT_LT(accuracy.attitude_rmse_deg, 3.0);
    // A consistent filter keeps most per-axis errors inside 3 sigma.
    EXPECT_GT(accuracy.within_3_sigma, 0.9);
  }
}

// Why the pseudo-measurement filters lose to the camera ones on simulated
// Starry-Night-like data (docs/RESULTS.md): one R for every depth throws away
// how the triangulation noise grows with depth. With each measurement's
// first-order covariance the RIEKF-RL closes most of the gap to the
// RIEKF-C; with the thesis's single R it does not.
TEST(StereoFilter, FirstOrderPseudoNoiseRecoversTheCameraFilter) {
  gyro_velocity::SimulationOptions simulation;
  simulation.duration = 60.0;
  simulation.rate = 11.25;
  simulation.num_landmarks = 20;
  simulation.input_variances << 0.12, 0.077, 0.28, 0.0026, 0.0021, 0.00079;
  simulation.pixel_variances << 38, 130, 42, 132;
  simulation.seed = 11;
  const gyro_velocity::Dataset data = gyro_velocity::Simulate(simulation);
  gyro_velocity::ProblemOptions problem;
  const gyro_velocity::Window window = gyro_velocity::ResolveWindow(data, problem);
  const auto rmse = [&](StereoFilter which, PseudoNoise noise) {
    const StereoFilterRun run =
        RunStereoFilter(data, GaugeStart(data, window, which, noise));
    return gyro_velocity::EvaluateAgainstTruth(data, problem, run.estimates, {})
        .position_rmse;
  };
  const double camera = rmse(StereoFilter::kRiekfC, PseudoNoise::kEstimated);
  const double single_r = rmse(StereoFilter::kRiekfRl, PseudoNoise::kEstimated);
  const double first_order = rmse(StereoFilter::kRiekfRl, PseudoNoise::kFirstOrder);
  // The single R more than doubles the camera filter's error; the
  // first-order covariances close most of that gap (what is left is the
  // triangulation's nonlinearity at Starry Night's 6 to 11 px of noise).
  EXPECT_GT(single_r, 2.0 * camera) << camera << " " << single_r << " " << first_order;
  EXPECT_LT(first_order - camera, 0.5 * (single_r - camera))
      << camera << " " << single_r << " " << first_order;
  EXPECT_THROW(ParsePseudoNoise("sample"), std::invalid_argument);
}

TEST(StereoFilter, ParsesItsNames) {
  for (StereoFilter which : kStereoFilters) {
    EXPECT_EQ(ParseStereoFilter(StereoFilterName(which)), which);
  }
  EXPECT_THROW(ParseStereoFilter("riekf"), std::invalid_argument);
}

}  // namespace
}  // namespace lieslam::filter
