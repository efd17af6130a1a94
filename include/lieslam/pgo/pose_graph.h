// Pose-graph optimization of g2o files (2D and 3D poses, priors and point
// landmarks) on Ceres, with analytic relative-pose factors for left or right
// perturbation (include/lieslam/factors/relative_pose_factor.h) or their autodiff twins.
//
// The g2o information is converted once, here, to lieslam's tangent order
// and residual (docs/CONVENTIONS.md "g2o information"). The gauge is the FIX
// vertices; without FIX lines the lowest-id pose is held constant (unless
// priors anchor its component). Every component of the graph must be
// anchored, or fix_each_component holds the lowest-id pose of each constant.
#ifndef LIESLAM_PGO_POSE_GRAPH_H_
#define LIESLAM_PGO_POSE_GRAPH_H_

#include <ceres/crs_matrix.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <ceres/types.h>

#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lieslam/factors/relative_pose_factor.h"
#include "lieslam/io/g2o.h"
#include "lieslam/io/g2o_lie.h"
#include "lieslam/lie/manifold.h"
#include "lieslam/pgo/gnc.h"
#include "lieslam/solver/init_strategy.h"
#include "lieslam/solver/multi_start.h"
#include "lieslam/solver/robust_loss.h"
#include "lieslam/solver/solve.h"

namespace lieslam {

// The starts a pose graph takes (lieslam/solver/init_strategy.h): kFile, the
// file's vertices (chordal when the file has none); kSpanningTree,
// measurements chained outward from the gauge; kChordal,
// lieslam/pgo/chordal_initialization.h; kCompare (OptimizeG2o only), solve from
// each available one and keep the lowest final cost.
constexpr std::initializer_list<InitStrategy> kPoseGraphStarts = {
    InitStrategy::kFile, InitStrategy::kSpanningTree, InitStrategy::kChordal,
    InitStrategy::kCompare};
enum class TrajectoryFormat { kTum, kKitti };

// Trust-region and linear-solver settings of pose-graph solves. The defaults
// are the measured choice (docs/notebook/2026-12-13-pose-graph-performance.md "Solver choices": fewest
// factorizations to the same optimum on every bundled file); `lieslam
// bench-pgo --bench_mode=strategies` measures the alternatives.
struct PoseGraphSolverSettings {
  // Levenberg-Marquardt's damping is diag(J^T J) / radius: from chordal
  // (or any start within the basin) a large initial radius takes
  // Gauss-Newton steps at once, and a rejected step still shrinks it.
  double initial_trust_region_radius = 1e8;
  bool jacobi_scaling = true;
  bool nonmonotonic_steps = false;
  ceres::LinearSolverType linear_solver = ceres::SPARSE_NORMAL_CHOLESKY;
  ceres::PreconditionerType preconditioner = ceres::JACOBI;
  // Let CHOLMOD order the scalar normal equations (with a postordering)
  // instead of Ceres's block AMD ordering.
  bool use_postordering = false;
  // Eliminate the blocks in METIS nested-dissection order of the block graph
  // (handed to Ceres as one group per block) instead of Ceres's block AMD
  // ordering. Off: no faster on the bundled graphs once CHOLMOD runs on
  // OpenBLAS (docs/notebook/2026-12-13-factorization-blas.md, "Factorization").
  bool metis_ordering = false;
  // The sparse Cholesky of SPARSE_NORMAL_CHOLESKY; unset: CHOLMOD's
  // supernodal one from kSupernodalFromMultiplyAdds estimated multiply-adds
  // (lieslam/solver/solve.h), Eigen's simplicial one below (CHOLMOD's
  // always with use_postordering, an option of CHOLMOD's ordering).
  std::optional<ceres::SparseLinearAlgebraLibraryType> sparse_library;
};

// The frame of a vertex's marginal covariance: kTangent, the tangent of the
// chosen perturbation (rotation first; a point's own coordinates);
// kPhysical, the pose axes of lieslam/lie/pose_axes.h (attitude about the
// body axes, position along the world axes), which do not depend on the
// perturbation.
enum class MarginalsFrame { kTangent, kPhysical };

// The marginal covariance of one vertex at the solution. A held vertex (the
// gauge) is known exactly: its covariance is zero.
struct VertexCovariance {
  int id = 0;
  G2oVertexType type = G2oVertexType::kSE2;
  bool held = false;
  Eigen::MatrixXd covariance;
};

// What each edge is weighed by: kFile, its information matrix (as
// PoseGraphOptions::information reads it); kIsotropic, SE-Sync's isotropic
// weights from its rotation and translation blocks, as the g2o matrix of
// UseIsotropicInformation (lieslam/pgo/certification.h), so that chi2 is the
// certificate's F to second order.
enum class InformationWeights { kFile, kIsotropic };

struct PoseGraphOptions {
  Perturbation perturbation = Perturbation::kRight;
  InvariantError error = InvariantError::kLeft;
  // max_iterations 0: only evaluate the cost at the initial estimate.
  SolveOptions solve;
  PoseGraphSolverSettings settings;
  RobustLoss robust = RobustLoss::kNone;
  double robust_width = 1.0;
  // Graduated non-convexity (lieslam/pgo/gnc.h) instead of `robust`, which
  // must then be kNone.
  std::optional<GncOptions> gnc;
  // The inlier thresholds c^2 of the edge outcomes (and of GNC): this
  // quantile of the chi-squared distribution of each edge's dimension.
  double inlier_probability = 0.99;
  // One of kPoseGraphStarts; unset: chordal, or the file's vertices when
  // solve.max_iterations is 0 (evaluating the cost of the file's estimate),
  // or with GNC and known inliers the spanning tree of the known inliers
  // (the outliers are in every other start).
  std::optional<InitStrategy> initialization;
  InformationSemantics information = InformationSemantics::kG2o;
  // Applied by OptimizeG2o, which writes the file's matrices back into the
  // optimized graph: the weights change the objective, not the file.
  InformationWeights weights = InformationWeights::kFile;
  bool autodiff = false;
  bool fix_each_component = false;
  // One line per solver iteration on stdout.
  bool progress = false;
  G2oReadOptions read;
  // Compute every vertex's marginal covariance at the solution, in this
  // frame (lieslam/solver/marginals.h).
  std::optional<MarginalsFrame> marginals;
};

// Odometry: a relative-pose edge (EDGE_SE2, EDGE_SE3:QUAT) between poses
// with consecutive ids; a loop closure: one between distinct poses whose ids
// are not consecutive.
bool IsOdometry(const G2oEdge& edge);
bool IsLoopClosure(const G2oEdge& edge);

// The start that `options` ask for (resolving an unset initialization).
InitStrategy RequestedStart(const PoseGraphOptions& options);

struct PoseGraphSummary {
  // (tag, count) in order of first appearance.
  std::vector<std::pair<std::string, int>> vertex_counts;
  std::vector<std::pair<std::string, int>> edge_counts;
  int num_vertices = 0;
  int num_edges = 0;
  int num_landmarks = 0;
  // Gauge, initialization and reader warnings, one line each.
  std::vector<std::string> notes;
  // The solve; chi2 = 2 cost. converged also when max_iterations = 0 asked
  // for the cost only (nothing to converge; termination then says so).
  SolveReport solve;
  // The initialization used and the time it took (0 for the file's).
  InitStrategy initialization = InitStrategy::kFile;
  double init_time = 0;
  // --init=compare: every strategy solved, in order; empty otherwise.
  std::vector<StartRun> comparison;
  // options.marginals: one per vertex, in file order, and their time (s);
  // or, when the graph's information is singular, no marginals and the
  // reason (the solve and its outputs are still valid).
  std::vector<VertexCovariance> marginals;
  double marginals_time = 0;
  std::string marginals_error;
  // One per edge, in file order, at the solution.
  std::vector<EdgeOutcome> edges;
  // options.gnc: the graduated solve (summary.solve is then the final solve
  // over the inliers, from GNC's estimate).
  std::optional<GncReport> gnc;
};

// A g2o graph turned into a Ceres problem; Optimize() writes the estimates
// back into graph().
class PoseGraph {
 public:
  // Throws InputError for a graph that is not connected to the gauge or
  // whose information cannot be converted, std::invalid_argument for
  // InitStrategy::kCompare, a strategy not in kPoseGraphStarts, GNC with a
  // robust loss or a known-inlier index outside the edges.
  PoseGraph(G2oGraph graph, const PoseGraphOptions& options);
  ~PoseGraph();
  PoseGraph(const PoseGraph&) = delete;
  PoseGraph& operator=(const PoseGraph&) = delete;

  PoseGraphSummary Optimize();
  const G2oGraph& graph() const { return graph_; }
  // The Jacobian of the whitened residuals with respect to the tangent
  // spaces of the variable vertices (columns in vertex order, constant
  // vertices left out) at the current estimate (after Optimize(), the
  // solution): the system whose factorization the benchmark times.
  ceres::CRSMatrix Jacobian() const;
  // Every vertex's marginal covariance at the current estimate (after
  // Optimize(), the solution), in file order. Throws
  // SingularInformationError (lieslam/solver/marginals.h) for a graph whose
  // information is singular.
  std::vector<VertexCovariance> VertexCovariances(MarginalsFrame frame) const;
  // The Ceres problem and vertex `index`'s parameter block (file order), for
  // benchmarks and tests that drive Ceres directly.
  ceres::Problem& problem();
  double* vertex_block(int index);

 private:
  struct Impl;
  // The solve's settings for `problem` (one of this graph's).
  ceres::Solver::Options SolverOptions(int max_iterations,
                                       const ceres::Problem& problem) const;
  // settings.sparse_library, or the one the factor's estimated size picks.
  ceres::SparseLinearAlgebraLibraryType SparseLibrary() const;
  // The squared whitened residual of every edge at the current estimate.
  std::vector<double> EdgeChi2() const;
  // A problem over the edges with a positive weight, each scaled by it.
  std::unique_ptr<ceres::Problem> WeightedProblem() const;
  // GNC from the current estimate, then the solve over its inliers.
  void OptimizeGnc(PoseGraphSummary* summary);
  // The edges' outcomes for their squared residuals `chi2` (EdgeChi2).
  std::vector<EdgeOutcome> EdgeOutcomes(const std::vector<double>& chi2) const;
  G2oGraph graph_;
  PoseGraphOptions options_;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> notes_;
  InitStrategy initialization_used_ = InitStrategy::kFile;
  double init_time_ = 0;
};

// Reads `path`, optimizes, and returns the summary; the optimized graph is
// stored in *optimized. With InformationWeights::kIsotropic every edge must
// be EDGE_SE2 or EDGE_SE3:QUAT (InputError otherwise); with kFile, a graph
// read with options.read.accept_block_positive_definite is refused here if
// an edge's matrix is not positive definite
// (RequirePositiveDefiniteInformation). With InitStrategy::kCompare it solves
// from the file's vertices (if the file has any), the spanning tree and
// chordal, in that order, and returns the solve with the lowest final cost (the
// first of equal ones), with every solve listed in summary.comparison.
PoseGraphSummary OptimizeG2o(const std::string& path,
                             const PoseGraphOptions& options,
                             G2oGraph* optimized);
// The same for a graph already read, with the reader's warnings.
PoseGraphSummary OptimizeG2o(G2oGraph graph, const PoseGraphOptions& options,
                             G2oGraph* optimized,
                             const std::vector<std::string>& warnings = {});

// The summary as printed by `lieslam pgo`, one line per item.
std::vector<std::string> SummaryLines(const PoseGraphSummary& summary);

// Writes summary.marginals as CSV (atomically): a comment line with the
// frame and `status`, the header "id,tag,dimension,held,c_0_0,c_0_1,...",
// the upper triangle row by row for the largest vertex dimension of the
// graph, and one row per vertex (a smaller vertex fills the columns c_r_c of
// its own dimension and leaves the others empty), every number to 17
// significant digits.
void WriteVertexCovariances(const std::vector<VertexCovariance>& marginals,
                            MarginalsFrame frame, Perturbation perturbation,
                            const std::string& path, const std::string& status);

// "converged: yes (TERMINATION: message)" or "converged: no (...)", the
// line that SummaryLines prints and the writers put in their files.
std::string ConvergenceLine(const PoseGraphSummary& summary);

// Atomic writers (temporary file + rename). A non-empty `status` (one line,
// ConvergenceLine) is written first as a '#' comment, which g2o readers and
// TUM tools skip; KITTI files have no comment syntax and omit it.
// With `edges` (a robust solve's outcomes, one per edge) the edges that are
// not inliers are left out or, with keep_rejected, written as "# " comments.
void WriteG2oFile(const G2oGraph& graph, const std::string& path,
                  const std::string& status,
                  const std::vector<EdgeOutcome>& edges = {},
                  bool keep_rejected = false);
// The edge outcomes as CSV (atomically): a comment line with `status`, the
// header "index,from,to,tag,chi2,threshold,weight,inlier,known" and one row
// per edge (a prior leaves `to` empty), numbers to 17 significant digits.
void WriteEdgeReport(const G2oGraph& graph,
                     const std::vector<EdgeOutcome>& edges,
                     const std::string& path, const std::string& status);
// TUM: "id x y z qx qy qz qw" (the vertex id stands in for the time stamp);
// KITTI: the 3x4 matrix [C t] row-major. Poses sorted by id; 2D poses get
// z = 0 and a rotation about z.
void WriteTrajectory(const G2oGraph& graph, const std::string& path,
                     TrajectoryFormat format, const std::string& status);

}  // namespace lieslam

#endif  // LIESLAM_PGO_POSE_GRAPH_H_
