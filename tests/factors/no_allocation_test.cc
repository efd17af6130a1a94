// Evaluate() of the SE(3) gyro-velocity and stereo factors, of every factor
// of the IMU batch SLAM (six approaches, both Jacobian modes) and of the
// keyframe SLAM (three preintegrated errors, both perturbations; the position,
// pose and relative-pose fixes), and the stereo
// camera model with the pseudo-measurement, allocate nothing on the heap:
// this binary counts calls to the global operator new while they run
// (testing/allocation_counter.h).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "lieslam/factors/lifted_rotation_factor.h"
#include "lieslam/factors/lifted_translation_factor.h"
#include "lieslam/factors/se3_gyro_velocity_factor.h"
#include "lieslam/factors/stereo_camera_factor.h"
#include "lieslam/imu/batch_slam.h"
#include "lieslam/imu/keyframes.h"
#include "lieslam/imu/simulator.h"
#include "lieslam/models/stereo_camera.h"
#include "testing/allocation_counter.h"
#include "testing/point_factor_checks.h"
#include "testing/random_states.h"
#include "testing/stereo_scene.h"

namespace lieslam {
namespace {

using testing::AllocationCount;
using testing::AngleRegime;
using testing::RandomElement;

template <InvariantError kE, Perturbation kP>
long ProcessEvaluateAllocations(std::mt19937& rng) {
  const SE3GyroVelocityFactor<kE, kP> factor(
      Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(1.0, 0.1, 0.0), 0.1,
      Vector6d::Constant(0.01));
  double x_k[7], x_next[7], residual[6], j_k[42], j_next[42];
  RandomElement<SE3d>(rng, AngleRegime::kRandom).ToArray(x_k);
  RandomElement<SE3d>(rng, AngleRegime::kRandom).ToArray(x_next);
  const double* parameters[] = {x_k, x_next};
  double* jacobians[] = {j_k, j_next};
  const long before = AllocationCount();
  EXPECT_TRUE(factor.Evaluate(parameters, residual, jacobians));
  EXPECT_TRUE(factor.Evaluate(parameters, residual, nullptr));
  return AllocationCount() - before;
}

TEST(FactorNoAllocation, GyroVelocityEvaluate) {
  std::mt19937 rng(101);
  EXPECT_EQ((ProcessEvaluateAllocations<InvariantError::kLeft,
                                        Perturbation::kLeft>(rng)),
            0);
  EXPECT_EQ((ProcessEvaluateAllocations<InvariantError::kLeft,
                                        Perturbation::kRight>(rng)),
            0);
  EXPECT_EQ((ProcessEvaluateAllocations<InvariantError::kRight,
                                        Perturbation::kLeft>(rng)),
            0);
  EXPECT_EQ((ProcessEvaluateAllocations<InvariantError::kRight,
                                        Perturbation::kRight>(rng)),
            0);
}

template <Perturbation kP>
long StereoEvaluateAllocations(std::mt19937& rng) {
  const StereoCamera camera = testing::RandomStereoCamera(rng);
  const SE3d pose = RandomElement<SE3d>(rng, AngleRegime::kRandom);
  Eigen::Vector3d landmark = (pose * camera.camera_in_vehicle)
                                 .Act(testing::RandomPointInFront(rng));
  const StereoCameraFactor<kP> factor(camera, Vector4d(300, 200, 280, 201),
                                      Vector4d::Constant(36.0));
  double x[7], residual[4], j_pose[28], j_landmark[12];
  pose.ToArray(x);
  const double* parameters[] = {x, landmark.data()};
  double* jacobians[] = {j_pose, j_landmark};
  const long before = AllocationCount();
  EXPECT_TRUE(factor.Evaluate(parameters, residual, jacobians));
  EXPECT_TRUE(factor.Evaluate(parameters, residual, nullptr));
  return AllocationCount() - before;
}

TEST(FactorNoAllocation, StereoEvaluate) {
  std::mt19937 rng(102);
  EXPECT_EQ(StereoEvaluateAllocations<Perturbation::kLeft>(rng), 0);
  EXPECT_EQ(StereoEvaluateAllocations<Perturbation::kRight>(rng), 0);
}

TEST(FactorNoAllocation, StereoCameraModel) {
  std::mt19937 rng(103);
  const StereoCamera camera = testing::RandomStereoCamera(rng);
  const Eigen::Vector3d point = testing::RandomPointInFront(rng);
  const long before = AllocationCount();
  const Vector4d pixels = camera.Project(point);
  const Eigen::Matrix<double, 4, 3> j_project = camera.ProjectJacobian(point);
  Eigen::Vector3d triangulated;
  Eigen::Matrix<double, 3, 4> j_triangulate;
  const bool ok = camera.Triangulate(pixels, &triangulated, &j_triangulate);
  RelativeLandmarkMeasurement m;
  const bool ok_relative = RelativeLandmarkFromStereo(
      camera, pixels, Vector4d::Constant(36.0), &m);
  const long after = AllocationCount();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(ok && ok_relative);
  EXPECT_TRUE(std::isfinite(j_project.sum() + j_triangulate.sum() +
                            m.sqrt_information.sum()));
}

// Heap allocations while every residual block of `problem` is evaluated with
// all its Jacobians; buffers and block lists are set up before counting.
// Sets *ok to whether every Evaluate succeeded.
long ProblemEvaluateAllocations(ceres::Problem& problem, bool* ok) {
  struct Call {
    const ceres::CostFunction* cost = nullptr;
    std::vector<double*> parameters;
    std::vector<double> residuals;
    std::vector<std::vector<double>> jacobians;
    std::vector<double*> jacobian_pointers;
  };
  std::vector<ceres::ResidualBlockId> blocks;
  problem.GetResidualBlocks(&blocks);
  std::vector<Call> calls(blocks.size());
  for (size_t i = 0; i < blocks.size(); ++i) {
    Call& call = calls[i];
    call.cost = problem.GetCostFunctionForResidualBlock(blocks[i]);
    problem.GetParameterBlocksForResidualBlock(blocks[i], &call.parameters);
    call.residuals.resize(call.cost->num_residuals());
    for (int size : call.cost->parameter_block_sizes()) {
      call.jacobians.emplace_back(size * call.cost->num_residuals());
    }
    for (std::vector<double>& j : call.jacobians) {
      call.jacobian_pointers.push_back(j.data());
    }
  }
  *ok = true;
  const long before = AllocationCount();
  for (Call& call : calls) {
    *ok = call.cost->Evaluate(call.parameters.data(), call.residuals.data(),
                              call.jacobian_pointers.data()) &&
          *ok;
  }
  return AllocationCount() - before;
}

imu::Dataset ShortImuRun() {
  imu::SimulationOptions scenario;
  scenario.duration = 0.5;
  scenario.num_landmarks = 3;
  return imu::Simulate(scenario);
}

// Every factor of the IMU batch SLAM: six approaches, both Jacobian modes.
TEST(FactorNoAllocation, ImuSlamFactorsEvaluate) {
  const imu::Dataset data = ShortImuRun();
  const imu::Estimate initial = imu::Initialize(data);
  for (JacobianMode mode :
       {JacobianMode::kExact, JacobianMode::kThesis}) {
    for (int approach = 1; approach <= imu::kNumApproaches; ++approach) {
      const auto slam = imu::BuildProblem(approach, mode, data, initial);
      bool ok = false;
      EXPECT_EQ(ProblemEvaluateAllocations(slam->problem(), &ok), 0)
          << "approach " << approach << " " << JacobianModeName(mode);
      EXPECT_TRUE(ok);
    }
  }
}

// Every factor of the keyframe SLAM: the three preintegrated errors on both
// perturbations.
TEST(FactorNoAllocation, KeyframeSlamFactorsEvaluate) {
  const imu::Dataset data = ShortImuRun();
  for (int approach : {1, 3}) {
    for (const char* error : {"left", "right", "forster"}) {
      imu::KeyframeOptions options;
      options.approach = approach;
      options.error = ParsePreintegratedError(error);
      imu::KeyframeProblem problem(data, options);
      bool ok = false;
      EXPECT_EQ(ProblemEvaluateAllocations(problem.problem(), &ok), 0)
          << "approach " << approach << " " << error;
      EXPECT_TRUE(ok);
    }
  }
}

// The aiding factors of recorded data: position (with a lever arm), pose
// and relative-pose fixes, on both perturbations, in a keyframe problem.
TEST(FactorNoAllocation, FixFactorsEvaluate) {
  imu::Dataset data = ShortImuRun();
  data.measurements.clear();
  data.num_landmarks = 0;
  const int last = data.num_states() - 1;
  imu::PositionFix position;
  position.state = last / 2;
  position.lever_arm = Eigen::Vector3d(0.1, 0.0, -0.05);
  data.position_fixes.push_back(position);
  imu::PoseFix pose;
  pose.state = last;
  data.pose_fixes.push_back(pose);
  imu::RelativePoseFix relative;
  relative.first_state = 0;
  relative.second_state = last;
  data.relative_pose_fixes.push_back(relative);
  for (int approach : {1, 3}) {
    imu::KeyframeOptions options;
    options.approach = approach;
    imu::KeyframeProblem problem(data, options);
    bool ok = false;
    EXPECT_EQ(ProblemEvaluateAllocations(problem.problem(), &ok), 0)
        << "approach " << approach;
    EXPECT_TRUE(ok);
  }
}

TEST(FactorNoAllocation, LiftedFactorsEvaluate) {
  constexpr int kRank = 5, kDim = 3;
  const LiftedRotationFactor rotation(Eigen::Matrix3d::Identity(), kDim, 2.0, kRank);
  const LiftedTranslationFactor translation(Eigen::Vector3d(1, 2, 3), kDim, 0.5,
                                            kRank);
  double yi[kRank * kDim] = {1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0};
  double yj[kRank * kDim] = {0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0};
  double ti[kRank] = {1, 2, 3, 4, 5}, tj[kRank] = {0, 1, 0, 1, 0};
  double residual[kRank * kDim];
  double j0[kRank * kDim * kRank * kDim], j1[kRank * kDim * kRank * kDim];
  double j2[kRank * kRank * kDim];
  const double* rotation_blocks[] = {yi, yj};
  double* rotation_jacobians[] = {j0, j1};
  const double* translation_blocks[] = {ti, tj, yi};
  double* translation_jacobians[] = {j0, j1, j2};
  const long before = AllocationCount();
  EXPECT_TRUE(rotation.Evaluate(rotation_blocks, residual, rotation_jacobians));
  EXPECT_TRUE(translation.Evaluate(translation_blocks, residual,
                                   translation_jacobians));
  EXPECT_EQ(AllocationCount() - before, 0);
}

}  // namespace
}  // namespace lieslam
