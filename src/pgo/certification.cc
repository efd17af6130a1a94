#include "lieslam/pgo/certification.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymEigsShiftSolver.h>
#include <Spectra/SymEigsSolver.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "lieslam/factors/lifted_rotation_factor.h"
#include "lieslam/factors/lifted_translation_factor.h"
#include "lieslam/io/g2o_lie.h"
#include "lieslam/io/input_error.h"
#include "lieslam/lie/stiefel_manifold.h"
#include "lieslam/pgo/chordal_initialization.h"
#include "lieslam/solver/blas.h"
#include "lieslam/solver/multi_start.h"
#include "lieslam/solver/timing.h"
#include "src/pgo/disjoint_sets.h"
#include "src/pgo/metis_ordering.h"
#include "src/pgo/riemannian_trust_region.h"

namespace lieslam {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// V (d n x r, src/pgo/riemannian_trust_region.h's rows) of rotations lifted
// as Y_i = [R_i; 0].
Eigen::MatrixXd LiftedRotations(const IsotropicPoses& poses, int dim, int rank) {
  const int n = static_cast<int>(poses.rotations.size());
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(dim * n, rank);
  for (int i = 0; i < n; ++i) {
    v.block(dim * i, 0, dim, dim) = poses.rotations[i].topLeftCorner(dim, dim).transpose();
  }
  return v;
}

// X's blocks in Ceres's parameter layout: t_i (r each) and Y_i (r x d
// column-major each).
struct LiftedPoses {
  LiftedPoses(const Eigen::MatrixXd& x, int dim)
      : rank(static_cast<int>(x.rows())),
        dim(dim),
        t(static_cast<size_t>(x.cols() / (dim + 1)) * rank),
        y(t.size() * dim) {
    for (int i = 0; i < num_poses(); ++i) {
      Eigen::Map<Eigen::VectorXd>(translation(i), rank) = x.col(TranslationColumn(i, dim));
      Eigen::Map<Eigen::MatrixXd>(rotation(i), rank, dim) =
          x.middleCols(TranslationColumn(i, dim) + 1, dim);
    }
  }
  int rank;
  int dim;
  std::vector<double> t;
  std::vector<double> y;
  int num_poses() const { return static_cast<int>(t.size()) / rank; }
  double* translation(int i) { return t.data() + rank * i; }
  double* rotation(int i) { return y.data() + rank * dim * i; }
  Eigen::MatrixXd Matrix() {
    Eigen::MatrixXd x(rank, (dim + 1) * num_poses());
    for (int i = 0; i < num_poses(); ++i) {
      x.col(TranslationColumn(i, dim)) = Eigen::Map<Eigen::VectorXd>(translation(i), rank);
      x.middleCols(TranslationColumn(i, dim) + 1, dim) =
          Eigen::Map<Eigen::MatrixXd>(rotation(i), rank, dim);
    }
    return x;
  }
};

double Objective(const SparseMatrix& m, const Eigen::MatrixXd& x) {
  return (x * m).cwiseProduct(x).sum();
}

ceres::Solver::Options SolverOptions(int threads, int max_iterations) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = max_iterations;
  options.num_threads = threads;
  // The certificate's Lambda is exact only at a critical point: converge to
  // the rounding floor (cost changes of 1e-15 relative).
  options.function_tolerance = 1e-15;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-15;
  return options;
}

// Minimizes F over X at its rank by Ceres's Levenberg-Marquardt on the
// lifted residuals (t_1 held); adds its iterations (one factorization each)
// to *result.
void SolveByLevenbergMarquardt(const IsotropicGraph& graph, int threads,
                               Eigen::MatrixXd* matrix,
                               CertificationResult* result) {
  LiftedPoses lifted(*matrix, graph.dim);
  LiftedPoses* x = &lifted;
  const int r = x->rank, d = x->dim;
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  StiefelManifold stiefel(r, d);
  for (int i = 0; i < x->num_poses(); ++i) {
    problem.AddParameterBlock(x->translation(i), r);
    problem.AddParameterBlock(x->rotation(i), r * d, &stiefel);
  }
  problem.SetParameterBlockConstant(x->translation(0));
  for (const IsotropicEdge& e : graph.edges) {
    problem.AddResidualBlock(
        new LiftedRotationFactor(e.rotation, d, e.kappa, r), nullptr,
        x->rotation(e.i), x->rotation(e.j));
    problem.AddResidualBlock(
        new LiftedTranslationFactor(e.translation, d, e.tau, r), nullptr,
        x->translation(e.i), x->translation(e.j), x->rotation(e.i));
  }
  ceres::Solver::Options options = SolverOptions(threads, 1000);
  // The poses in METIS nested-dissection order, each t_i before its Y_i, as
  // the pose-graph solve orders its vertices (src/pgo/metis_ordering.h).
  std::vector<std::pair<int, int>> couplings;
  for (const IsotropicEdge& e : graph.edges) couplings.emplace_back(e.i, e.j);
  const std::vector<int> order = MetisOrdering(x->num_poses(), couplings);
  if (!order.empty()) {
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    int group = 0;
    for (int pose : order) {
      ordering->AddElementToGroup(x->translation(pose), group++);
      ordering->AddElementToGroup(x->rotation(pose), group++);
    }
    options.linear_solver_ordering = ordering;
  }
  SetBlasThreads(threads);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    throw std::runtime_error(graph.path + ": certify: the rank-" +
                             std::to_string(r) + " solve failed: " +
                             summary.message);
  }
  const int iterations = static_cast<int>(summary.iterations.size()) - 1;
  result->iterations += iterations;
  result->factorizations += iterations;
  *matrix = lifted.Matrix();
}

// The same by the Riemannian trust region (src/pgo/riemannian_trust_region.h)
// on `problem`, whose preconditioner serves every rank; X's translations
// leave as T(V).
void SolveByTrustRegion(const LiftedProblem& problem, double gradient_tolerance,
                        Eigen::MatrixXd* x, CertificationResult* result) {
  Eigen::MatrixXd v = problem.RotationsOf(*x);
  TrustRegionOptions options;
  options.gradient_tolerance = gradient_tolerance;
  const TrustRegionSummary summary = MinimizeTrustRegion(problem, options, &v);
  result->iterations += summary.iterations;
  result->cg_iterations += summary.cg_iterations;
  result->factorizations = problem.factorizations();
  *x = problem.LiftedOf(v);
}

// S = M - blockdiag(Lambda) at X; tr(Lambda) in *trace. Lambda_i =
// sym(Y_i^T (X M)_{Y_i}) from the residuals at X (X M itself cancels).
SparseMatrix CertificateMatrix(const LiftedProblem& problem, const SparseMatrix& m,
                               const Eigen::MatrixXd& x, double* trace) {
  const int dim = problem.dim(), n = problem.num_poses();
  const Eigen::MatrixXd v = problem.RotationsOf(x);
  Eigen::MatrixXd t(n, x.rows());
  for (int i = 0; i < n; ++i) t.row(i) = x.col(TranslationColumn(i, dim)).transpose();
  Eigen::MatrixXd gradient;
  problem.EvaluateResiduals(t, v, &gradient);
  const Eigen::MatrixXd multipliers = problem.Multipliers(v, gradient);
  std::vector<Eigen::Triplet<double>> lambda;
  lambda.reserve(static_cast<size_t>(dim) * dim * n);
  *trace = 0.0;
  for (int i = 0; i < n; ++i) {
    const int c = TranslationColumn(i, dim) + 1;
    *trace += multipliers.middleCols(dim * i, dim).trace();
    for (int a = 0; a < dim; ++a) {
      for (int b = 0; b < dim; ++b) {
        lambda.emplace_back(c + a, c + b, multipliers(a, dim * i + b));
      }
    }
  }
  SparseMatrix blocks(m.rows(), m.cols());
  blocks.setFromTriplets(lambda.begin(), lambda.end());
  return m - blocks;
}

// y = (S + eta I)^{-1} x through the factor: Spectra's shift-and-invert
// operator for the fixed shift sigma = -eta the factor was made with.
class FactorSolve {
 public:
  using Scalar = double;
  explicit FactorSolve(const Eigen::SimplicialLLT<SparseMatrix>& factor,
                       Eigen::Index size)
      : factor_(factor), size_(size) {}
  Eigen::Index rows() const { return size_; }
  Eigen::Index cols() const { return size_; }
  void set_shift(double /*sigma*/) {}
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<Eigen::VectorXd>(y_out, size_) =
        factor_.solve(Eigen::Map<const Eigen::VectorXd>(x_in, size_));
  }

 private:
  const Eigen::SimplicialLLT<SparseMatrix>& factor_;
  Eigen::Index size_;
};

struct MinimumEigenpair {
  bool certified = false;  // S + eta I factorized: lambda_min >= -eta
  double value = 0.0;
  Eigen::VectorXd vector;
};

MinimumEigenpair MinimumEigen(const SparseMatrix& s, double eta) {
  const Eigen::Index size = s.rows();
  SparseMatrix shifted = s;
  for (Eigen::Index k = 0; k < size; ++k) shifted.coeffRef(k, k) += eta;
  // Eigen's simplicial factor, not CHOLMOD's supernodal one: the Lanczos
  // steps solve one vector at a time, where CHOLMOD's per-call setup made
  // this stage twice as slow on the 2D benchmark graphs (manhattan 0.018 s
  // against 0.035 s).
  const Eigen::SimplicialLLT<SparseMatrix> factor(shifted);
  MinimumEigenpair pair;
  // Eight Lanczos vectors: 1 / (lambda + eta) separates the near-null
  // eigenvalues well; 20 made this stage 45% slower (manhattan 0.019 s
  // against 0.013 s), for the same lambda_min within the dense solver
  // test's 1e-9.
  const Eigen::Index ncv = std::min<Eigen::Index>(size, 8);
  if (factor.info() == Eigen::Success) {
    pair.certified = true;
    FactorSolve op(factor, size);
    Spectra::SymEigsShiftSolver<FactorSolve> eigen(op, 1, ncv, -eta);
    eigen.init();
    eigen.compute(Spectra::SortRule::LargestMagn, 1000, 1e-10);
    pair.value = eigen.info() == Spectra::CompInfo::Successful
                     ? eigen.eigenvalues()(0)
                     : -eta;
    return pair;
  }
  Spectra::SparseSymMatProd<double> op(s);
  Spectra::SymEigsSolver<Spectra::SparseSymMatProd<double>> eigen(
      op, 1, std::min<Eigen::Index>(size, 40));
  eigen.init();
  eigen.compute(Spectra::SortRule::SmallestAlge, 20000, 1e-10);
  if (eigen.info() != Spectra::CompInfo::Successful) {
    throw std::runtime_error(
        "certify: Lanczos did not converge to the minimum eigenvalue of S");
  }
  pair.value = eigen.eigenvalues()(0);
  pair.vector = eigen.eigenvectors().col(0);
  return pair;
}

// [X; alpha v^T] (r + 1 rows) with each Y block retracted onto St(d, r + 1),
// alpha halved from 1 until F decreases (v is a direction of negative
// curvature of S).
Eigen::MatrixXd Escape(const SparseMatrix& m, const Eigen::MatrixXd& x,
                       const Eigen::VectorXd& v, int dim) {
  const int r = static_cast<int>(x.rows());
  const int n = static_cast<int>(x.cols()) / (dim + 1);
  const double f = Objective(m, x);
  const StiefelManifold stiefel(r + 1, dim);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(stiefel.TangentSize());
  for (double alpha = 1.0; alpha > 1e-12; alpha /= 2) {
    Eigen::MatrixXd next(r + 1, x.cols());
    next.topRows(r) = x;
    next.row(r) = alpha * v.transpose();
    for (int i = 0; i < n; ++i) {
      const Eigen::MatrixXd y = next.middleCols(TranslationColumn(i, dim) + 1, dim);
      Eigen::MatrixXd retracted(r + 1, dim);
      // Plus with a zero step is the polar retraction of y itself.
      stiefel.Plus(y.data(), zero.data(), retracted.data());
      next.middleCols(TranslationColumn(i, dim) + 1, dim) = retracted;
    }
    if (Objective(m, next) < f) return next;
  }
  throw std::runtime_error("certify: no descent along the negative-curvature "
                           "direction (lambda_min is at rounding level)");
}

// The rounded rotations of X and, with them fixed, F's translations.
IsotropicPoses Round(const LiftedProblem& problem, const Eigen::MatrixXd& x) {
  const int d = problem.dim(), r = static_cast<int>(x.rows());
  const int n = static_cast<int>(x.cols()) / (d + 1);
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(r, r);
  for (int i = 0; i < n; ++i) {
    const auto y = x.middleCols(TranslationColumn(i, d) + 1, d);
    gram += y * y.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(gram);
  // Eigenvalues ascending: the top d are the last columns, largest first.
  Eigen::MatrixXd top(r, d);
  for (int k = 0; k < d; ++k) top.col(k) = eigen.eigenvectors().col(r - 1 - k);
  std::vector<Eigen::MatrixXd> blocks(n);
  int positive = 0;
  for (int i = 0; i < n; ++i) {
    blocks[i] = top.transpose() * x.middleCols(TranslationColumn(i, d) + 1, d);
    if (blocks[i].determinant() > 0) ++positive;
  }
  IsotropicPoses poses;
  poses.rotations.assign(n, Eigen::Matrix3d::Identity());
  for (int i = 0; i < n; ++i) {
    if (2 * positive < n) blocks[i].row(d - 1) *= -1.0;
    poses.rotations[i] = NearestRotation(blocks[i]);
  }
  // T(V) of the rotations at rank d.
  const Eigen::MatrixXd t =
      problem.OptimalTranslations(LiftedRotations(poses, d, d));
  poses.translations.assign(n, Eigen::Vector3d::Zero());
  for (int i = 0; i < n; ++i) poses.translations[i].head(d) = t.row(i).transpose();
  return poses;
}

// Whether a symmetric information block is far from isotropic.
bool Anisotropic(const Eigen::MatrixXd& block) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(block);
  const Eigen::VectorXd values = eigen.eigenvalues();
  return values.maxCoeff() > kAnisotropyLimit * values.minCoeff();
}

// tr(block^-1), or an InputError when the block is not positive definite.
double TraceOfInverse(const Eigen::MatrixXd& block, const std::string& path,
                      int line, const char* what) {
  const Eigen::LLT<Eigen::MatrixXd> llt(block);
  if (llt.info() != Eigen::Success) {
    throw InputError(path, line,
                     std::string("the information's ") + what +
                         " block is not positive definite");
  }
  return llt.solve(Eigen::MatrixXd::Identity(block.rows(), block.cols())).trace();
}

}  // namespace

double GapScale(const IsotropicGraph& graph, double f_sdp) {
  double total_weight = 0.0;
  for (const IsotropicEdge& e : graph.edges) total_weight += e.kappa + e.tau;
  return std::max(std::abs(f_sdp), 1e-10 * total_weight);
}

IsotropicWeights IsotropicWeightsOf(const G2oEdge& edge,
                                    const std::string& path) {
  const Eigen::MatrixXd& info = edge.information;
  IsotropicWeights weights;
  switch (edge.type) {
    case G2oEdgeType::kSE2:
      if (!(info(2, 2) > 0)) {
        throw InputError(path, edge.line,
                         "the information's rotation entry is not positive");
      }
      weights.kappa = info(2, 2);
      weights.tau = 2.0 / TraceOfInverse(info.topLeftCorner(2, 2), path,
                                         edge.line, "translation");
      return weights;
    case G2oEdgeType::kSE3Quat:
      weights.kappa = 3.0 / (2.0 * TraceOfInverse(info.bottomRightCorner(3, 3),
                                                  path, edge.line, "rotation"));
      weights.tau = 3.0 / TraceOfInverse(info.topLeftCorner(3, 3), path,
                                         edge.line, "translation");
      return weights;
    default:
      throw InputError(path, edge.line,
                       std::string(G2oTag(edge.type)) +
                           ": SE-Sync's isotropic weights are for pose-pose "
                           "edges only");
  }
}

Eigen::MatrixXd IsotropicInformation(G2oEdgeType type,
                                     const IsotropicWeights& weights,
                                     InformationSemantics semantics) {
  if (type == G2oEdgeType::kSE2) {
    return Eigen::Vector3d(weights.tau, weights.tau, 2 * weights.kappa)
        .asDiagonal();
  }
  // g2o's rotation error is the quaternion's vector part, phi / 2 to first
  // order, so its weight is 4 times that of phi.
  const double rotation =
      (semantics == InformationSemantics::kG2o ? 8 : 2) * weights.kappa;
  Eigen::Matrix<double, 6, 1> diagonal;
  diagonal << Eigen::Vector3d::Constant(weights.tau),
      Eigen::Vector3d::Constant(rotation);
  return diagonal.asDiagonal();
}

void UseIsotropicInformation(InformationSemantics semantics, G2oGraph* graph) {
  for (G2oEdge& edge : graph->edges) {
    edge.information = IsotropicInformation(
        edge.type, IsotropicWeightsOf(edge, graph->path), semantics);
  }
}

IsotropicGraph IsotropicGraphFromG2o(const G2oGraph& g2o,
                                     MeasuredRotation rotations) {
  IsotropicGraph graph;
  graph.path = g2o.path;
  graph.rotations = rotations;
  std::map<int, int> pose_of_id;
  int dim = 0;
  for (size_t v = 0; v < g2o.vertices.size(); ++v) {
    const G2oVertex& vertex = g2o.vertices[v];
    if (!IsPose(vertex.type)) {
      throw InputError(g2o.path, vertex.line,
                       std::string(G2oTag(vertex.type)) +
                           ": the certificate covers pose-pose edges only, "
                           "not landmarks");
    }
    const int vertex_dim = vertex.type == G2oVertexType::kSE2 ? 2 : 3;
    if (dim != 0 && vertex_dim != dim) {
      throw InputError(g2o.path, vertex.line,
                       "a " + std::to_string(vertex_dim) + "D pose in a " +
                           std::to_string(dim) + "D graph");
    }
    dim = vertex_dim;
    pose_of_id[vertex.id] = static_cast<int>(graph.vertex_of_pose.size());
    graph.vertex_of_pose.push_back(static_cast<int>(v));
  }
  if (g2o.edges.empty()) {
    throw std::invalid_argument(g2o.path + ": certify: the graph has no edges");
  }
  graph.dim = dim;
  const int n = static_cast<int>(graph.vertex_of_pose.size());
  DisjointSets components(n);
  for (const G2oEdge& edge : g2o.edges) {
    if (edge.type != G2oEdgeType::kSE2 && edge.type != G2oEdgeType::kSE3Quat) {
      throw InputError(g2o.path, edge.line,
                       std::string(G2oTag(edge.type)) +
                           ": the certificate covers pose-pose edges only");
    }
    IsotropicEdge e;
    e.i = pose_of_id.at(edge.vertices[0]);
    e.j = pose_of_id.at(edge.vertices[1]);
    const IsotropicWeights weights = IsotropicWeightsOf(edge, g2o.path);
    e.kappa = weights.kappa;
    e.tau = weights.tau;
    const Eigen::MatrixXd& info = edge.information;
    if (dim == 2) {
      const double angle = edge.measurement(2);
      e.rotation.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(angle).matrix();
      e.translation.head<2>() = edge.measurement.head<2>();
      const Eigen::MatrixXd it = info.topLeftCorner(2, 2);
      const double coupling = info.block(0, 2, 2, 1).norm();
      if (Anisotropic(it) ||
          coupling * kAnisotropyLimit > std::min(it.norm(), info(2, 2))) {
        ++graph.anisotropic_edges;
      }
    } else {
      e.translation = edge.measurement.head<3>();
      const Eigen::Quaterniond q(edge.measurement(6), edge.measurement(3),
                                 edge.measurement(4), edge.measurement(5));
      e.rotation = q.normalized().toRotationMatrix();
      if (rotations == MeasuredRotation::kRawQuaternion) {
        const double s2 = edge.quaternion_norm * edge.quaternion_norm;
        e.rotation = s2 * e.rotation + (1.0 - s2) * Eigen::Matrix3d::Identity();
      }
      const Eigen::MatrixXd it = info.topLeftCorner(3, 3);
      const Eigen::MatrixXd ir = info.bottomRightCorner(3, 3);
      const double coupling = info.topRightCorner(3, 3).norm();
      if (Anisotropic(it) || Anisotropic(ir) ||
          coupling * kAnisotropyLimit > std::min(it.norm(), ir.norm())) {
        ++graph.anisotropic_edges;
      }
    }
    components.Join(e.i, e.j);
    graph.edges.push_back(e);
  }
  for (int i = 0; i < n; ++i) {
    if (components.Find(i) != 0) {
      const G2oVertex& vertex = g2o.vertices[graph.vertex_of_pose[i]];
      throw InputError(g2o.path, vertex.line,
                       "pose " + std::to_string(vertex.id) +
                           " is not connected to pose " +
                           std::to_string(g2o.vertices[graph.vertex_of_pose[0]].id) +
                           " by the edges: the certificate needs a connected "
                           "graph");
    }
  }
  graph.file_poses.rotations.assign(n, Eigen::Matrix3d::Identity());
  graph.file_poses.translations.assign(n, Eigen::Vector3d::Zero());
  if (g2o.has_vertex_lines) {
    for (int i = 0; i < n; ++i) {
      const Eigen::VectorXd& x = g2o.vertices[graph.vertex_of_pose[i]].estimate;
      if (dim == 2) {
        graph.file_poses.rotations[i].topLeftCorner<2, 2>() =
            Eigen::Rotation2Dd(x(2)).matrix();
        graph.file_poses.translations[i].head<2>() = x.head<2>();
      } else {
        graph.file_poses.rotations[i] =
            Eigen::Quaterniond(x(6), x(3), x(4), x(5)).normalized().toRotationMatrix();
        graph.file_poses.translations[i] = x.head<3>();
      }
    }
  }
  return graph;
}

double IsotropicObjective(const IsotropicGraph& graph,
                          const IsotropicPoses& poses) {
  const int d = graph.dim;
  double f = 0.0;
  for (const IsotropicEdge& e : graph.edges) {
    const Eigen::MatrixXd ri = poses.rotations[e.i].topLeftCorner(d, d);
    const Eigen::MatrixXd rj = poses.rotations[e.j].topLeftCorner(d, d);
    const Eigen::MatrixXd rij = e.rotation.topLeftCorner(d, d);
    f += e.kappa * (rj - ri * rij).squaredNorm();
    f += e.tau * (poses.translations[e.j].head(d) - poses.translations[e.i].head(d) -
                  ri * e.translation.head(d))
                     .squaredNorm();
  }
  return f;
}

double SeSyncPrintedObjective(const IsotropicGraph& graph,
                              const IsotropicPoses& poses) {
  const int d = graph.dim;
  double offset = 0.0;
  for (const IsotropicEdge& e : graph.edges) {
    offset += e.kappa * (e.rotation.topLeftCorner(d, d).squaredNorm() - d);
  }
  return IsotropicObjective(graph, poses) - offset;
}

CertificationResult Certify(const IsotropicGraph& graph,
                            const IsotropicPoses& start,
                            const CertifyOptions& options) {
  const int d = graph.dim;
  if (options.initial_rank < d || options.max_rank < options.initial_rank ||
      options.max_rank > kMaxStiefelRank || !(options.eta > 0) ||
      !(options.gradient_tolerance > 0)) {
    throw std::invalid_argument(
        "certify: need d <= initial rank <= max rank <= " +
        std::to_string(kMaxStiefelRank) + ", eta > 0 and gradient tolerance > 0");
  }
  const SparseMatrix m = DataMatrix(graph);
  auto stage = std::chrono::steady_clock::now();
  // CHOLMOD's supernodal kernels run on the BLAS's threads.
  SetBlasThreads(options.threads);
  const LiftedProblem problem(graph, m);
  CertificationResult result;
  result.staircase_seconds = SecondsSince(stage);
  // Both solvers start from the best translations for the start's
  // rotations.
  Eigen::MatrixXd x =
      problem.LiftedOf(LiftedRotations(start, d, options.initial_rank));
  const auto begin = std::chrono::steady_clock::now();
  while (true) {
    stage = std::chrono::steady_clock::now();
    if (options.solver == StaircaseSolver::kTrustRegion) {
      SolveByTrustRegion(problem, options.gradient_tolerance, &x, &result);
    } else {
      SolveByLevenbergMarquardt(graph, options.threads, &x, &result);
    }
    result.staircase_seconds += SecondsSince(stage);
    stage = std::chrono::steady_clock::now();
    double trace = 0.0;
    const SparseMatrix s = CertificateMatrix(problem, m, x, &trace);
    const MinimumEigenpair eigen = MinimumEigen(s, options.eta);
    result.eigenvalue_seconds += SecondsSince(stage);
    result.rank = static_cast<int>(x.rows());
    result.lambda_min = eigen.value;
    result.lambda_min_per_rank.push_back(eigen.value);
    result.f_sdp = trace;
    result.f_relaxed = Objective(m, x);
    if (eigen.certified) {
      result.certified = true;
      break;
    }
    if (result.rank >= options.max_rank || SecondsSince(begin) > options.max_seconds) {
      result.hit_limit = true;
      break;
    }
    stage = std::chrono::steady_clock::now();
    x = Escape(m, x, eigen.vector, d);
    result.staircase_seconds += SecondsSince(stage);
    ++result.rank_increases;
  }
  stage = std::chrono::steady_clock::now();
  result.rounded = Round(problem, x);
  result.f_rounded = IsotropicObjective(graph, result.rounded);
  result.relative_gap =
      (result.f_rounded - result.f_sdp) / GapScale(graph, result.f_sdp);
  result.rounding_seconds = SecondsSince(stage);
  result.lifted = std::move(x);
  return result;
}

IsotropicPoses ChordalStart(const IsotropicGraph& graph) {
  // Unknowns W_i = R_i^T (rows of pose i, i > 0; R_1 = I holds the gauge),
  // residuals sqrt(kappa) (W_j - R_ij^T W_i): the normal equations are the
  // kappa part of M's rotation block, the connection Laplacian.
  const int d = graph.dim;
  const int n = static_cast<int>(graph.vertex_of_pose.size());
  IsotropicPoses poses;
  poses.rotations.assign(n, Eigen::Matrix3d::Identity());
  poses.translations.assign(n, Eigen::Vector3d::Zero());
  if (n == 1) return poses;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(4 * d * d * graph.edges.size());
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(d * (n - 1), d);
  // Block (p, q) += value for unknown poses; a known R_1 moves to the rhs.
  auto add = [&](int p, int q, const Eigen::MatrixXd& value) {
    if (p == 0) return;
    if (q == 0) {
      rhs.middleRows(d * (p - 1), d) -= value;  // times W_1 = I
      return;
    }
    for (int a = 0; a < d; ++a) {
      for (int b = 0; b < d; ++b) {
        entries.emplace_back(d * (p - 1) + a, d * (q - 1) + b, value(a, b));
      }
    }
  };
  for (const IsotropicEdge& e : graph.edges) {
    const Eigen::MatrixXd r = e.rotation.topLeftCorner(d, d);
    add(e.j, e.j, e.kappa * Eigen::MatrixXd::Identity(d, d));
    add(e.i, e.i, e.kappa * r * r.transpose());
    add(e.i, e.j, -e.kappa * r);
    add(e.j, e.i, -e.kappa * r.transpose());
  }
  SparseMatrix laplacian(d * (n - 1), d * (n - 1));
  laplacian.setFromTriplets(entries.begin(), entries.end());
  // Eigen's simplicial factor: CHOLMOD's supernodal one took 2.4 times as
  // long on the 2D benchmark graphs (manhattan 0.017 s against 0.007 s) and
  // no less on the 3D ones.
  const Eigen::SimplicialLLT<SparseMatrix> factor(laplacian);
  if (factor.info() != Eigen::Success) {
    throw std::runtime_error(graph.path + ": certify: the chordal relaxation's "
                             "connection Laplacian is not positive definite");
  }
  const Eigen::MatrixXd w = factor.solve(rhs);
  for (int i = 1; i < n; ++i) {
    poses.rotations[i] = NearestRotation(w.middleRows(d * (i - 1), d).transpose());
  }
  return poses;
}

void StorePoses(const IsotropicGraph& isotropic, const IsotropicPoses& poses,
                G2oGraph* graph) {
  for (size_t i = 0; i < isotropic.vertex_of_pose.size(); ++i) {
    Eigen::VectorXd& x = graph->vertices[isotropic.vertex_of_pose[i]].estimate;
    if (isotropic.dim == 2) {
      const Eigen::Matrix2d r = poses.rotations[i].topLeftCorner<2, 2>();
      x.resize(3);
      x << poses.translations[i].head<2>(), std::atan2(r(1, 0), r(0, 0));
    } else {
      const Eigen::Quaterniond q(poses.rotations[i]);
      x.resize(7);
      x << poses.translations[i], q.x(), q.y(), q.z(), q.w();
    }
  }
  graph->has_vertex_lines = true;
}

VertexCertificate CertifyVertices(const IsotropicGraph& graph,
                                  const CertifyOptions& options) {
  VertexCertificate result;
  const auto start = std::chrono::steady_clock::now();
  const IsotropicPoses chordal = ChordalStart(graph);
  result.chordal_seconds = SecondsSince(start);
  result.staircase = Certify(graph, chordal, options);
  result.f_vertices = IsotropicObjective(graph, graph.file_poses);
  result.vertices_gap = (result.f_vertices - result.staircase.f_sdp) /
                        GapScale(graph, result.staircase.f_sdp);
  result.vertices_optimal =
      result.staircase.certified && result.vertices_gap <= kOptimalRelativeGap;
  return result;
}

CertifiedPoseGraph OptimizeG2oCertified(const G2oGraph& graph,
                                        const PoseGraphOptions& options,
                                        const CertifyOptions& certify,
                                        G2oGraph* optimized) {
  const IsotropicGraph isotropic = IsotropicGraphFromG2o(graph, certify.rotations);
  CertifiedPoseGraph result;
  result.certificate = CertifyVertices(isotropic, certify);
  G2oGraph rounded = graph;
  StorePoses(isotropic, result.certificate.staircase.rounded, &rounded);
  PoseGraphOptions refine = options;
  refine.initialization = InitStrategy::kFile;
  const auto start = std::chrono::steady_clock::now();
  result.refined = OptimizeG2o(rounded, refine, optimized);
  result.refinement_seconds = SecondsSince(start);
  if (!certify.solve_from_pgo_start) return result;
  G2oGraph usual;
  result.from_pgo_start = OptimizeG2o(graph, options, &usual);
  // Relative 1e-6 as the starts compare; or, for graphs solved to zero
  // residual, both costs below 1e-9 (chi2 units: far below one residual's
  // noise).
  const double usual_cost = result.from_pgo_start.solve.final_cost;
  const double refined_cost = result.refined.solve.final_cost;
  result.same_optimum = ReachesOptimum(usual_cost, refined_cost) ||
                        std::abs(usual_cost - refined_cost) <= 1e-9;
  return result;
}

double MinimumEigenvalue(const IsotropicGraph& graph, const Eigen::MatrixXd& x,
                         double eta, bool* certified) {
  double trace = 0.0;
  const SparseMatrix m = DataMatrix(graph);
  const MinimumEigenpair eigen =
      MinimumEigen(CertificateMatrix(LiftedProblem(graph, m), m, x, &trace), eta);
  *certified = eigen.certified;
  return eigen.value;
}

Eigen::MatrixXd DenseCertificateMatrix(const IsotropicGraph& graph,
                                       const Eigen::MatrixXd& x,
                                       double* trace_lambda) {
  const SparseMatrix m = DataMatrix(graph);
  return Eigen::MatrixXd(CertificateMatrix(LiftedProblem(graph, m), m, x, trace_lambda));
}

}  // namespace lieslam
