// A filter step (predict, position, landmark and stereo updates) of every filter
// allocates nothing on the heap: this binary counts calls to the global
// operator new while they run (testing/allocation_counter.h) and, for the IMU
// EKF-SLAM, whose dynamic-size Eigen blocks would allocate through malloc,
// calls to malloc too (glibc's, interposed here; this binary is not built
// with the sanitizers, which own malloc).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstddef>

#include "lieslam/filter/imu_slam_filter.h"
#include "lieslam/filter/se3_bias_filter.h"
#include "lieslam/filter/se3_filter.h"
#include "testing/allocation_counter.h"

extern "C" void* __libc_malloc(std::size_t size);
namespace {
std::atomic<long> g_mallocs{0};
}  // namespace
extern "C" void* malloc(std::size_t size) {
  ++g_mallocs;
  return __libc_malloc(size);
}

namespace lieslam::filter {
namespace {

TEST(FilterNoAllocation, PredictAndUpdate) {
  const Eigen::Vector3d landmarks[3] = {{3, 0, 0}, {0, 4, 1}, {-2, -1, 3}};
  const Eigen::Vector3d measured[3] = {{3, 0.1, 0}, {0.1, 4, 1}, {-2, -1, 2.9}};
  const Vector6 u = (Vector6() << 0.1, 0.2, -0.1, 1, 0, 0).finished();
  const Vector6 variances = Vector6::Constant(0.05 * 0.05);
  StereoCamera camera;
  camera.fu = camera.fv = 480;
  camera.baseline = 0.24;
  const Vector4d pixels[3] = {{10, 5, -20, 5}, {30, -8, 2, -8}, {-4, 9, -60, 9}};
  for (FilterKind kind : {FilterKind::kLeftInvariant, FilterKind::kRightInvariant,
                          FilterKind::kMultiplicative}) {
    Se3Filter filter(kind, SE3d::Identity(), 0.1 * Matrix6::Identity());
    const long before = testing::AllocationCount();
    filter.Predict(u, 0.01, variances);
    if (kind != FilterKind::kRightInvariant) {
      filter.UpdatePosition(Eigen::Vector3d(0.01, 0, 0), 0.01 * Eigen::Matrix3d::Identity());
    }
    if (kind != FilterKind::kLeftInvariant) {
      filter.UpdateLandmarks(landmarks, measured, 3, 0.01 * Eigen::Matrix3d::Identity());
      StereoRejections rejected;
      filter.UpdateStereo(camera, landmarks, pixels, 3, Vector4d::Constant(4.0), &rejected);
    }
    EXPECT_EQ(testing::AllocationCount() - before, 0) << FilterKindName(kind);
    EXPECT_TRUE(std::isfinite(filter.covariance().trace()));
  }
}

TEST(FilterNoAllocation, BiasFiltersPredictAndUpdate) {
  const Eigen::Vector3d landmarks[3] = {{3, 0, 0}, {0, 4, 1}, {-2, -1, 3}};
  const Eigen::Vector3d measured[3] = {{3, 0.1, 0}, {0.1, 4, 1}, {-2, -1, 2.9}};
  const Vector6 u = (Vector6() << 0.1, 0.2, -0.1, 1, 0, 0).finished();
  const Vector9 variances = Vector9::Constant(0.05 * 0.05);
  for (FilterKind kind : {FilterKind::kRightInvariant, FilterKind::kMultiplicative}) {
    Se3BiasFilter filter(kind, BiasedPose{SE3d::Identity(), Eigen::Vector3d::Zero()},
                         0.1 * Matrix9::Identity());
    const long before = testing::AllocationCount();
    filter.Predict(u, 0.01, variances);
    filter.UpdateLandmarks(landmarks, measured, 3, 0.01 * Eigen::Matrix3d::Identity());
    EXPECT_EQ(testing::AllocationCount() - before, 0) << FilterKindName(kind);
    EXPECT_TRUE(std::isfinite(filter.covariance().trace()));
  }
}

TEST(FilterNoAllocation, ImuSlamFilterPredictAndUpdates) {
  imu::ImuNoise noise;
  ImuSlamFilter filter(ExtendedPoseBiasd::Identity(), 1e-4 * imu::Matrix15::Identity(), 3, 3,
                       noise, Eigen::Vector3d(0, 0, -9.81));
  const imu::LandmarkMeasurement seen[3] = {
      {0, 0, {1, 2, 3}}, {0, 1, {2, -1, 1}}, {0, 2, {-1, 1, 2}}};
  filter.Update(seen, 2);  // places landmarks 0 and 1
  imu::ImuInput u;
  u.dt = 0.01;
  u.gyro << 0.1, 0.2, 0.3;
  u.accel << 0, 0, 9.81;
  const long before = testing::AllocationCount(), mallocs_before = g_mallocs.load();
  imu::PositionFix fix;
  fix.position << 0.01, -0.02, 0.0;
  fix.lever_arm << 0.1, 0.0, 0.05;
  fix.covariance = 0.02 * 0.02 * Eigen::Matrix3d::Identity();
  for (int step = 0; step < 5; ++step) {
    filter.Predict(u);
    filter.Update(seen, 3);  // landmark 2 is placed at the first step
    filter.UpdatePositionFix(fix);
  }
  EXPECT_EQ(testing::AllocationCount() - before, 0);
  EXPECT_EQ(g_mallocs.load() - mallocs_before, 0);
  EXPECT_EQ(filter.dimension(), 15 + 9);
  EXPECT_TRUE(filter.state_covariance().allFinite());
}

}  // namespace
}  // namespace lieslam::filter
