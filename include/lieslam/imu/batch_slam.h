// Batch SLAM with IMU inputs and relative-position landmarks on the 15-DOF
// group: the six approaches of the thesis (Chapter 5, Tables 5.1, 5.2), in two
// Jacobian modes (docs/CONVENTIONS.md, "Jacobian modes"), as one configured
// ceres::Problem; initialization (Section 5.4), solve, and evaluation against
// the ground truth.
//
//   approach  input error        measurement error       manifold
//   1         Log(X_k^-1 F Xi)   y - C^T (p - r)         right  (type-1 F1)
//   2         Log(X_k^-1 F Xi)   y - C^T (p - r)         right  (type-2 F1)
//   3         Log(F Xi X_k^-1)   y - C^T (p - r)         left
//   4, 5      as 1, 2            Xbar (y~ - X^-1 p~)     right
//   6         as 3               Xbar (y~ - X^-1 p~)     left
#ifndef LIESLAM_IMU_BATCH_SLAM_H_
#define LIESLAM_IMU_BATCH_SLAM_H_

#include <memory>
#include <string>
#include <vector>

#include <ceres/manifold.h>
#include <ceres/problem.h>

#include "lieslam/imu/dataset.h"
#include "lieslam/lie/manifold.h"
#include "lieslam/factors/jacobian_mode.h"
#include "lieslam/models/imu_process_model.h"
#include "lieslam/solver/estimate.h"
#include "lieslam/solver/solve.h"

namespace lieslam::imu {

constexpr int kNumApproaches = 6;

// Right for Approaches 1, 2, 4, 5; left for 3, 6.
Perturbation ApproachPerturbation(int approach);

using Estimate = lieslam::Estimate<ExtendedPoseBiasd>;

// r + C y: where measurement m puts its landmark seen from state x.
Eigen::Vector3d LandmarkFromMeasurement(const ExtendedPoseBiasd& x,
                                        const LandmarkMeasurement& m);

// Dead reckoning X_k = M(X_{k-1}) from x0, and every landmark at
// r_k + C_k y of its first observation through the dead-reckoned pose
// (landmarks never observed stay at the origin).
Estimate DeadReckon(const Dataset& data, const ExtendedPoseBiasd& x0);
// Section 5.4: DeadReckon from the prior mean (pose at the truth, biases the
// noisy initial estimate).
Estimate Initialize(const Dataset& data);

// Owns the parameter blocks, the manifold and the ceres::Problem.
class SlamProblem {
 public:
  SlamProblem(int approach, JacobianMode mode, const Dataset& data,
              const Estimate& initial);
  SlamProblem(const SlamProblem&) = delete;
  SlamProblem& operator=(const SlamProblem&) = delete;

  ceres::Problem& problem() { return *problem_; }
  int approach() const { return approach_; }
  JacobianMode mode() const { return mode_; }
  int num_states() const { return num_states_; }
  int num_landmarks() const { return num_landmarks_; }
  double* state(int k);
  double* landmark(int j);
  // The current values of the parameter blocks.
  Estimate estimate() const;

 private:
  const int approach_;
  const JacobianMode mode_;
  const int num_states_;
  const int num_landmarks_;
  std::vector<double> parameters_;
  std::unique_ptr<ceres::Manifold> manifold_;
  std::unique_ptr<ceres::Problem> problem_;
};

// The estimate held in a parameter array laid out as SlamProblem's (and the
// keyframe problem's): `num_states` states of 16 values, then `num_landmarks`
// 3-vectors; quaternions renormalized.
Estimate EstimateFromParameters(const double* parameters, int num_states,
                                int num_landmarks);

// Throws std::invalid_argument for an approach outside 1..6 or data with
// measurements of unknown landmarks.
std::unique_ptr<SlamProblem> BuildProblem(int approach, JacobianMode mode,
                                          const Dataset& data,
                                          const Estimate& initial);

// Marginal standard deviations of every state of `problem` at its current
// values in the pose axes of lieslam/lie/pose_axes.h (attitude about the
// body axes; velocity and position along the world axes; biases), from the
// 15x15 tangent covariances of lieslam/solver/marginals.h, marginalizing the
// landmarks. Throws SingularInformationError for a rank-deficient problem.
std::vector<Vector15> StateSigmas(SlamProblem& problem);

// Error of one state against the truth: |Log(C_hat^T C)| (deg), |dv|, |dr|,
// |db_g|, |db_a|.
using StateError = Eigen::Matrix<double, 5, 1>;

// Requires data.has_truth(): every Accuracy field but within_3_sigma, over
// all states and landmarks.
Accuracy EvaluateEstimate(const Estimate& estimate, const Dataset& data);
std::vector<StateError> StateErrors(const Estimate& estimate,
                                    const Dataset& data);

// The errors against the truth after one iteration (options.record_iterations).
struct IterationRecord {
  int iteration = 0;
  double cost = 0.0;
  Accuracy accuracy;
  std::vector<StateError> state_errors;
  std::vector<double> landmark_errors;
};

// A solve's report and its estimate, with its accuracy (zero when the data
// has no truth) and, with options.record_iterations and ground truth, the
// errors after every iteration.
struct Solution {
  SolveReport report;
  Estimate estimate;
  Accuracy accuracy;
  std::vector<IterationRecord> history;
};

Solution Solve(SlamProblem& problem, const SolveOptions& options,
               const Dataset& data);

// Initialize, BuildProblem and Solve in one call.
Solution RunApproach(int approach, JacobianMode mode, const Dataset& data,
                     const SolveOptions& options);

// Throws InputError ("SOURCE: N of M landmarks have no measurement (...)")
// when some landmark of `data` has no measurement: its position is
// unconstrained and the problem singular (for every approach, per sample or on
// keyframes), so it is refused before solving, from the measurements alone.
// `source` names the data (the log's path, or "simulated data").
void RejectUnmeasuredLandmarks(const Dataset& data, const std::string& source);

// Landmarks that no residual of the problem involves (never measured) and
// that are not held constant: their position is unconstrained, the problem
// singular. Ascending indices; empty when the problem is well posed in this
// sense. Counts every measurement type the problem holds.
std::vector<int> UnconstrainedLandmarks(SlamProblem& problem);

// max over states of |Log(a_k^{-1} b_k)|_inf and over landmarks of
// |a_j - b_j|_inf: how far apart two estimates are.
double EstimateDistance(const Estimate& a, const Estimate& b);

}  // namespace lieslam::imu

#endif  // LIESLAM_IMU_BATCH_SLAM_H_
