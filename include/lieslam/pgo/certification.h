// Certified global optimality for pose graphs: SE-Sync's semidefinite
// relaxation (docs/THEORY.md section 8) solved by the Riemannian staircase
// with Ceres on products of Stiefel manifolds, its dual certificate, rounding
// to SE(d)^n, and the isotropic objective F used throughout.
//
// Objective (no 1/2): F = sum_ij kappa_ij ||R_j - R_i R_ij||_F^2
//                           + tau_ij ||t_j - t_i - R_i t_ij||^2,
// with SE-Sync's scalar weights from each g2o information matrix (2D:
// kappa = I_33, tau = 2 / tr(I_t^-1); 3D: kappa = 3 / (2 tr(I_R^-1)),
// tau = 3 / tr(I_t^-1), I_t and I_R the translation and rotation blocks over
// g2o's error). Measured rotations are those of the file's unit quaternions
// (the reader renormalizes), so ||R_i R_ij||_F^2 = d exactly; or, to
// reproduce SE-Sync's numbers, Eigen's matrix of the raw quaternion (see
// SeSyncPrintedObjective).
//
// Relaxation. X = [t_1 Y_1 ... t_n Y_n] (r x (d + 1) n) with Y_i in
// St(d, r) and t_i in R^r, and F(X) = tr(X M X^T), M the sparse (d + 1) n
// square data matrix. Each rank is minimized by a Riemannian trust region on
// the rotations with the translations eliminated (docs/THEORY.md 8.2,
// src/pgo/riemannian_trust_region.h: exact Hessian, truncated CG, one
// preconditioner factorization for the whole staircase), or, for
// comparison, by Ceres's Levenberg-Marquardt on the residuals of
// lieslam/factors/lifted_rotation_factor.h and lifted_translation_factor.h
// (t_1 held: the translation gauge). At its critical point,
//   Lambda_i = sym(Y_i^T (X M)_{Y_i}),  S = M - blockdiag(Lambda) (zero on
//   the translation coordinates),
// (X M from the edge residuals, which do not cancel) and tr(Lambda) = F(X).
// S >= -eta I certifies that X solves the relaxation
// and tr(Lambda) is the optimal value of the semidefinite program, a lower
// bound F_SDP on F over SE(d)^n (positive semidefiniteness of the full S
// is equivalent to that of SE-Sync's translation-eliminated S, its Schur
// complement). The test: a sparse Cholesky factorization of S + eta I
// succeeds. lambda_min(S) is then the eigenvalue nearest -eta by shift-and-
// invert Lanczos (Spectra) on that factor; otherwise the smallest by plain
// Lanczos, whose eigenvector v gives the escape: [X; alpha v^T] retracted
// blockwise, alpha halved until F decreases, and the solve at rank r + 1.
//
// Rounding: the top d rows of U^T Y (Y Y^T = U Sigma^2 U^T), flipped if fewer
// than half its blocks have positive determinant, each block projected onto
// SO(d), then the translations solved with the rotations fixed (the
// trust region's factor of the tau-Laplacian).
#ifndef LIESLAM_PGO_CERTIFICATION_H_
#define LIESLAM_PGO_CERTIFICATION_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "lieslam/io/g2o.h"
#include "lieslam/io/g2o_lie.h"
#include "lieslam/pgo/pose_graph.h"

namespace lieslam {

// One pose-pose edge i -> j (pose indices) of the isotropic problem; d x d
// and d entries of the 3 x 3 / 3-vector used.
struct IsotropicEdge {
  int i = 0;
  int j = 0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double kappa = 0.0;
  double tau = 0.0;
};

// How an SE3 edge's quaternion q = s u (u unit) becomes its measured
// rotation: R(u), or SE-Sync's Eigen matrix of q, which is
// s^2 R(u) + (1 - s^2) I (not a rotation when s != 1).
enum class MeasuredRotation { kUnitQuaternion, kRawQuaternion };

// Poses of the isotropic problem: R_i (d x d block of a 3 x 3) and t_i.
struct IsotropicPoses {
  std::vector<Eigen::Matrix3d> rotations;
  std::vector<Eigen::Vector3d> translations;
};

struct IsotropicGraph {
  std::string path;
  int dim = 3;
  // Pose index -> index into the G2oGraph's vertices.
  std::vector<int> vertex_of_pose;
  std::vector<IsotropicEdge> edges;
  // The file's vertices (identity and zero where it has none).
  IsotropicPoses file_poses;
  MeasuredRotation rotations = MeasuredRotation::kUnitQuaternion;
  // Edges whose information is far from the isotropic one: a rotation or
  // translation block with condition number above kAnisotropyLimit, or a
  // rotation-translation coupling above 1/kAnisotropyLimit of the blocks.
  int anisotropic_edges = 0;
};
constexpr double kAnisotropyLimit = 10.0;

// SE-Sync's weights of one EDGE_SE2 or EDGE_SE3:QUAT (formulas above), from
// its information's rotation and translation blocks alone. Throws InputError
// ("FILE:LINE: what") when a block is not positive definite.
struct IsotropicWeights {
  double kappa = 0.0;
  double tau = 0.0;
};
IsotropicWeights IsotropicWeightsOf(const G2oEdge& edge,
                                    const std::string& path);

// SE-Sync's weights as a g2o information matrix (over g2o's error,
// translation first) under `semantics`, so that pgo's objective is F to
// second order. pgo's cost is chi2 / 2, chi2 = sum e^T Lambda e over
// lieslam's error e = [phi; rho] of Log(T_j^-1 T_i Z) (docs/CONVENTIONS.md
// "g2o information"); this matrix makes Lambda = diag(2 kappa I, tau I).
// With theta = |phi|, exactly,
//   ||R_j - R_i R_ij||_F^2 = ||I - Exp(phi)||_F^2 = 4 (1 - cos theta)
//                          = sinc^2(theta / 2) 2 theta^2,
//   ||t_j - t_i - R_i t_ij|| = |J rho|, J the left Jacobian of the rotation
//   (2D: V), whose singular values lie in [sinc(theta / 2), 1],
// so sinc^2(theta / 2) chi2_ij <= F_ij <= chi2_ij edge by edge (the
// right-invariant error has the same chi2), and over the graph
// s chi2 <= F <= chi2 with s the smallest sinc^2(theta_ij / 2) at those
// poses (s >= 1 - theta_max^2 / 12). Hence the optima satisfy
// F* <= chi2* = 2 cost* <= F* / s(argmin F). The matrix: 2D diag(tau, tau,
// 2 kappa); 3D diag(tau I, 8 kappa I) for kG2o (whose rotation block is over
// the quaternion's vector part, phi / 2) or diag(tau I, 2 kappa I) for kLie.
Eigen::MatrixXd IsotropicInformation(G2oEdgeType type,
                                     const IsotropicWeights& weights,
                                     InformationSemantics semantics);

// Replaces every edge's information by IsotropicInformation of its weights.
// Throws InputError for a block that is not positive definite and for edges
// other than EDGE_SE2 and EDGE_SE3:QUAT (SE-Sync has weights for no others).
void UseIsotropicInformation(InformationSemantics semantics, G2oGraph* graph);

// The isotropic problem of a pose graph. Throws InputError ("FILE:LINE:
// what") for point landmarks, priors, a mix of 2D and 3D poses, an
// information block that is not positive definite, and a graph whose poses
// are not connected by its edges; std::invalid_argument for a graph without
// edges.
IsotropicGraph IsotropicGraphFromG2o(
    const G2oGraph& graph,
    MeasuredRotation rotations = MeasuredRotation::kUnitQuaternion);

// F of `poses` (docs above).
double IsotropicObjective(const IsotropicGraph& graph,
                          const IsotropicPoses& poses);

// F as SE-Sync prints it: its data matrix takes ||R_i R_ij||_F^2 as d, so it
// is IsotropicObjective minus sum kappa (||R_ij||_F^2 - d), a constant on
// SO(d)^n (and on St(d, r)^n: ||Y_i R_ij||_F^2 = ||R_ij||_F^2), nonzero only
// for kRawQuaternion graphs with quaternions not of unit norm.
double SeSyncPrintedObjective(const IsotropicGraph& graph,
                              const IsotropicPoses& poses);

// How each rank of the staircase is minimized: the Riemannian trust region
// with the exact Hessian (docs/THEORY.md 8.2), or Ceres's Levenberg-
// Marquardt on the lifted residuals (Gauss-Newton's J^T J: no curvature
// term), kept for comparison.
enum class StaircaseSolver { kTrustRegion, kLevenbergMarquardt };

struct CertifyOptions {
  // SE-Sync's default first rank; the staircase stops at max_rank.
  int initial_rank = 5;
  int max_rank = 10;
  // Certificate tolerance on lambda_min(S), in the units of the weights.
  double eta = 1e-5;
  // Wall-time limit of the staircase (s).
  double max_seconds = 600.0;
  int threads = 1;
  StaircaseSolver solver = StaircaseSolver::kTrustRegion;
  // The trust region stops each rank at ||grad f|| <= gradient_tolerance *
  // max(1, ||grad f|| at the rank's start) (src/pgo/riemannian_trust_region.h).
  // Measured on the eight benchmark graphs: 1e-6 gives F within 1e-13
  // (relative) of the 1e-7 solve's, 1e-5 within 1.3e-11, and lambda_min(S)
  // at -1e-13 or closer to zero for both; 1e-6 costs parking-garage, the
  // slowest, 200 CG iterations against 236 (1e-7) and 181 (1e-5).
  double gradient_tolerance = 1e-6;
  // OptimizeG2oCertified: also solve pgo's objective from pgo's own start
  // and compare the optima (a second full solve).
  bool solve_from_pgo_start = false;
  // The graph's measured rotations, for OptimizeG2oCertified.
  MeasuredRotation rotations = MeasuredRotation::kUnitQuaternion;
};

struct CertificationResult {
  bool certified = false;
  // The staircase stopped at max_rank or max_seconds before certifying.
  bool hit_limit = false;
  int rank = 0;           // the rank of the last solve
  int rank_increases = 0;
  double lambda_min = 0.0;
  double f_relaxed = 0.0;  // F(X) at the last rank
  double f_sdp = 0.0;      // tr(Lambda)
  double f_rounded = 0.0;  // F of the rounded poses
  // (f_rounded - f_sdp) / GapScale: the rounded poses' suboptimality bound.
  double relative_gap = 0.0;
  IsotropicPoses rounded;
  // The last rank's solution X, r x (d + 1) n (column layout above).
  Eigen::MatrixXd lifted;
  // lambda_min(S) at each rank solved, in order.
  std::vector<double> lambda_min_per_rank;
  // The staircase's work over all ranks: outer steps (trust-region steps or
  // Ceres iterations), Hessian-vector products of the truncated CG (trust
  // region only), and sparse Cholesky factorizations (the trust region's
  // preconditioner, one per staircase; Ceres's J^T J, one per iteration).
  int iterations = 0;
  int cg_iterations = 0;
  int factorizations = 0;
  double staircase_seconds = 0.0;
  double eigenvalue_seconds = 0.0;
  double rounding_seconds = 0.0;
};

// The staircase from `start`'s rotations (d x d, lifted as [R_i; 0]; its
// translations are not used: the best ones for those rotations are). Throws
// std::invalid_argument for bad options.
CertificationResult Certify(const IsotropicGraph& graph,
                            const IsotropicPoses& start,
                            const CertifyOptions& options);

// SE-Sync's chordal initialization in the isotropic weights: the rotations
// minimizing sum kappa ||R_j - R_i R_ij||_F^2 over d x d matrices (R_1 = I;
// a sparse Cholesky solve of the connection Laplacian), each projected onto
// SO(d); translations zero (Certify eliminates them: each rank starts from
// the best translations for its rotations). Throws std::runtime_error when
// the Laplacian is singular (a graph whose rotations the edges do not fix).
IsotropicPoses ChordalStart(const IsotropicGraph& graph);

// Writes `poses` into the pose vertices of `graph` (g2o's layouts).
void StorePoses(const IsotropicGraph& isotropic, const IsotropicPoses& poses,
                G2oGraph* graph);

// The denominator of relative gaps: |F_SDP|, but at least 1e-10 of the
// graph's total weight W = sum(kappa + tau). F_SDP of a graph solved to zero
// residual is rounding of either sign (measured 3e-18 W on an exact ring);
// real graphs have F_SDP far above 1e-10 W (parking-garage, the lowest:
// F_SDP 1.26 at W = 1.3e4).
double GapScale(const IsotropicGraph& graph, double f_sdp);

// Vertices whose F is within this relative distance of the certified bound
// are reported globally optimal.
constexpr double kOptimalRelativeGap = 1e-6;

// `lieslam certify FILE`: the staircase from the chordal start, and the
// file's own vertices measured against its bound.
struct VertexCertificate {
  CertificationResult staircase;
  double chordal_seconds = 0.0;
  double f_vertices = 0.0;
  // (f_vertices - f_sdp) / GapScale.
  double vertices_gap = 0.0;
  // The staircase certified and vertices_gap <= kOptimalRelativeGap.
  bool vertices_optimal = false;
};
VertexCertificate CertifyVertices(const IsotropicGraph& graph,
                                  const CertifyOptions& options);

// `lieslam pgo --certify`: the staircase from the chordal start, rounding,
// then `options`' own objective solved from the rounded poses (refined) and,
// with certify.solve_from_pgo_start, also from pgo's usual start (its
// chordal initialization) for comparison.
struct CertifiedPoseGraph {
  VertexCertificate certificate;
  PoseGraphSummary refined;
  // With solve_from_pgo_start only.
  PoseGraphSummary from_pgo_start;
  double refinement_seconds = 0.0;
  // Both solves end at the same cost (lieslam/solver/multi_start.h
  // ReachesOptimum); false without solve_from_pgo_start.
  bool same_optimum = false;
};
// The refined graph goes to *optimized. Throws as IsotropicGraphFromG2o and
// OptimizeG2o.
CertifiedPoseGraph OptimizeG2oCertified(const G2oGraph& graph,
                                        const PoseGraphOptions& options,
                                        const CertifyOptions& certify,
                                        G2oGraph* optimized);

// lambda_min(S) at lifted poses X (r x (d + 1) n) as Certify computes it
// (sparse Cholesky of S + eta I, then Lanczos); *certified tells whether the
// factorization succeeded.
double MinimumEigenvalue(const IsotropicGraph& graph, const Eigen::MatrixXd& x,
                         double eta, bool* certified);

// For the tests: the dense S at X and its Lambda's trace.
Eigen::MatrixXd DenseCertificateMatrix(const IsotropicGraph& graph,
                                       const Eigen::MatrixXd& x,
                                       double* trace_lambda);

}  // namespace lieslam

#endif  // LIESLAM_PGO_CERTIFICATION_H_
