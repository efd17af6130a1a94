#include "lieslam/pgo/pose_graph.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>

#include "lieslam/io/g2o_lie.h"
#include "lieslam/io/input_error.h"
#include "lieslam/lie/pose_axes.h"
#include "lieslam/lie/se2.h"
#include "lieslam/lie/se3.h"
#include "lieslam/pgo/chordal_initialization.h"
#include "lieslam/solver/blas.h"
#include "lieslam/solver/chi_squared.h"
#include "lieslam/solver/marginals.h"
#include "lieslam/solver/timing.h"
#include "src/pgo/disjoint_sets.h"
#include "src/pgo/edge_costs.h"
#include "src/pgo/metis_ordering.h"
#include "src/pgo/spanning_tree.h"

namespace lieslam {
namespace {

// Solver stopping tolerances, tighter than Ceres's defaults (1e-6, 1e-10,
// 1e-8) so that runs that differ only in the perturbation or in analytic vs
// autodiff Jacobians stop at the same minimum to well below 1e-6 relative
// in cost. The relative cost change 1e-10 (not 1e-12) spares the last
// factorization on sphere2500 and parking-garage, whose last steps change
// the cost by 5e-12 and 4e-11 relative; the final costs rise by at most 5e-11
// relative on the bundled files (docs/notebook/2026-12-13-pose-graph-performance.md,
// "Solver choices").
constexpr double kFunctionTolerance = 1e-10;
constexpr double kGradientTolerance = 1e-12;
constexpr double kParameterTolerance = 1e-12;

class ProgressPrinter final : public ceres::IterationCallback {
 public:
  ceres::CallbackReturnType operator()(
      const ceres::IterationSummary& s) override {
    std::printf(
        "iteration %3d  cost %.10e  change %+.3e  |gradient| %.3e  |step| "
        "%.3e  radius %.3e  %s  %.3f s\n",
        s.iteration, s.cost, s.cost_change, s.gradient_max_norm, s.step_norm,
        s.trust_region_radius, s.step_is_successful ? "accepted" : "rejected",
        s.cumulative_time_in_seconds);
    std::fflush(stdout);
    return ceres::SOLVER_CONTINUE;
  }
};

// rho(s) = w s: the edge's squared residual scaled by its GNC weight, which
// the solve reads through the pointer (Ceres then scales the residual and
// its Jacobian by sqrt(w)).
class WeightLoss final : public ceres::LossFunction {
 public:
  explicit WeightLoss(const double* weight) : weight_(weight) {}
  void Evaluate(double s, double rho[3]) const override {
    rho[0] = *weight_ * s;
    rho[1] = *weight_;
    rho[2] = 0;
  }

 private:
  const double* weight_;
};

}  // namespace

struct PoseGraph::Impl {
  std::map<int, int> index_of_id;  // vertex id -> index into graph.vertices
  std::vector<size_t> offset;      // index -> offset into parameters
  std::vector<double> parameters;
  std::unique_ptr<ceres::Manifold> se2_manifold;
  std::unique_ptr<ceres::Manifold> se3_manifold;
  std::unique_ptr<ceres::LossFunction> loss;
  // Per edge: its cost, its vertices' blocks, and with GNC its weight and
  // the loss that applies it (the problems do not own them).
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  std::vector<std::vector<double*>> edge_blocks;
  std::vector<double> weights;
  std::vector<std::unique_ptr<WeightLoss>> weight_losses;
  std::vector<bool> known;  // GNC's known inliers
  // Per edge: its inlier bound c^2 at options.inlier_probability.
  std::vector<double> thresholds;
  std::unique_ptr<ceres::Problem> problem;
  std::vector<bool> constant;
  // CholeskyFactorMultiplyAdds of the normal equations, once needed.
  std::optional<double> factor_multiply_adds;

  double* Block(int index) { return parameters.data() + offset[index]; }
  ceres::LossFunction* EdgeLoss(size_t e) const {
    return weight_losses.empty() ? loss.get() : weight_losses[e].get();
  }
};

namespace {

// The pairs of vertex indices that share an edge.
std::vector<std::pair<int, int>> BlockCouplings(
    const G2oGraph& graph, const std::map<int, int>& index_of_id) {
  std::vector<std::pair<int, int>> couplings;
  for (const G2oEdge& e : graph.edges) {
    for (size_t a = 0; a < e.vertices.size(); ++a) {
      for (size_t b = a + 1; b < e.vertices.size(); ++b) {
        couplings.emplace_back(index_of_id.at(e.vertices[a]),
                               index_of_id.at(e.vertices[b]));
      }
    }
  }
  return couplings;
}

// METIS nested-dissection order of the vertices' blocks (src/pgo/metis_ordering.h)
// as a Ceres ordering of one group per block, or null (Ceres's own ordering)
// if METIS fails. blocks[i] is vertex i's parameter block.
std::shared_ptr<ceres::ParameterBlockOrdering> MetisBlockOrdering(
    const G2oGraph& graph, const std::map<int, int>& index_of_id,
    const std::vector<double*>& blocks, const ceres::Problem& problem) {
  const std::vector<int> order = MetisOrdering(
      static_cast<int>(blocks.size()), BlockCouplings(graph, index_of_id));
  if (order.empty()) return nullptr;
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (size_t rank = 0; rank < order.size(); ++rank) {
    double* block = blocks[order[rank]];
    if (problem.HasParameterBlock(block)) {
      ordering->AddElementToGroup(block, static_cast<int>(rank));
    }
  }
  return ordering;
}

// Solves `problem`, with one progress line per iteration when asked, until
// `should_stop` (if set) says so; throws std::runtime_error naming `path`
// when the solver fails.
SolveReport SolveProblem(ceres::Solver::Options solver_options, bool progress,
                         const std::function<bool()>& should_stop,
                         ceres::Problem* problem, const std::string& path) {
  ProgressPrinter printer;
  if (progress) solver_options.callbacks.push_back(&printer);
  StopCallback stop(should_stop);
  if (should_stop) solver_options.callbacks.push_back(&stop);
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver_options, problem, &ceres_summary);
  if (!ceres_summary.IsSolutionUsable() ||
      !std::isfinite(ceres_summary.final_cost)) {
    throw std::runtime_error(path + ": solver failed: " + ceres_summary.message);
  }
  return ReportFromSummary(ceres_summary);
}

// Degrees of freedom of a vertex: its tangent's dimension.
int TangentDimension(G2oVertexType type) {
  switch (type) {
    case G2oVertexType::kSE2:
      return 3;
    case G2oVertexType::kSE3Quat:
      return 6;
    case G2oVertexType::kXY:
      return 2;
    case G2oVertexType::kTrackXYZ:
      return 3;
  }
  return 0;
}

// First line at which vertex `index` appears: its VERTEX line or, for files
// without vertex lines, the first edge naming it.
int FirstLineOf(const G2oGraph& graph, int index) {
  const G2oVertex& v = graph.vertices[index];
  if (v.line > 0) return v.line;
  for (const G2oEdge& e : graph.edges) {
    if (std::find(e.vertices.begin(), e.vertices.end(), v.id) !=
        e.vertices.end()) {
      return e.line;
    }
  }
  return 0;
}

}  // namespace

PoseGraph::PoseGraph(G2oGraph graph, const PoseGraphOptions& options)
    : graph_(std::move(graph)),
      options_(options),
      impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const int n = static_cast<int>(graph_.vertices.size());
  for (int i = 0; i < n; ++i) m.index_of_id[graph_.vertices[i].id] = i;
  const auto index = [&m](int id) { return m.index_of_id.at(id); };

  // Components, anchors and the gauge.
  DisjointSets sets(n);
  std::vector<bool> anchored_root(n, false);
  for (const G2oEdge& e : graph_.edges) {
    if (e.vertices.size() == 2)
      sets.Join(index(e.vertices[0]), index(e.vertices[1]));
  }
  m.constant.assign(n, false);
  for (const int id : graph_.fixed) m.constant[index(id)] = true;
  // Components (by root) that a prior anchors.
  std::vector<bool> prior_root(n, false);
  for (const G2oEdge& e : graph_.edges) {
    if (e.vertices.size() == 1)
      prior_root[sets.Find(index(e.vertices[0]))] = true;
  }
  const auto has_prior = [&](int root) { return prior_root[root]; };
  int lowest_pose = -1;
  for (int i = 0; i < n; ++i) {
    if (IsPose(graph_.vertices[i].type) &&
        (lowest_pose < 0 ||
         graph_.vertices[i].id < graph_.vertices[lowest_pose].id)) {
      lowest_pose = i;
    }
  }
  if (graph_.fixed.empty() && lowest_pose >= 0) {
    if (has_prior(sets.Find(lowest_pose))) {
      notes_.push_back("gauge: no FIX line; priors anchor the graph");
    } else {
      m.constant[lowest_pose] = true;
      notes_.push_back("gauge: no FIX line; holding the lowest-id pose " +
                       std::to_string(graph_.vertices[lowest_pose].id) +
                       " constant");
    }
  } else if (!graph_.fixed.empty()) {
    notes_.push_back("gauge: " + std::to_string(graph_.fixed.size()) +
                     " FIX vertex(es)");
  }
  for (int i = 0; i < n; ++i) {
    if (m.constant[i]) anchored_root[sets.Find(i)] = true;
  }
  // Unanchored components, each named by its lowest-id vertex (poses first).
  std::map<int, std::vector<int>> members;
  for (int i = 0; i < n; ++i) members[sets.Find(i)].push_back(i);
  std::vector<int> unanchored;
  for (const auto& [root, vertices] : members) {
    if (!anchored_root[root] && !has_prior(root)) unanchored.push_back(root);
  }
  const auto representative = [&](int root) {
    int best = -1;
    for (const int i : members[root]) {
      const bool pose = IsPose(graph_.vertices[i].type);
      if (best < 0 || (pose && !IsPose(graph_.vertices[best].type)) ||
          (pose == IsPose(graph_.vertices[best].type) &&
           graph_.vertices[i].id < graph_.vertices[best].id)) {
        best = i;
      }
    }
    return best;
  };
  if (!unanchored.empty() && !options_.fix_each_component) {
    std::string list;
    for (size_t k = 0; k < unanchored.size() && k < 5; ++k) {
      const int r = unanchored[k];
      list += (k ? ", " : "") + std::string("vertex ") +
              std::to_string(graph_.vertices[representative(r)].id) + " (" +
              std::to_string(members[r].size()) + " vertices)";
    }
    if (unanchored.size() > 5) list += ", ...";
    throw InputError(graph_.path,
                     FirstLineOf(graph_, representative(unanchored[0])),
                     "graph is not connected to the gauge: " +
                         std::to_string(members.size()) + " components, " +
                         std::to_string(unanchored.size()) +
                         " without a FIX vertex or prior: " + list +
                         " (--fix_each_component holds the lowest-id pose of "
                         "each constant)");
  }
  for (const int root : unanchored) {
    const int r = representative(root);
    m.constant[r] = true;
    notes_.push_back("gauge: component of " +
                     std::to_string(members[root].size()) +
                     " vertices not connected to the gauge; holding vertex " +
                     std::to_string(graph_.vertices[r].id) + " constant");
  }

  if (options_.gnc) {
    m.known.assign(graph_.edges.size(), false);
    for (size_t e = 0; e < graph_.edges.size(); ++e) {
      m.known[e] = options_.gnc->known == KnownInliers::kOdometry &&
                   IsOdometry(graph_.edges[e]);
    }
    for (const int e : options_.gnc->known_edges) {
      if (e < 0 || e >= static_cast<int>(graph_.edges.size())) {
        throw std::invalid_argument("PoseGraph: known inlier " +
                                    std::to_string(e) +
                                    " is not an edge index");
      }
      m.known[e] = true;
    }
  }

  // Initial estimate: the file's, chained outward from each component's
  // anchor by breadth-first search, or chordal (the default for files
  // without vertex lines).
  initialization_used_ = RequestedStart(options_);
  if (initialization_used_ == InitStrategy::kCompare ||
      std::find(kPoseGraphStarts.begin(), kPoseGraphStarts.end(),
                initialization_used_) == kPoseGraphStarts.end()) {
    throw std::invalid_argument(
        std::string("PoseGraph: start ") +
        InitStrategyName(initialization_used_) +
        (initialization_used_ == InitStrategy::kCompare
             ? " is handled by OptimizeG2o"
             : " is not one of a pose graph's"));
  }
  std::string reason;
  if (!graph_.has_vertex_lines) {
    reason = "no vertices in the file; ";
    if (initialization_used_ == InitStrategy::kFile) {
      initialization_used_ = InitStrategy::kChordal;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  if (initialization_used_ == InitStrategy::kSpanningTree) {
    std::vector<int> roots;
    for (int i = 0; i < n; ++i) {
      if (m.constant[i]) roots.push_back(i);
    }
    for (const auto& [root, vertices] : members) {
      roots.push_back(representative(root));
    }
    const bool any_known =
        std::find(m.known.begin(), m.known.end(), true) != m.known.end();
    if (any_known) {
      // GNC's start over the edges it trusts: the outliers would bend a
      // tree that passed through them.
      notes_.push_back("initialization: " + reason +
                       "spanning tree of the known inliers from the gauge");
      G2oGraph trusted = graph_;
      trusted.edges.clear();
      for (size_t e = 0; e < graph_.edges.size(); ++e) {
        if (m.known[e]) trusted.edges.push_back(graph_.edges[e]);
      }
      InitializeBySpanningTree(roots, m.index_of_id, &trusted);
      graph_.vertices = std::move(trusted.vertices);
    } else {
      notes_.push_back("initialization: " + reason +
                       "spanning tree from the gauge");
      InitializeBySpanningTree(roots, m.index_of_id, &graph_);
    }
  } else if (initialization_used_ == InitStrategy::kChordal) {
    notes_.push_back("initialization: " + reason +
                     "chordal (rotations, then translations)");
    InitializeChordal(m.constant, options_.information, &graph_, &notes_);
  }
  init_time_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();

  // Parameter blocks, in one array that never reallocates.
  m.offset.resize(n);
  size_t total = 0;
  for (int i = 0; i < n; ++i) {
    m.offset[i] = total;
    total += BlockSize(graph_.vertices[i].type);
  }
  m.parameters.resize(total);
  for (int i = 0; i < n; ++i) {
    const G2oVertex& v = graph_.vertices[i];
    switch (v.type) {
      case G2oVertexType::kSE2:
        SE2FromG2o(v.estimate).ToArray(m.Block(i));
        break;
      case G2oVertexType::kSE3Quat:
        SE3FromG2o(v.estimate).ToArray(m.Block(i));
        break;
      case G2oVertexType::kXY:
      case G2oVertexType::kTrackXYZ:
        std::copy(v.estimate.data(), v.estimate.data() + v.estimate.size(),
                  m.Block(i));
        break;
    }
  }
  if (options_.perturbation == Perturbation::kLeft) {
    m.se2_manifold = std::make_unique<LeftPerturbation<SE2d>>();
    m.se3_manifold = std::make_unique<LeftPerturbation<SE3d>>();
  } else {
    m.se2_manifold = std::make_unique<RightPerturbation<SE2d>>();
    m.se3_manifold = std::make_unique<RightPerturbation<SE3d>>();
  }
  if (options_.gnc && options_.robust != RobustLoss::kNone) {
    throw std::invalid_argument(
        std::string("PoseGraph: graduated non-convexity replaces the robust "
                    "loss; got both ") +
        GncSurrogateName(options_.gnc->surrogate) + " and " +
        RobustLossName(options_.robust));
  }
  m.loss = MakeRobustLoss(options_.robust, options_.robust_width);
  for (const G2oEdge& e : graph_.edges) {
    m.costs.emplace_back(MakeCostFunction(graph_, e, options_));
    std::vector<double*> blocks;
    for (const int id : e.vertices) blocks.push_back(m.Block(index(id)));
    m.edge_blocks.push_back(std::move(blocks));
  }
  if (options_.gnc) {
    m.weights.assign(graph_.edges.size(), 1.0);
    for (const double& w : m.weights) {
      m.weight_losses.push_back(std::make_unique<WeightLoss>(&w));
    }
  }
  // One quantile per residual dimension: the bisection is not cheap.
  std::map<int, double> threshold_of_dimension;
  for (const auto& cost : m.costs) {
    const int dimension = cost->num_residuals();
    auto it = threshold_of_dimension.find(dimension);
    if (it == threshold_of_dimension.end()) {
      it = threshold_of_dimension
               .emplace(dimension, ChiSquaredQuantile(
                                       dimension, options_.inlier_probability))
               .first;
    }
    m.thresholds.push_back(it->second);
  }
  m.problem = WeightedProblem();
}

std::unique_ptr<ceres::Problem> PoseGraph::WeightedProblem() const {
  Impl& m = *impl_;
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  auto problem = std::make_unique<ceres::Problem>(problem_options);
  for (size_t e = 0; e < m.costs.size(); ++e) {
    if (!m.weights.empty() && !(m.weights[e] > 0)) continue;
    problem->AddResidualBlock(m.costs[e].get(), m.EdgeLoss(e),
                              m.edge_blocks[e]);
  }
  for (size_t i = 0; i < graph_.vertices.size(); ++i) {
    double* block = m.Block(static_cast<int>(i));
    if (!problem->HasParameterBlock(block)) continue;
    switch (graph_.vertices[i].type) {
      case G2oVertexType::kSE2:
        problem->SetManifold(block, m.se2_manifold.get());
        break;
      case G2oVertexType::kSE3Quat:
        problem->SetManifold(block, m.se3_manifold.get());
        break;
      default:
        break;
    }
    if (m.constant[i]) problem->SetParameterBlockConstant(block);
  }
  return problem;
}

PoseGraph::~PoseGraph() = default;

ceres::Solver::Options PoseGraph::SolverOptions(
    int max_iterations, const ceres::Problem& problem) const {
  const PoseGraphSolverSettings& settings = options_.settings;
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = settings.linear_solver;
  solver_options.preconditioner_type = settings.preconditioner;
  solver_options.use_postordering = settings.use_postordering;
  solver_options.jacobi_scaling = settings.jacobi_scaling;
  solver_options.use_nonmonotonic_steps = settings.nonmonotonic_steps;
  solver_options.max_num_iterations = max_iterations;
  solver_options.num_threads = options_.solve.threads;
  solver_options.function_tolerance = kFunctionTolerance;
  solver_options.gradient_tolerance = kGradientTolerance;
  solver_options.parameter_tolerance = kParameterTolerance;
  solver_options.logging_type = ceres::SILENT;
  // Before SetTrustRegionStrategy, which sets its own radius for
  // kGaussNewton.
  solver_options.initial_trust_region_radius =
      settings.initial_trust_region_radius;
  SetTrustRegionStrategy(options_.solve.solver, &solver_options);
  if (settings.linear_solver == ceres::SPARSE_NORMAL_CHOLESKY) {
    solver_options.sparse_linear_algebra_library_type = SparseLibrary();
  }
  if (settings.metis_ordering &&
      settings.linear_solver == ceres::SPARSE_NORMAL_CHOLESKY) {
    Impl& m = *impl_;
    std::vector<double*> blocks(graph_.vertices.size());
    for (size_t i = 0; i < blocks.size(); ++i) {
      blocks[i] = m.Block(static_cast<int>(i));
    }
    solver_options.linear_solver_ordering =
        MetisBlockOrdering(graph_, m.index_of_id, blocks, problem);
  }
  // CHOLMOD's supernodal kernels run on OpenBLAS's threads when it is
  // loaded; --threads bounds them too (two OpenBLAS threads on a busy
  // 2-core machine are several times slower than one).
  SetBlasThreads(options_.solve.threads);
  return solver_options;
}

ceres::SparseLinearAlgebraLibraryType PoseGraph::SparseLibrary() const {
  const PoseGraphSolverSettings& settings = options_.settings;
  if (settings.sparse_library) return *settings.sparse_library;
  if (settings.use_postordering) return ceres::SUITE_SPARSE;
  Impl& m = *impl_;
  if (!m.factor_multiply_adds) {
    std::vector<int> block_sizes;
    block_sizes.reserve(graph_.vertices.size());
    for (const G2oVertex& v : graph_.vertices) {
      block_sizes.push_back(TangentDimension(v.type));
    }
    m.factor_multiply_adds = CholeskyFactorMultiplyAdds(
        block_sizes, BlockCouplings(graph_, m.index_of_id));
  }
  return *m.factor_multiply_adds >= kSupernodalFromMultiplyAdds
             ? ceres::SUITE_SPARSE
             : ceres::EIGEN_SPARSE;
}

PoseGraphSummary PoseGraph::Optimize() {
  Impl& m = *impl_;
  PoseGraphSummary summary;
  summary.notes = notes_;
  summary.initialization = initialization_used_;
  summary.init_time = init_time_;
  for (const G2oVertex& v : graph_.vertices) {
    const std::string tag = G2oTag(v.type);
    auto it =
        std::find_if(summary.vertex_counts.begin(), summary.vertex_counts.end(),
                     [&](const auto& p) { return p.first == tag; });
    if (it == summary.vertex_counts.end()) {
      summary.vertex_counts.emplace_back(tag, 1);
    } else {
      ++it->second;
    }
    if (!IsPose(v.type)) ++summary.num_landmarks;
  }
  for (const G2oEdge& e : graph_.edges) {
    const std::string tag = G2oTag(e.type);
    auto it =
        std::find_if(summary.edge_counts.begin(), summary.edge_counts.end(),
                     [&](const auto& p) { return p.first == tag; });
    if (it == summary.edge_counts.end()) {
      summary.edge_counts.emplace_back(tag, 1);
    } else {
      ++it->second;
    }
  }
  summary.num_vertices = static_cast<int>(graph_.vertices.size());
  summary.num_edges = static_cast<int>(graph_.edges.size());

  if (options_.solve.max_iterations == 0) {
    ceres::Problem::EvaluateOptions evaluate_options;
    evaluate_options.num_threads = options_.solve.threads;
    const auto start = std::chrono::steady_clock::now();
    double cost = 0;
    m.problem->Evaluate(evaluate_options, &cost, nullptr, nullptr, nullptr);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    summary.solve.initial_cost = summary.solve.final_cost = cost;
    summary.solve.termination = "cost evaluated only (--max_iterations=0)";
    summary.solve.converged = true;
    summary.solve.wall_time = summary.solve.evaluation_time = seconds;
  } else if (options_.gnc) {
    OptimizeGnc(&summary);
  } else {
    summary.solve = SolveProblem(
        SolverOptions(options_.solve.max_iterations, *m.problem),
        options_.progress, options_.solve.should_stop, m.problem.get(),
        graph_.path);
  }
  if (!std::isfinite(summary.solve.final_cost)) {
    throw std::runtime_error(graph_.path + ": the cost is not finite");
  }

  // Constant vertices keep their input values bit for bit (a 2D angle would
  // otherwise pass through cos, sin and atan2).
  for (size_t i = 0; i < graph_.vertices.size(); ++i) {
    if (m.constant[i]) continue;
    G2oVertex& v = graph_.vertices[i];
    const double* block = m.Block(static_cast<int>(i));
    switch (v.type) {
      case G2oVertexType::kSE2:
        v.estimate = G2oFromSE2(SE2d(SE2<double, ConstMap>(block)));
        break;
      case G2oVertexType::kSE3Quat:
        v.estimate = G2oFromSE3(SE3d(SE3<double, ConstMap>(block)));
        break;
      case G2oVertexType::kXY:
      case G2oVertexType::kTrackXYZ:
        v.estimate =
            Eigen::Map<const Eigen::VectorXd>(block, v.estimate.size());
        break;
    }
  }
  graph_.has_vertex_lines = true;
  if (!summary.gnc) summary.edges = EdgeOutcomes(EdgeChi2());
  return summary;
}

std::vector<double> PoseGraph::EdgeChi2() const {
  Impl& m = *impl_;
  std::vector<double> chi2(m.costs.size());
  Eigen::VectorXd residuals;
  for (size_t e = 0; e < m.costs.size(); ++e) {
    residuals.resize(m.costs[e]->num_residuals());
    m.costs[e]->Evaluate(m.edge_blocks[e].data(), residuals.data(), nullptr);
    chi2[e] = residuals.squaredNorm();
  }
  return chi2;
}

std::vector<EdgeOutcome> PoseGraph::EdgeOutcomes(
    const std::vector<double>& chi2) const {
  Impl& m = *impl_;
  std::vector<EdgeOutcome> outcomes(chi2.size());
  for (size_t e = 0; e < chi2.size(); ++e) {
    EdgeOutcome& o = outcomes[e];
    o.index = static_cast<int>(e);
    o.chi2 = chi2[e];
    o.threshold = m.thresholds[e];
    o.inlier = o.chi2 <= o.threshold;
    if (m.loss) {
      double rho[3];
      m.loss->Evaluate(o.chi2, rho);
      o.weight = rho[1];
    }
  }
  return outcomes;
}

void PoseGraph::OptimizeGnc(PoseGraphSummary* summary) {
  Impl& m = *impl_;
  const GncOptions& gnc = *options_.gnc;
  const auto start = std::chrono::steady_clock::now();
  const size_t num_edges = graph_.edges.size();
  const std::vector<double>& threshold = m.thresholds;
  const std::vector<bool>& known = m.known;

  GncReport report;
  report.surrogate = gnc.surrogate;
  std::vector<double> chi2 = EdgeChi2();
  double max_ratio = 0;
  for (size_t e = 0; e < num_edges; ++e) {
    if (!known[e]) max_ratio = std::max(max_ratio, chi2[e] / threshold[e]);
  }
  const auto update_weights = [&](double mu) {
    double change = 0;
    bool binary = true;
    for (size_t e = 0; e < num_edges; ++e) {
      const double w =
          known[e] ? 1.0 : GncWeight(gnc.surrogate, chi2[e], threshold[e], mu);
      change = std::max(change, std::fabs(w - m.weights[e]));
      binary = binary && (w == 0 || w == 1);
      m.weights[e] = w;
    }
    return gnc.surrogate == GncSurrogate::kTruncatedLeastSquares
               ? binary
               : mu == 1.0 && change <= gnc.weight_tolerance;
  };
  double initial_cost = 0;
  for (const double c : chi2) initial_cost += 0.5 * c;
  const auto solve = [&](int max_iterations, bool inexact) {
    std::unique_ptr<ceres::Problem> problem = WeightedProblem();
    ceres::Solver::Options solver_options =
        SolverOptions(max_iterations, *problem);
    if (inexact) solver_options.function_tolerance = gnc.inner_function_tolerance;
    if (inexact && gnc.inner_cg_iterations > 0) {
      solver_options.linear_solver_type = ceres::CGNR;
      solver_options.preconditioner_type = ceres::JACOBI;
      solver_options.max_linear_solver_iterations = gnc.inner_cg_iterations;
    }
    const SolveReport solved =
        SolveProblem(solver_options, options_.progress,
                     options_.solve.should_stop, problem.get(), graph_.path);
    report.inner_iterations += solved.iterations;
    chi2 = EdgeChi2();
    return solved;
  };
  // With every ratio at most 1 at the start all edges are inliers: the
  // graduated part is skipped and the solve below is the plain one.
  if (max_ratio > 1) {
    double mu = GncInitialMu(gnc.surrogate, max_ratio);
    update_weights(mu);
    while (report.outer_iterations < gnc.max_outer_iterations &&
           !(options_.solve.should_stop && options_.solve.should_stop())) {
      solve(gnc.inner_iterations, true);
      ++report.outer_iterations;
      report.final_mu = mu;
      if (options_.progress) {
        std::printf("gnc: outer iteration %d, mu %.6e\n",
                    report.outer_iterations, mu);
      }
      if (update_weights(mu)) {
        report.converged = true;
        break;
      }
      mu = GncNextMu(gnc.surrogate, mu, gnc.mu_step);
      update_weights(mu);
    }
  } else {
    report.converged = true;
  }
  // The inliers, known or below their threshold at GNC's estimate, solved
  // to convergence with weight 1; the others drop out.
  const std::vector<double> gnc_weights = m.weights;
  for (size_t e = 0; e < num_edges; ++e) {
    m.weights[e] = known[e] || chi2[e] <= threshold[e] ? 1.0 : 0.0;
  }
  summary->solve = solve(options_.solve.max_iterations, false);
  for (size_t e = 0; e < num_edges; ++e) {
    if (m.weights[e] == 0) {
      ++report.rejected_edges;
      if (IsLoopClosure(graph_.edges[e])) ++report.rejected_loop_closures;
    }
    if (IsLoopClosure(graph_.edges[e])) ++report.loop_closures;
    if (known[e]) ++report.known_inliers;
  }
  summary->solve.initial_cost = initial_cost;
  // The inliers' variance factor: their chi2 over their redundancy
  // (residuals minus the free vertices' degrees of freedom).
  std::vector<bool> free_vertex(graph_.vertices.size(), false);
  double inlier_chi2 = 0;
  long redundancy = 0;
  for (size_t e = 0; e < num_edges; ++e) {
    if (m.weights[e] == 0) continue;
    inlier_chi2 += chi2[e];
    redundancy += m.costs[e]->num_residuals();
    for (const int id : graph_.edges[e].vertices) {
      const int i = m.index_of_id.at(id);
      if (!m.constant[i]) free_vertex[i] = true;
    }
  }
  for (size_t i = 0; i < free_vertex.size(); ++i) {
    if (free_vertex[i]) redundancy -= TangentDimension(graph_.vertices[i].type);
  }
  report.variance_factor =
      redundancy > 0 ? inlier_chi2 / static_cast<double>(redundancy) : 0;
  report.time = SecondsSince(start);
  summary->gnc = report;
  // chi2 is at the inliers' solution (the solve above evaluated it).
  summary->edges = EdgeOutcomes(chi2);
  for (size_t e = 0; e < num_edges; ++e) {
    summary->edges[e].weight = gnc_weights[e];
    summary->edges[e].inlier = m.weights[e] > 0;
    summary->edges[e].known = known[e];
  }
}

ceres::Problem& PoseGraph::problem() { return *impl_->problem; }

double* PoseGraph::vertex_block(int index) { return impl_->Block(index); }

std::vector<VertexCovariance> PoseGraph::VertexCovariances(
    MarginalsFrame frame) const {
  Impl& m = *impl_;
  std::vector<const double*> blocks;
  std::vector<VertexCovariance> marginals(graph_.vertices.size());
  for (size_t i = 0; i < graph_.vertices.size(); ++i) {
    const G2oVertex& v = graph_.vertices[i];
    VertexCovariance& c = marginals[i];
    c.id = v.id;
    c.type = v.type;
    const double* block = m.Block(static_cast<int>(i));
    c.held = m.constant[i] || !m.problem->HasParameterBlock(block);
    const int dimension = TangentDimension(v.type);
    c.covariance = Eigen::MatrixXd::Zero(dimension, dimension);
    if (!c.held) blocks.push_back(block);
  }
  const std::vector<Eigen::MatrixXd> covariances =
      CovarianceBlocks(*m.problem, blocks, options_.solve.threads);
  size_t next = 0;
  for (size_t i = 0; i < marginals.size(); ++i) {
    VertexCovariance& c = marginals[i];
    if (c.held) continue;
    c.covariance = covariances[next++];
    if (frame == MarginalsFrame::kTangent) continue;
    const double* block = m.Block(static_cast<int>(i));
    if (c.type == G2oVertexType::kSE2) {
      const Eigen::Matrix3d a = TangentToPoseAxes(
          SE2d(SE2<double, ConstMap>(block)), options_.perturbation);
      c.covariance = a * c.covariance * a.transpose();
    } else if (c.type == G2oVertexType::kSE3Quat) {
      const Eigen::Matrix<double, 6, 6> a = TangentToPoseAxes(
          SE3d(SE3<double, ConstMap>(block)), options_.perturbation);
      c.covariance = a * c.covariance * a.transpose();
    }
  }
  return marginals;
}

ceres::CRSMatrix PoseGraph::Jacobian() const {
  Impl& m = *impl_;
  ceres::Problem::EvaluateOptions evaluate_options;
  evaluate_options.num_threads = options_.solve.threads;
  for (size_t i = 0; i < graph_.vertices.size(); ++i) {
    double* block = m.Block(static_cast<int>(i));
    if (!m.constant[i] && m.problem->HasParameterBlock(block)) {
      evaluate_options.parameter_blocks.push_back(block);
    }
  }
  ceres::CRSMatrix jacobian;
  m.problem->Evaluate(evaluate_options, nullptr, nullptr, nullptr, &jacobian);
  return jacobian;
}

namespace {

bool IsRelativePose(G2oEdgeType type) {
  return type == G2oEdgeType::kSE2 || type == G2oEdgeType::kSE3Quat;
}

}  // namespace

bool IsOdometry(const G2oEdge& edge) {
  return IsRelativePose(edge.type) && edge.vertices.size() == 2 &&
         std::abs(static_cast<long>(edge.vertices[0]) - edge.vertices[1]) == 1;
}

bool IsLoopClosure(const G2oEdge& edge) {
  return IsRelativePose(edge.type) && edge.vertices.size() == 2 &&
         edge.vertices[0] != edge.vertices[1] && !IsOdometry(edge);
}

InitStrategy RequestedStart(const PoseGraphOptions& options) {
  if (options.initialization) return *options.initialization;
  if (options.gnc && options.solve.max_iterations != 0 &&
      (options.gnc->known != KnownInliers::kNone ||
       !options.gnc->known_edges.empty() ||
       !options.gnc->known_edges_path.empty())) {
    return InitStrategy::kSpanningTree;
  }
  return options.solve.max_iterations == 0 ? InitStrategy::kFile
                                           : InitStrategy::kChordal;
}

}  // namespace lieslam
